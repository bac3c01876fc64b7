#include "sweep/regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/json_path.h"

namespace vfsd::sweep {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

constexpr const char* kGoldenFormat = "vfsd-regression-golden/1";

/// Where each property's value lives in an experiment record (speed and fingerprint are computed).
const char* record_key(const std::string& property) {
  if (property == "volume") return "report.metrics.volume_change_pct";
  if (property == "self_intersections") return "report.metrics.self_intersections_new";
  if (property == "flipped_faces") return "report.metrics.flipped_faces";
  if (property == "handle_rigidity") return "report.metrics.handle_rigidity_error";
  if (property == "fixed_drift") return "report.metrics.fixed_max_displacement";
  if (property == "band_violations") return "report.integration.band_violations";
  return nullptr;
}

bool is_count(const std::string& property) {
  return property == "self_intersections" || property == "flipped_faces" || property == "band_violations";
}

double round10(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return std::strtod(buf, nullptr);
}

std::string fmt(double v, bool count = false) {
  if (count && std::abs(v - std::round(v)) < 1e-9 && std::abs(v) < 1e15) return std::to_string(std::llround(v));
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string fmt(const std::optional<double>& v, bool count = false) { return v ? fmt(*v, count) : "null"; }

/// JSON text with every array of numbers on one line (diff-friendly) and two-space indents.
void pretty(const json& j, std::string& out, int indent) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string pad2(static_cast<std::size_t>(indent + 2), ' ');
  if (j.is_object()) {
    if (j.empty()) { out += "{}"; return; }
    out += "{\n";
    bool first = true;
    for (const auto& [k, v] : j.items()) {
      if (!first) out += ",\n";
      first = false;
      out += pad2 + json(k).dump() + ": ";
      pretty(v, out, indent + 2);
    }
    out += "\n" + pad + "}";
  } else if (j.is_array()) {
    const bool flat = std::all_of(j.begin(), j.end(), [](const json& e) { return e.is_primitive(); });
    if (flat) { out += j.dump(); return; }
    out += "[\n";
    for (std::size_t i = 0; i < j.size(); ++i) {
      out += pad2;
      pretty(j[i], out, indent + 2);
      out += i + 1 < j.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else {
    out += j.dump();
  }
}

std::optional<double> opt_number(const json* v) {
  if (!v || !v->is_number()) return std::nullopt;
  return v->get<double>();
}

/// Max distance of the sampled positions, relative to the golden diagonal; nullopt with `why` when the
/// samples cannot be compared.
std::optional<double> fingerprint_distance(const Fingerprint& now, const Fingerprint& golden, std::string& why) {
  if (now.vertices != golden.vertices) {
    why = detail::concat("vertex count ", golden.vertices, " → ", now.vertices);
    return std::nullopt;
  }
  if (now.indices != golden.indices) {
    why = "different vertex sample (fingerprint_samples changed? run --update)";
    return std::nullopt;
  }
  double d = 0.0;
  for (std::size_t i = 0; i < now.positions.size(); ++i) {
    double s = 0.0;
    for (int k = 0; k < 3; ++k) s += (now.positions[i][k] - golden.positions[i][k]) * (now.positions[i][k] - golden.positions[i][k]);
    d = std::max(d, std::sqrt(s));
  }
  return golden.diagonal > 0 ? d / golden.diagonal : d;
}

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&apos;"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 && c != '\n' && c != '\t') o += ' ';
        else o += c;
    }
  }
  return o;
}

}  // namespace

std::vector<int> spread_sample(const std::vector<int>& pool, int samples) {
  std::vector<int> idx;
  const long long size = static_cast<long long>(pool.size());
  if (size == 0 || samples <= 0) return idx;
  const long long n = std::min<long long>(size, samples);
  idx.reserve(static_cast<std::size_t>(n));
  for (long long k = 0; k < n; ++k) idx.push_back(pool[static_cast<std::size_t>(((2 * k + 1) * size) / (2 * n))]);
  return idx;
}

std::vector<int> fingerprint_indices(int vertices, const std::vector<int>& moving, int samples) {
  std::vector<int> all(static_cast<std::size_t>(std::max(vertices, 0)));
  for (int i = 0; i < vertices; ++i) all[static_cast<std::size_t>(i)] = i;
  const int half = moving.empty() ? 0 : samples / 2;
  std::vector<int> idx = spread_sample(all, samples - half);
  for (int i : spread_sample(moving, half))
    if (i >= 0 && i < vertices) idx.push_back(i);
  std::sort(idx.begin(), idx.end());
  idx.erase(std::unique(idx.begin(), idx.end()), idx.end());
  return idx;
}

