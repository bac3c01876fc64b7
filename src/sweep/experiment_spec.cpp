#include "sweep/experiment_spec.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "scenario/scenario.h"

namespace vfsd::sweep {

namespace {

using json = nlohmann::json;

const char* type_name(const json& j) {
  if (j.is_number_integer()) return "integer";
  if (j.is_number_float()) return "number";
  return j.type_name();
}

std::string list_of(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

/// Strict-key helpers naming the file and the dotted key in every message.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    VFSD_THROW(InvalidInput, file_, ": key '", key, "': ", problem);
  }

  void only_keys(const json& obj, const std::string& where, const std::vector<std::string>& allowed) const {
    for (const auto& [key, value] : obj.items())
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(join(where, key), "unknown key (allowed here: " + list_of(allowed) + ")");
  }

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  static std::string index(const std::string& key, std::size_t i) { return detail::concat(key, "[", i, "]"); }

  void object(const json& j, const std::string& key) const {
    if (!j.is_object()) fail(key, std::string("expected an object, got ") + type_name(j));
  }
  void array(const json& j, const std::string& key) const {
    if (!j.is_array()) fail(key, std::string("expected an array, got ") + type_name(j));
  }
  const json& require(const json& obj, const std::string& where, const std::string& key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(where, key), "missing required key");
    return *it;
  }
  double number(const json& j, const std::string& key) const {
    if (!j.is_number()) fail(key, std::string("expected a number, got ") + type_name(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  int integer(const json& j, const std::string& key, long long lo, long long hi) const {
    if (!j.is_number_integer()) fail(key, std::string("expected an integer, got ") + type_name(j));
    const bool neg = j.is_number_integer() && !j.is_number_unsigned() && j.get<long long>() < 0;
    if (!neg && j.is_number_unsigned() && j.get<unsigned long long>() > static_cast<unsigned long long>(hi))
      fail(key, detail::concat("must be in [", lo, ", ", hi, "]"));
    const long long v = j.get<long long>();
    if (v < lo || v > hi) fail(key, detail::concat("must be in [", lo, ", ", hi, "], got ", v));
    return static_cast<int>(v);
  }
  std::string string(const json& j, const std::string& key, bool non_empty = true) const {
    if (!j.is_string()) fail(key, std::string("expected a string, got ") + type_name(j));
    std::string s = j.get<std::string>();
    if (non_empty && s.empty()) fail(key, "must not be empty");
    return s;
  }
  bool boolean(const json& j, const std::string& key) const {
    if (!j.is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(j));
    return j.get<bool>();
  }

 private:
  std::string file_;
};

/// Labels become file names and CSV fields: keep them to [A-Za-z0-9_.+-].
bool is_safe_label(const std::string& s) {
  if (s.empty() || s.size() > 80 || s == "." || s == "..") return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '+';
  });
}

std::filesystem::path resolve(const std::filesystem::path& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() || base.empty() ? path : (base / path).lexically_normal();
}

ScenarioEntry parse_scenario_entry(const Reader& r, const json& j, const std::string& key,
                                   const std::filesystem::path& base, const std::vector<std::string>& methods) {
  ScenarioEntry e;
  if (j.is_string()) {
    e.file = resolve(base, r.string(j, key));
  } else {
    r.object(j, key);
    r.only_keys(j, key, {"file", "label", "optional", "mesh", "tolerance", "inner_weight", "methods", "paper"});
    e.file = resolve(base, r.string(r.require(j, key, "file"), Reader::join(key, "file")));
    if (j.contains("optional")) e.optional = r.boolean(j["optional"], Reader::join(key, "optional"));
    if (j.contains("label")) e.label = r.string(j["label"], Reader::join(key, "label"));
    if (j.contains("mesh")) {
      std::string m = r.string(j["mesh"], Reader::join(key, "mesh"));
      e.mesh = m.rfind("builtin:", 0) == 0 ? m : resolve(base, m).string();
    }
    if (j.contains("tolerance")) {
      const std::string tk = Reader::join(key, "tolerance");
      e.tolerance = r.number(j["tolerance"], tk);
      if (!(*e.tolerance > 0.0)) r.fail(tk, detail::concat("must be > 0, got ", *e.tolerance));
      if (*e.tolerance < kMinTolerance)  // as the scenario's own integration.tolerance
        r.fail(tk, detail::concat("must be at least ", kMinTolerance, " (double precision resolves no less), got ",
                                  *e.tolerance));
    }
    if (j.contains("inner_weight")) {
      const std::string wk = Reader::join(key, "inner_weight");
      e.inner_weight = r.number(j["inner_weight"], wk);
      if (!(*e.inner_weight > 0.0)) r.fail(wk, detail::concat("must be > 0, got ", *e.inner_weight));
    }
    if (j.contains("methods")) {
      const std::string mk = Reader::join(key, "methods");
      r.array(j["methods"], mk);
      if (j["methods"].empty()) r.fail(mk, "must name at least one method");
      for (std::size_t i = 0; i < j["methods"].size(); ++i) {
        std::string m = r.string(j["methods"][i], Reader::index(mk, i));
        if (std::find(methods.begin(), methods.end(), m) == methods.end())
          r.fail(Reader::index(mk, i), "method '" + m + "' is not in the experiment's methods (" + list_of(methods) + ")");
        e.methods.push_back(m);
      }
    }
    if (j.contains("paper")) {
      const std::string pk = Reader::join(key, "paper");
      r.object(j["paper"], pk);
      r.only_keys(j["paper"], pk, {"vertices", "integration_vps", "normals_vps"});
      for (const auto& [k, v] : j["paper"].items()) e.paper[k] = r.number(v, Reader::join(pk, k));
    }
  }
  if (e.label.empty()) e.label = e.file.stem().string();
  if (!is_safe_label(e.label))
    r.fail(j.is_object() && j.contains("label") ? Reader::join(key, "label") : key,
           "label '" + e.label + "' must be 1-80 characters of [A-Za-z0-9_.+-]");
  return e;
}

std::vector<double> parse_amounts(const Reader& r, const json& j) {
  std::vector<double> out;
  if (j.is_array()) {
    if (j.empty()) r.fail("amounts", "must hold at least one amount");
    for (std::size_t i = 0; i < j.size(); ++i) out.push_back(r.number(j[i], Reader::index("amounts", i)));
  } else if (j.is_object()) {
    r.only_keys(j, "amounts", {"from", "to", "steps"});
    const double from = r.number(r.require(j, "amounts", "from"), "amounts.from");
    const double to = r.number(r.require(j, "amounts", "to"), "amounts.to");
    const int steps = r.integer(r.require(j, "amounts", "steps"), "amounts.steps", 1, 10000);
    for (int i = 0; i <= steps; ++i) out.push_back(i == steps ? to : from + (to - from) * i / steps);
  } else {
    r.fail("amounts", std::string("expected an array of numbers or {\"from\",\"to\",\"steps\"}, got ") + type_name(j));
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (std::size_t k = 0; k < i; ++k)
      if (out[i] == out[k]) r.fail(Reader::index("amounts", i), detail::concat("duplicate amount ", out[i]));
  return out;
}

}  // namespace

const std::vector<std::string>& known_report_names() {
  static const std::vector<std::string> names = {"summary", "table1", "scaling"};
  return names;
}

ExperimentSpec parse_experiment(const std::string& json_text, const std::filesystem::path& source) {
  const std::string file = source.empty() ? std::string("<experiment>") : source.string();
  const Reader r(file);
  json j;
  try {
    j = json::parse(json_text);
  } catch (const json::parse_error& e) {
    VFSD_THROW(InvalidInput, file, ": not valid JSON: ", e.what());
  } catch (const json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e345'" (found by fuzzing, issue 9): bad input too.
    VFSD_THROW(InvalidInput, file, ": not valid JSON: ", e.what());
  }
  if (!j.is_object()) VFSD_THROW(InvalidInput, file, ": expected a JSON object at the top level, got ", type_name(j));
  r.only_keys(j, "", {"name", "description", "scenarios", "methods", "amounts", "repetitions", "metrics", "space_map",
                      "reports", "output"});

  ExperimentSpec s;
  s.source = source;
  const std::filesystem::path base = source.has_parent_path() ? source.parent_path() : std::filesystem::path();
  s.name = r.string(r.require(j, "", "name"), "name");
  if (j.contains("description")) s.description = r.string(j["description"], "description", false);

  // Methods first: scenario entries may restrict them.
  const json& jm = r.require(j, "", "methods");
  r.array(jm, "methods");
  if (jm.empty()) r.fail("methods", "must name at least one method");
  std::vector<std::string> method_names;
  for (std::size_t i = 0; i < jm.size(); ++i) {
    const std::string key = Reader::index("methods", i);
    MethodEntry m;
    if (jm[i].is_string()) {
      m.name = r.string(jm[i], key);
    } else {
      r.object(jm[i], key);
      r.only_keys(jm[i], key, {"name", "optional"});
      m.name = r.string(r.require(jm[i], key, "name"), Reader::join(key, "name"));
      if (jm[i].contains("optional")) m.optional = r.boolean(jm[i]["optional"], Reader::join(key, "optional"));
    }
    if (!is_safe_label(m.name)) r.fail(key, "method name '" + m.name + "' must be 1-80 characters of [A-Za-z0-9_.+-]");
    // An alias names the same method ("kelvinlets" is "kelvinlet"): compared by the registered name.
    const std::string canonical = canonical_method_name(m.name);
    if (std::find(method_names.begin(), method_names.end(), canonical) != method_names.end())
      r.fail(key, "duplicate method '" + m.name + "'" + (canonical != m.name ? " (an alias of '" + canonical + "')" : ""));
    method_names.push_back(canonical);
    s.methods.push_back(m);
  }

  const json& js = r.require(j, "", "scenarios");
  r.array(js, "scenarios");
  if (js.empty()) r.fail("scenarios", "must name at least one scenario");
  std::set<std::string> labels;
  for (std::size_t i = 0; i < js.size(); ++i) {
    const std::string key = Reader::index("scenarios", i);
    ScenarioEntry e = parse_scenario_entry(r, js[i], key, base, method_names);
    if (!labels.insert(e.label).second)
      r.fail(key, "duplicate scenario label '" + e.label + "' (give each entry a distinct \"label\")");
    s.scenarios.push_back(std::move(e));
  }

  s.amounts = parse_amounts(r, r.require(j, "", "amounts"));
  if (j.contains("repetitions")) s.repetitions = r.integer(j["repetitions"], "repetitions", 1, 1000);
  if (j.contains("space_map")) s.space_map = r.boolean(j["space_map"], "space_map");

  auto parse_names = [&](const char* key, const std::vector<std::string>& known, std::vector<std::string>& out) {
    if (!j.contains(key)) return;
    r.array(j[key], key);
    out.clear();
    for (std::size_t i = 0; i < j[key].size(); ++i) {
      std::string n = r.string(j[key][i], Reader::index(key, i));
      if (std::find(known.begin(), known.end(), n) == known.end())
        r.fail(Reader::index(key, i), "unknown name '" + n + "' (valid: " + list_of(known) + ")");
      if (std::find(out.begin(), out.end(), n) != out.end()) r.fail(Reader::index(key, i), "duplicate '" + n + "'");
      out.push_back(n);
    }
  };
  parse_names("metrics", known_metric_names(), s.metrics);
  parse_names("reports", known_report_names(), s.reports);
  if (std::find(s.reports.begin(), s.reports.end(), "summary") == s.reports.end()) s.reports.insert(s.reports.begin(), "summary");
  if (j.contains("output")) s.output = resolve(base, r.string(j["output"], "output"));
  return s;
}

ExperimentSpec load_experiment(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) VFSD_THROW(IoError, path.string(), ": cannot open experiment file");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) VFSD_THROW(IoError, path.string(), ": read failed");
  return parse_experiment(os.str(), path);
}

}  // namespace vfsd::sweep
