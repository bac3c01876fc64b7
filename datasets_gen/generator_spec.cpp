#include "datasets_gen/generator_spec.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "core/errors.h"

namespace vfsd::datasets {

using nlohmann::json;

std::string GeneratorSpec::label() const {
  return "spec '" + name + "'" + (source.empty() ? std::string() : " (" + source.string() + ")");
}

namespace {
struct Ctx {
  std::string where;
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    VFSD_THROW(InvalidInput, where, ": key '", key, "': ", why);
  }
};

void only_keys(const Ctx& c, const json& j, const std::string& prefix, const std::set<std::string>& allowed) {
  if (!j.is_object()) c.fail(prefix.empty() ? "(root)" : prefix, "must be an object");
  for (const auto& [k, v] : j.items())
    if (!allowed.count(k)) c.fail(prefix.empty() ? k : prefix + "." + k, "unknown key");
}

Eigen::Vector3d vec3(const Ctx& c, const json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 3) c.fail(key, "must be an array of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    if (!j[i].is_number()) c.fail(key, "must be an array of 3 numbers");
    v[i] = j[i].get<double>();
  }
  if (!v.allFinite()) c.fail(key, "must be finite");
  return v;
}

double number(const Ctx& c, const json& j, const std::string& key, bool positive = true) {
  if (!j.is_number()) c.fail(key, "must be a number");
  const double v = j.get<double>();
  if (!std::isfinite(v) || (positive && v <= 0)) c.fail(key, "must be a finite positive number");
  return v;
}

PlacementSpec placement(const Ctx& c, const json& j, const std::string& key) {
  only_keys(c, j, key, {"plane", "seed", "points", "threshold_ratio", "weight"});
  PlacementSpec p;
  if (!j.contains("plane")) c.fail(key + ".plane", "required");
  only_keys(c, j["plane"], key + ".plane", {"point", "normal"});
  if (!j["plane"].contains("point") || !j["plane"].contains("normal")) c.fail(key + ".plane", "needs point and normal");
  p.plane_point = vec3(c, j["plane"]["point"], key + ".plane.point");
  p.plane_normal = vec3(c, j["plane"]["normal"], key + ".plane.normal");
  if (p.plane_normal.norm() == 0) c.fail(key + ".plane.normal", "must be non-zero");
  p.plane_normal.normalize();
  if (j.contains("seed")) p.seed = vec3(c, j["seed"], key + ".seed");
  if (j.contains("points")) {
    if (!j["points"].is_number_integer() || j["points"].get<int>() < 3) c.fail(key + ".points", "must be an integer >= 3");
    p.points = j["points"].get<int>();
  }
  if (j.contains("threshold_ratio")) p.threshold_ratio = number(c, j["threshold_ratio"], key + ".threshold_ratio");
  if (j.contains("weight")) p.weight = number(c, j["weight"], key + ".weight");
  return p;
}
}  // namespace

GeneratorSpec parse_generator_spec(const std::string& text, const std::filesystem::path& source) {
  Ctx c{source.empty() ? std::string("spec") : source.string()};
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    VFSD_THROW(InvalidInput, c.where, ": not valid JSON: ", e.what());
  }
  if (j.is_object() && j.contains("name") && j["name"].is_string())
    c.where = "spec '" + j["name"].get<std::string>() + "' (" + c.where + ")";
  only_keys(c, j, "", {"name", "figure", "description", "mesh", "inner", "outer", "threshold_factor", "max_ratio",
                       "min_ratio", "refine", "refine_to_vertices", "max_seed_distance", "knob", "joint", "joint_offset", "motion",
                       "integration"});
  GeneratorSpec s;
  s.source = source;
  for (const char* k : {"name", "mesh", "inner", "outer", "motion"})
    if (!j.contains(k)) c.fail(k, "required");
  if (!j["name"].is_string() || j["name"].get<std::string>().empty()) c.fail("name", "must be a non-empty string");
  s.name = j["name"];
  for (const auto& ch : s.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-')) c.fail("name", "use [A-Za-z0-9_-] only");
  if (j.contains("figure")) s.figure = j["figure"].get<std::string>();
  if (j.contains("description")) s.description = j["description"].get<std::string>();
  if (!j["mesh"].is_string()) c.fail("mesh", "must be a string");
  s.mesh = j["mesh"];
  s.inner = placement(c, j["inner"], "inner");
  s.outer = placement(c, j["outer"], "outer");
  if (j.contains("threshold_factor")) s.threshold_factor = number(c, j["threshold_factor"], "threshold_factor");
  if (s.threshold_factor <= 1.0) c.fail("threshold_factor", "must be > 1 (2t must exceed the local edge length)");
  if (j.contains("max_ratio")) s.max_ratio = number(c, j["max_ratio"], "max_ratio");
  if (j.contains("min_ratio")) s.min_ratio = number(c, j["min_ratio"], "min_ratio");
  if (j.contains("refine")) {
    if (!j["refine"].is_boolean()) c.fail("refine", "must be true or false");
    s.refine = j["refine"];
  }
  if (j.contains("refine_to_vertices")) {
    if (!j["refine_to_vertices"].is_number_integer() || j["refine_to_vertices"].get<long long>() < 1 ||
        j["refine_to_vertices"].get<long long>() > 20000000)
      c.fail("refine_to_vertices", "must be an integer in [1, 20000000]");
    s.refine_to_vertices = j["refine_to_vertices"].get<int>();
  }
  if (j.contains("max_seed_distance")) s.max_seed_distance = number(c, j["max_seed_distance"], "max_seed_distance");
  if (j.contains("knob")) s.knob = vec3(c, j["knob"], "knob");
  if (j.contains("joint")) {
    const json& jj = j["joint"];
    if (jj.is_array()) {
      s.joint_mode = JointMode::Point;
      s.joint_point = vec3(c, jj, "joint");
    } else {
      only_keys(c, jj, "joint", {"between", "inner_centroid"});
      if (jj.contains("between")) {
        s.joint_mode = JointMode::Between;
        s.joint_fraction = number(c, jj["between"], "joint.between", false);
      } else {
        s.joint_mode = JointMode::InnerCentroid;
      }
    }
  }
  if (j.contains("joint_offset")) s.joint_offset = vec3(c, j["joint_offset"], "joint_offset");
  if (!j["motion"].is_object()) c.fail("motion", "must be an object");
  s.motion_json = j["motion"].dump();
  if (j.contains("integration")) {
    if (!j["integration"].is_object()) c.fail("integration", "must be an object");
    s.integration_json = j["integration"].dump();
  }
  return s;
}

GeneratorSpec load_generator_spec(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) VFSD_THROW(IoError, path.string(), ": cannot read the spec");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_generator_spec(ss.str(), path);
}

}  // namespace vfsd::datasets