Fingerprint make_fingerprint(const Positions& rest, const Positions& deformed, const std::vector<int>& moving,
                             int samples) {
  VFSD_CHECK(rest.rows() == deformed.rows(), "fingerprint: rest has ", rest.rows(), " vertices, deformed ",
             deformed.rows());
  Fingerprint f;
  f.vertices = static_cast<int>(rest.rows());
  f.diagonal = round10(bounding_box_diagonal(rest));
  f.indices = fingerprint_indices(f.vertices, moving, samples);
  for (int i : f.indices)
    f.positions.push_back({round10(deformed(i, 0)), round10(deformed(i, 1)), round10(deformed(i, 2))});
  return f;
}

CaseState case_state(const json& record, const std::string& id, std::optional<Fingerprint> fingerprint,
                     std::optional<double> speed_ratio) {
  CaseState s;
  s.id = id;
  s.scenario = json_at_path(record, "cell.scenario") ? json_at_path(record, "cell.scenario")->get<std::string>() : "";
  s.method = json_at_path(record, "cell.method") ? json_at_path(record, "cell.method")->get<std::string>() : "";
  s.amount = opt_number(json_at_path(record, "cell.amount")).value_or(0.0);
  s.status = record.value("status", "failed");
  if (record.contains("error") && record["error"].is_string()) s.error = record["error"].get<std::string>();
  const auto& names = regression_property_names();
  s.values.assign(names.size(), std::nullopt);
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "speed") {
      s.values[i] = speed_ratio;
    } else if (const char* key = record_key(names[i])) {
      auto v = opt_number(json_at_path(record, key));
      if (v && names[i] == "volume") v = std::abs(*v);
      s.values[i] = v;
    }
  }
  s.fingerprint = std::move(fingerprint);
  return s;
}

std::string golden_text(const CaseState& s) {
  json j;
  j["format"] = kGoldenFormat;
  j["case"] = s.id;
  j["scenario"] = s.scenario;
  j["method"] = s.method;
  j["amount"] = s.amount;
  j["status"] = s.status;
  j["error"] = s.error.empty() ? json(nullptr) : json(s.error);
  json values = json::object();
  const auto& names = regression_property_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "fingerprint") continue;
    values[names[i]] = s.values.size() > i && s.values[i] ? json(*s.values[i]) : json(nullptr);
  }
  j["values"] = values;
  if (s.fingerprint) {
    const Fingerprint& f = *s.fingerprint;
    json pos = json::array();
    for (const auto& p : f.positions) pos.push_back({p[0], p[1], p[2]});
    j["fingerprint"] = {{"vertices", f.vertices}, {"diagonal", f.diagonal}, {"indices", f.indices}, {"positions", pos}};
  } else {
    j["fingerprint"] = nullptr;
  }
  std::string out;
  pretty(j, out, 0);
  return out + "\n";
}

void write_golden(const fs::path& path, const CaseState& state) {
  std::error_code ec;
  fs::create_directories(path.parent_path(), ec);
  if (ec) VFSD_THROW(IoError, path.parent_path().string(), ": cannot create folder: ", ec.message());
  write_text_atomically(path, golden_text(state));
}

