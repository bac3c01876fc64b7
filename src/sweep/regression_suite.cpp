#include "sweep/regression_suite.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/errors.h"

namespace vfsd::sweep {

using json = nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// The defaults of regression_suite.h, in regression_property_names() order.
std::vector<PropertyRule> default_rules() {
  return {
      {true, std::nullopt, 1e-3},  // volume (percentage points of |ΔV/V|)
      {true, std::nullopt, 0.0},   // self_intersections
      {true, std::nullopt, 0.0},   // flipped_faces
      {true, 1e-6, 1e-9},          // handle_rigidity
      {true, 0.0, 0.0},            // fixed_drift
      {true, 0.0, 0.0},            // band_violations
      {true, std::nullopt, 1e-6},  // fingerprint
      {true, std::nullopt, 0.5},   // speed
  };
}

int property_index(const std::string& name) {
  const auto& names = regression_property_names();
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string names_list() {
  std::string s;
  for (const auto& n : regression_property_names()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

class SuiteReader {
 public:
  explicit SuiteReader(std::string file) : file_(std::move(file)) {}
  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    VFSD_THROW(InvalidInput, file_, ": key '", key, "': ", problem);
  }
  void only_keys(const json& obj, const std::string& where, const std::vector<std::string>& allowed) const {
    for (const auto& [key, value] : obj.items())
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(join(where, key), "unknown key (allowed here: " + list + ")");
      }
  }
  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }
  double number(const json& j, const std::string& key) const {
    if (!j.is_number()) fail(key, std::string("expected a number, got ") + j.type_name());
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }
  double non_negative(const json& j, const std::string& key) const {
    const double v = number(j, key);
    if (v < 0) fail(key, detail::concat("must be ≥ 0, got ", v));
    return v;
  }
  std::string string(const json& j, const std::string& key) const {
    if (!j.is_string() || j.get<std::string>().empty())
      fail(key, std::string("expected a non-empty string, got ") + j.type_name());
    return j.get<std::string>();
  }

  /// A "properties" block: property name → false | true | {"max": x|null, "tolerance": t}.
  std::vector<std::pair<int, PropertyPatch>> patches(const json& j, const std::string& key) const {
    if (!j.is_object()) fail(key, std::string("expected an object, got ") + j.type_name());
    std::vector<std::pair<int, PropertyPatch>> out;
    for (const auto& [name, v] : j.items()) {
      const std::string pk = join(key, name);
      const int idx = property_index(name);
      if (idx < 0) fail(pk, "unknown property (valid: " + names_list() + ")");
      PropertyPatch p;
      if (v.is_boolean()) {
        p.enabled = v.get<bool>();
      } else if (v.is_object()) {
        p.enabled = true;
        only_keys(v, pk, {"max", "tolerance"});
        if (v.contains("max")) {
          p.sets_max = true;
          if (!v["max"].is_null()) p.max = non_negative(v["max"], join(pk, "max"));
        }
        if (v.contains("tolerance")) p.tolerance = non_negative(v["tolerance"], join(pk, "tolerance"));
      } else {
        fail(pk, std::string("expected true, false or an object {\"max\", \"tolerance\"}, got ") + v.type_name());
      }
      out.emplace_back(idx, p);
    }
    return out;
  }

 private:
  std::string file_;
};

}  // namespace

const std::vector<std::string>& regression_property_names() {
  static const std::vector<std::string> names = {"volume",          "self_intersections", "flipped_faces",
                                                 "handle_rigidity", "fixed_drift",        "band_violations",
                                                 "fingerprint",     "speed"};
  return names;
}

const PropertyRule& CaseProperties::at(const std::string& property) const {
  const int i = property_index(property);
  VFSD_CHECK(i >= 0, "unknown regression property '", property, "'");
  return rules[static_cast<std::size_t>(i)];
}

void PropertyPatch::apply(PropertyRule& rule) const {
  if (enabled) rule.enabled = *enabled;
  if (sets_max) rule.max = max;
  if (tolerance) rule.tolerance = *tolerance;
}

CaseProperties RegressionSuite::properties_of(const std::string& scenario, const std::string& method,
                                              double amount) const {
  CaseProperties p{base};
  for (const Rule& r : rules) {
    if (r.scenario && *r.scenario != scenario) continue;
    if (r.method && *r.method != method) continue;
    if (r.amount && std::abs(*r.amount - amount) > 1e-12 * std::max(1.0, std::abs(amount))) continue;
    for (const auto& [i, patch] : r.patches) patch.apply(p.rules[static_cast<std::size_t>(i)]);
  }
  return p;
}

std::string case_id(const Cell& cell) {
  const auto dash = cell.id.find('-');
  return dash == std::string::npos ? cell.id : cell.id.substr(dash + 1);
}

RegressionSuite parse_suite(const std::string& json_text, const fs::path& source) {
  const std::string file = source.empty() ? std::string("<suite>") : source.string();
  json j = json::parse(json_text, nullptr, false);
  if (j.is_discarded()) VFSD_THROW(InvalidInput, file, ": not valid JSON");
  SuiteReader r(file);
  if (!j.is_object()) r.fail("", std::string("expected an object, got ") + j.type_name());
  r.only_keys(j, "", {"name", "description", "experiment", "golden", "fingerprint_samples", "speed_reference",
                      "properties", "cases"});
  RegressionSuite s;
  s.source = source;
  if (!j.contains("name")) r.fail("name", "missing required key");
  s.name = r.string(j["name"], "name");
  if (j.contains("description")) {
    if (!j["description"].is_string()) r.fail("description", "expected a string");
    s.description = j["description"].get<std::string>();
  }
  if (!j.contains("experiment")) r.fail("experiment", "missing required key");
  if (!j["experiment"].is_object())
    r.fail("experiment", std::string("expected an object (an experiment file's keys), got ") + j["experiment"].type_name());
  json ex = j["experiment"];
  if (!ex.contains("name")) ex["name"] = s.name;
  // The experiment's messages name the suite file; its keys are the experiment file's.
  s.experiment = parse_experiment(ex.dump(), source);
  // The properties need these metrics whatever the experiment lists.
  for (const char* m : {"volume", "self_intersections", "distortion", "regions"})
    if (std::find(s.experiment.metrics.begin(), s.experiment.metrics.end(), m) == s.experiment.metrics.end() &&
        std::find(known_metric_names().begin(), known_metric_names().end(), m) != known_metric_names().end())
      s.experiment.metrics.emplace_back(m);

  const fs::path base = source.empty() ? fs::current_path() : source.parent_path();
  if (j.contains("golden")) {
    const fs::path g = r.string(j["golden"], "golden");
    s.golden_dir = g.is_absolute() ? g : base / g;
  } else {
    s.golden_dir = base / (source.stem().string() + ".golden");
  }
  s.golden_dir = s.golden_dir.lexically_normal();
  if (j.contains("fingerprint_samples")) {
    const json& f = j["fingerprint_samples"];
    if (!f.is_number_integer() || f.get<long long>() < 1 || f.get<long long>() > 100000)
      r.fail("fingerprint_samples", "expected an integer in [1, 100000], got " + f.dump());
    s.fingerprint_samples = f.get<int>();
  }
  if (j.contains("speed_reference")) {
    const json& sr = j["speed_reference"];
    if (!sr.is_object()) r.fail("speed_reference", "expected an object {\"scenario\", \"method\", \"amount\"}");
    r.only_keys(sr, "speed_reference", {"scenario", "method", "amount"});
    if (sr.contains("scenario")) s.reference_scenario = r.string(sr["scenario"], "speed_reference.scenario");
    if (sr.contains("method")) s.reference_method = r.string(sr["method"], "speed_reference.method");
    if (sr.contains("amount")) s.reference_amount = r.number(sr["amount"], "speed_reference.amount");
    bool found = false;
    for (const Cell& c : enumerate_cells(s.experiment)) {
      const auto& e = s.experiment.scenarios[static_cast<std::size_t>(c.scenario)];
      const auto& m = s.experiment.methods[static_cast<std::size_t>(c.method)];
      found = found || ((!s.reference_scenario || e.label == *s.reference_scenario) &&
                        (!s.reference_method || m.name == *s.reference_method) &&
                        (!s.reference_amount || c.amount == *s.reference_amount));
    }
    if (!found) r.fail("speed_reference", "matches no cell of the experiment");
  }
  s.base = default_rules();
  if (j.contains("properties"))
    for (const auto& [i, p] : r.patches(j["properties"], "properties")) p.apply(s.base[static_cast<std::size_t>(i)]);
  if (j.contains("cases")) {
    if (!j["cases"].is_array()) r.fail("cases", std::string("expected an array, got ") + j["cases"].type_name());
    for (std::size_t i = 0; i < j["cases"].size(); ++i) {
      const std::string ck = detail::concat("cases[", i, "]");
      const json& c = j["cases"][i];
      if (!c.is_object()) r.fail(ck, std::string("expected an object, got ") + c.type_name());
      r.only_keys(c, ck, {"scenario", "method", "amount", "properties"});
      RegressionSuite::Rule rule;
      if (c.contains("scenario")) {
        rule.scenario = r.string(c["scenario"], ck + ".scenario");
        const auto& sc = s.experiment.scenarios;
        if (std::none_of(sc.begin(), sc.end(), [&](const ScenarioEntry& e) { return e.label == *rule.scenario; }))
          r.fail(ck + ".scenario", "no scenario of the experiment is labelled '" + *rule.scenario + "'");
      }
      if (c.contains("method")) {
        rule.method = r.string(c["method"], ck + ".method");
        const auto& ms = s.experiment.methods;
        if (std::none_of(ms.begin(), ms.end(), [&](const MethodEntry& m) { return m.name == *rule.method; }))
          r.fail(ck + ".method", "method '" + *rule.method + "' is not in the experiment's methods");
      }
      if (c.contains("amount")) rule.amount = r.number(c["amount"], ck + ".amount");
      if (!c.contains("properties")) r.fail(ck + ".properties", "missing required key");
      rule.patches = r.patches(c["properties"], ck + ".properties");
      s.rules.push_back(std::move(rule));
    }
  }
  return s;
}

RegressionSuite load_suite(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) VFSD_THROW(IoError, path.string(), ": cannot read the suite file");
  std::ostringstream os;
  os << in.rdbuf();
  return parse_suite(os.str(), path);
}

}  // namespace vfsd::sweep