CaseState read_golden(const fs::path& path) {
  const std::string p = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in)
    VFSD_THROW(InvalidInput, p, ": golden record missing or unreadable (record it with vfsd regress SUITE --update)");
  std::ostringstream os;
  os << in.rdbuf();
  const json j = json::parse(os.str(), nullptr, false);
  const auto bad = [&](const std::string& why) -> CaseState {
    VFSD_THROW(InvalidInput, p, ": corrupt golden record: ", why, " (restore it from version control or rerun with --update)");
  };
  if (j.is_discarded()) return bad("not valid JSON");
  if (!j.is_object() || j.value("format", "") != kGoldenFormat)
    return bad(std::string("key 'format' is not \"") + kGoldenFormat + "\"");
  CaseState s;
  try {
    s.id = j.at("case").get<std::string>();
    // The file name is the case id (cmd_regress reads CASE.json): a record naming another case was
    // copied or renamed, and comparing with it would judge one case against another.
    if (s.id != path.stem().string())
      return bad("key 'case' is \"" + s.id + "\", but this is the record of case \"" + path.stem().string() + "\"");
    s.scenario = j.at("scenario").get<std::string>();
    s.method = j.at("method").get<std::string>();
    s.amount = j.at("amount").get<double>();
    s.status = j.at("status").get<std::string>();
    if (s.status != "ok" && s.status != "failed") return bad("key 'status' must be \"ok\" or \"failed\"");
    if (j.at("error").is_string()) s.error = j["error"].get<std::string>();
    const json& values = j.at("values");
    if (!values.is_object()) return bad("key 'values' is not an object");
    const auto& names = regression_property_names();
    s.values.assign(names.size(), std::nullopt);
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (names[i] == "fingerprint") continue;
      const json& v = values.at(names[i]);
      if (!v.is_null() && !v.is_number()) return bad("key 'values." + names[i] + "' is not a number or null");
      // Every stored value is a magnitude (|ΔV/V|, counts, errors, distances, a time ratio): a negative
      // one can only come from an edited or damaged file, and would be judged against as if measured.
      if (v.is_number() && v.get<double>() < 0)
        return bad(detail::concat("key 'values.", names[i], "': ", v.get<double>(), " is negative, but it stores a magnitude"));
      if (v.is_number()) s.values[i] = v.get<double>();
    }
    const json& f = j.at("fingerprint");
    if (!f.is_null()) {
      Fingerprint fp;
      fp.vertices = f.at("vertices").get<int>();
      fp.diagonal = f.at("diagonal").get<double>();
      fp.indices = f.at("indices").get<std::vector<int>>();
      for (const json& q : f.at("positions")) {
        if (!q.is_array() || q.size() != 3) return bad("key 'fingerprint.positions' holds a non-[x, y, z] entry");
        fp.positions.push_back({q[0].get<double>(), q[1].get<double>(), q[2].get<double>()});
      }
      if (fp.positions.size() != fp.indices.size())
        return bad(detail::concat("key 'fingerprint': ", fp.indices.size(), " indices but ", fp.positions.size(),
                                  " positions"));
      for (int i : fp.indices)
        if (i < 0 || i >= fp.vertices) return bad(detail::concat("key 'fingerprint.indices': ", i, " out of range"));
      s.fingerprint = std::move(fp);
    }
  } catch (const json::exception& e) {
    return bad(std::string("missing or mistyped key (") + e.what() + ")");
  }
  return s;
}

const char* verdict_name(Verdict v) {
  switch (v) {
    case Verdict::Better: return "better";
    case Verdict::Same: return "same";
    case Verdict::Worse: return "worse";
    case Verdict::Broken: return "broken";
  }
  return "?";
}

bool CaseReport::regressed() const {
  return std::any_of(checks.begin(), checks.end(), [](const PropertyCheck& c) {
    return c.counts && (c.verdict == Verdict::Worse || c.verdict == Verdict::Broken);
  });
}

bool CaseReport::improved() const {
  return std::any_of(checks.begin(), checks.end(),
                     [](const PropertyCheck& c) { return c.counts && c.verdict == Verdict::Better; });
}

CaseReport check_case(const CaseState& now, const CaseState& golden, const CaseProperties& properties,
                      std::optional<double> fail_on_speed) {
  CaseReport r;
  r.id = now.id;
  r.scenario = now.scenario;
  r.method = now.method;
  r.amount = now.amount;
  {
    PropertyCheck c{"status", golden.status, now.status, "-", Verdict::Same, "", true};
    if (golden.status == "ok" && now.status != "ok") {
      c.verdict = Verdict::Broken;
      c.note = now.error;
    } else if (golden.status != "ok" && now.status == "ok") {
      c.verdict = Verdict::Better;
    }
    r.checks.push_back(c);
  }
  const auto& names = regression_property_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    const PropertyRule& rule = properties.rules[i];
    if (!rule.enabled) continue;
    const bool count = is_count(name);
    PropertyCheck c;
    c.property = name;
    if (name == "fingerprint") {
      c.golden = "0";
      c.tolerance = "≤ " + fmt(rule.tolerance);
      if (!golden.fingerprint && !now.fingerprint) continue;
      if (!golden.fingerprint) {
        c.now = "-";
        c.verdict = Verdict::Better;
        c.note = "no golden positions (the golden cell had failed)";
      } else if (!now.fingerprint) {
        c.now = "null";
        c.verdict = Verdict::Broken;
        c.note = "no result";
      } else {
        std::string why;
        const auto d = fingerprint_distance(*now.fingerprint, *golden.fingerprint, why);
        c.now = d ? fmt(*d) : "null";
        if (!d) {
          c.verdict = Verdict::Broken;
          c.note = why;
        } else if (*d > rule.tolerance) {
          c.verdict = Verdict::Worse;
          c.note = "the sampled vertices moved";
        }
      }
      r.checks.push_back(c);
      continue;
    }
    // Plain doubles with flags (GCC 12 sees optionals copied out of the vectors as maybe-uninitialised).
    const bool has_g = golden.values.size() > i && golden.values[i].has_value();
    const bool has_n = now.values.size() > i && now.values[i].has_value();
    if (!has_g && !has_n) continue;  // does not apply to this case (e.g. band violations of a surface method)
    const double gv = has_g ? *golden.values[i] : 0.0, nv = has_n ? *now.values[i] : 0.0;
    c.golden = has_g ? fmt(gv, count) : "null";
    c.now = has_n ? fmt(nv, count) : "null";
    if (name == "speed") {
      const double limit = fail_on_speed ? *fail_on_speed : 1.0 + rule.tolerance;
      c.tolerance = "×" + fmt(limit) + (fail_on_speed ? "" : " (reported only)");
      c.counts = fail_on_speed.has_value();
      if (!has_g || !has_n || gv <= 0) {
        c.verdict = Verdict::Same;
        c.note = "no ratio to compare";
      } else {
        const double q = nv / gv;
        if (q > limit) {
          c.verdict = Verdict::Worse;
          c.note = "×" + fmt(q) + " slower than golden";
        } else if (q < 1.0 / limit) {
          c.verdict = Verdict::Better;
          c.note = "×" + fmt(1.0 / q) + " faster than golden";
        }
      }
      r.checks.push_back(c);
      continue;
    }
    c.tolerance = "±" + fmt(rule.tolerance, count) + (rule.max ? ", max " + fmt(*rule.max, count) : "");
    if (!has_n) {
      c.verdict = Verdict::Broken;
      c.note = "not measured now";
    } else if (rule.max && nv > *rule.max) {
      c.verdict = Verdict::Worse;
      c.note = "above max " + fmt(*rule.max, count);
    } else if (!has_g) {
      c.verdict = Verdict::Better;
      c.note = "measured now, not in the golden record";
    } else if (nv > gv + rule.tolerance) {
      c.verdict = Verdict::Worse;
    } else if (nv < gv - rule.tolerance) {
      c.verdict = Verdict::Better;
    }
    r.checks.push_back(c);
  }
  return r;
}

std::string format_report(const std::vector<CaseReport>& reports) {
  std::size_t w = 4;
  for (const auto& r : reports) w = std::max(w, r.id.size());
  std::string out;
  // Columns padded by characters, not bytes ("±", "×", "≤" are two or three bytes of UTF-8).
  const auto line = [&](const std::string& id, const std::string& property, const std::string& golden,
                        const std::string& now, const std::string& tolerance, const std::string& verdict) {
    const auto pad = [](std::string t, std::size_t width) {
      std::size_t chars = 0;
      for (unsigned char ch : t) chars += (ch & 0xC0) != 0x80;
      if (chars < width) t.append(width - chars, ' ');
      return t;
    };
    out += pad(id, w) + "  " + pad(property, 18) + "  " + pad(golden, 12) + "  " + pad(now, 12) + "  " +
           pad(tolerance, 22) + "  " + verdict + "\n";
  };
  line("case", "property", "golden", "now", "tolerance", "verdict");
  int regressed = 0, improved = 0, skipped = 0, same = 0;
  bool any_better = false;
  for (const auto& r : reports) {
    if (r.skipped) {
      ++skipped;
      line(r.id, "-", "-", "-", "-", "skipped: " + r.skip_reason);
      continue;
    }
    bool first = true;
    for (const auto& c : r.checks) {
      std::string verdict = verdict_name(c.verdict);
      if (!c.counts && c.verdict == Verdict::Worse) verdict += " (not counted)";
      if (!c.note.empty()) verdict += ": " + c.note;
      line(first ? r.id : "", c.property, c.golden, c.now, c.tolerance, verdict);
      first = false;
    }
    any_better = any_better || r.improved();
    if (r.regressed()) ++regressed;
    else if (r.improved()) ++improved;
    else ++same;
  }
  out += detail::concat(reports.size(), " cases: ", regressed, " regressed, ", improved, " better, ", same,
                        " same, ", skipped, " skipped\n");
  if (regressed > 0) {
    out += "REGRESSED:";
    for (const auto& r : reports)
      if (!r.skipped && r.regressed()) out += " " + r.id;
    out += "\n";
  }
  if (any_better)
    out += "better results are kept out of the golden records until `vfsd regress SUITE --update`\n";
  return out;
}

std::string junit_xml(const std::string& suite, const std::vector<CaseReport>& reports, double elapsed_s) {
  int failures = 0, skipped = 0;
  for (const auto& r : reports) {
    if (r.skipped) ++skipped;
    else if (r.regressed()) ++failures;
  }
  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  o << "<testsuites name=\"vfsd regress\" tests=\"" << reports.size() << "\" failures=\"" << failures
    << "\" skipped=\"" << skipped << "\" time=\"" << elapsed_s << "\">\n";
  o << "  <testsuite name=\"" << xml_escape(suite) << "\" tests=\"" << reports.size() << "\" failures=\"" << failures
    << "\" errors=\"0\" skipped=\"" << skipped << "\" time=\"" << elapsed_s << "\">\n";
  for (const auto& r : reports) {
    o << "    <testcase classname=\"" << xml_escape(suite + "." + r.scenario) << "\" name=\"" << xml_escape(r.id)
      << "\">\n";
    if (r.skipped) {
      o << "      <skipped message=\"" << xml_escape(r.skip_reason) << "\"/>\n";
    } else {
      std::string rows, failed;
      for (const auto& c : r.checks) {
        rows += detail::concat(c.property, ": golden ", c.golden, ", now ", c.now, ", tolerance ", c.tolerance, " → ",
                               verdict_name(c.verdict), c.note.empty() ? "" : " (" + c.note + ")", "\n");
        if (c.counts && (c.verdict == Verdict::Worse || c.verdict == Verdict::Broken))
          failed += (failed.empty() ? "" : "; ") + c.property + " " + verdict_name(c.verdict) + " (golden " + c.golden +
                    ", now " + c.now + ")";
      }
      if (!failed.empty())
        o << "      <failure type=\"regression\" message=\"" << xml_escape(failed) << "\">" << xml_escape(rows)
          << "</failure>\n";
      o << "      <system-out>" << xml_escape(rows) << "</system-out>\n";
    }
    o << "    </testcase>\n";
  }
  o << "  </testsuite>\n</testsuites>\n";
  return o.str();
}

std::vector<std::string> golden_changes(const std::optional<CaseState>& old, const CaseState& now) {
  if (!old) return {"new golden record"};
  std::vector<std::string> out;
  if (old->status != now.status) out.push_back("status " + old->status + " → " + now.status);
  const auto& names = regression_property_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == "fingerprint") continue;
    const auto& a = old->values.size() > i ? old->values[i] : std::nullopt;
    const auto& b = now.values.size() > i ? now.values[i] : std::nullopt;
    const bool differ = a.has_value() != b.has_value() || (a && b && *a != *b);
    // Speed differs on every run: only a change beyond 10 % is worth a line.
    if (names[i] == "speed" && a && b && *a > 0 && std::abs(*b / *a - 1.0) <= 0.1) continue;
    if (differ) out.push_back(names[i] + " " + fmt(a, is_count(names[i])) + " → " + fmt(b, is_count(names[i])));
  }
  if (old->fingerprint && now.fingerprint) {
    std::string why;
    const auto d = fingerprint_distance(*now.fingerprint, *old->fingerprint, why);
    if (!d) out.push_back("fingerprint replaced (" + why + ")");
    else if (*d > 0) out.push_back("fingerprint moved " + fmt(*d) + " × diagonal");
  } else if (old->fingerprint.has_value() != now.fingerprint.has_value()) {
    out.push_back(now.fingerprint ? "fingerprint recorded" : "fingerprint dropped (the cell failed)");
  }
  return out;
}

}  // namespace vfsd::sweep
