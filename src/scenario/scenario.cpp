#include "scenario/scenario.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/errors.h"

namespace vfsd {

namespace {

using json = nlohmann::json;

const char* type_name(const json& j) {
  if (j.is_number_integer()) return "integer";
  if (j.is_number_float()) return "number";
  return j.type_name();
}

/// Parsing context: the file name used in messages and strict-key helpers.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& problem) const {
    VFSD_THROW(InvalidInput, file_, ": key '", key, "': ", problem);
  }

  /// Every key of `obj` must be in `allowed`.
  void only_keys(const json& obj, const std::string& where, std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, value] : obj.items()) {
      bool ok = false;
      for (auto a : allowed) ok = ok || a == key;
      if (ok) continue;
      std::string list;
      for (auto a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(join(where, key), "unknown key (allowed here: " + list + ")");
    }
  }

  static std::string join(const std::string& where, const std::string& key) {
    return where.empty() ? key : where + "." + key;
  }

  const json& object(const json& j, const std::string& key) const {
    if (!j.is_object()) fail(key, std::string("expected an object, got ") + type_name(j));
    return j;
  }

  const json& require(const json& obj, const std::string& where, const std::string& key) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(join(where, key), "missing required key");
    return *it;
  }

  const json* optional(const json& obj, const std::string& key) const {
    const auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  double number(const json& j, const std::string& key) const {
    if (!j.is_number()) fail(key, std::string("expected a number, got ") + type_name(j));
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(key, "must be a finite number");
    return v;
  }

  double positive(const json& j, const std::string& key) const {
    const double v = number(j, key);
    if (!(v > 0.0)) fail(key, detail::concat("must be > 0, got ", v));
    return v;
  }

  int integer(const json& j, const std::string& key) const {
    if (!j.is_number_integer()) fail(key, std::string("expected an integer, got ") + type_name(j));
    if (j.is_number_unsigned() ? j.get<std::uint64_t>() > static_cast<std::uint64_t>(INT32_MAX)
                               : (j.get<std::int64_t>() > INT32_MAX || j.get<std::int64_t>() < INT32_MIN))
      fail(key, "integer out of range");
    return j.get<int>();
  }

  bool boolean(const json& j, const std::string& key) const {
    if (!j.is_boolean()) fail(key, std::string("expected true or false, got ") + type_name(j));
    return j.get<bool>();
  }

  std::string string(const json& j, const std::string& key) const {
    if (!j.is_string()) fail(key, std::string("expected a string, got ") + type_name(j));
    return j.get<std::string>();
  }

  Eigen::Vector3d vec3(const json& j, const std::string& key) const {
    if (!j.is_array() || j.size() != 3) fail(key, "expected an array of 3 numbers [x, y, z]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = number(j[static_cast<std::size_t>(i)], detail::concat(key, "[", i, "]"));
    return v;
  }

 private:
  std::string file_;
};

BoundarySpec parse_boundary(const Reader& r, const json& j, const std::string& where) {
  r.object(j, where);
  r.only_keys(j, where, {"points", "threshold", "weight"});
  BoundarySpec b;
  const std::string pkey = Reader::join(where, "points");
  const json& pts = r.require(j, where, "points");
  if (!pts.is_array()) r.fail(pkey, std::string("expected an array of [x, y, z] points, got ") + type_name(pts));
  if (pts.size() < 3) r.fail(pkey, detail::concat("a closed polygon needs at least 3 points, got ", pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) b.points.push_back(r.vec3(pts[i], detail::concat(pkey, "[", i, "]")));
  b.threshold = r.positive(r.require(j, where, "threshold"), Reader::join(where, "threshold"));
  if (const json* w = r.optional(j, "weight")) b.weight = r.positive(*w, Reader::join(where, "weight"));
  return b;
}

MotionSpec parse_motion(const Reader& r, const json& j) {
  r.object(j, "motion");
  MotionSpec m;
  const std::string type = r.string(r.require(j, "motion", "type"), "motion.type");
  if (type == "rotate") {
    m.type = MotionType::Rotate;
    r.only_keys(j, "motion", {"type", "axis", "angle_deg", "knob_to"});
    const json* axis = r.optional(j, "axis");
    const json* knob_to = r.optional(j, "knob_to");
    if (axis && knob_to) r.fail("motion.axis", "give either 'axis' with 'angle_deg' or 'knob_to', not both");
    if (!axis && !knob_to) r.fail("motion.axis", "rotate needs 'axis' with 'angle_deg', or 'knob_to'");
    if (axis) {
      m.axis = r.vec3(*axis, "motion.axis");
      if (!(m.axis->norm() > 0.0)) r.fail("motion.axis", "must be a non-zero vector");
      m.angle_deg = r.number(r.require(j, "motion", "angle_deg"), "motion.angle_deg");
    } else {
      if (r.optional(j, "angle_deg"))
        r.fail("motion.angle_deg", "not used with 'knob_to' (the angle comes from the drag)");
      m.knob_to = r.vec3(*knob_to, "motion.knob_to");
    }
  } else if (type == "translate") {
    m.type = MotionType::Translate;
    r.only_keys(j, "motion", {"type", "offset", "knob_to"});
    const json* offset = r.optional(j, "offset");
    const json* knob_to = r.optional(j, "knob_to");
    if (offset && knob_to) r.fail("motion.offset", "give either 'offset' or 'knob_to', not both");
    if (!offset && !knob_to) r.fail("motion.offset", "translate needs 'offset' or 'knob_to'");
    if (offset) m.offset = r.vec3(*offset, "motion.offset");
    else m.knob_to = r.vec3(*knob_to, "motion.knob_to");
  } else if (type == "twist") {
    m.type = MotionType::Twist;
    r.only_keys(j, "motion", {"type", "angle_deg", "field"});
    m.angle_deg = r.number(r.require(j, "motion", "angle_deg"), "motion.angle_deg");
    if (const json* field = r.optional(j, "field")) {
      const std::string f = r.string(*field, "motion.field");
      if (f == "quadratic") m.quadratic_twist = true;
      else if (f != "rotation") r.fail("motion.field", "must be 'rotation' or 'quadratic', got '" + f + "'");
    }
  } else {
    r.fail("motion.type", "must be 'rotate', 'translate' or 'twist', got '" + type + "'");
  }
  return m;
}

IntegrationSpec parse_integration(const Reader& r, const json& j) {
  r.object(j, "integration");
  r.only_keys(j, "integration", {"method", "tolerance", "steps", "h_initial", "h_max"});
  IntegrationSpec s;
  if (const json* method = r.optional(j, "method")) {
    const std::string m = r.string(*method, "integration.method");
    if (m == "dopri5") s.method = IntegratorType::Dopri5;
    else if (m == "rk4") s.method = IntegratorType::Rk4;
    else r.fail("integration.method", "must be 'dopri5' or 'rk4', got '" + m + "'");
  }
  if (const json* tol = r.optional(j, "tolerance")) {
    if (s.method != IntegratorType::Dopri5) r.fail("integration.tolerance", "only used by method 'dopri5'");
    s.tolerance = r.positive(*tol, "integration.tolerance");
    // Relative to the diagonal; positions round at about 1.1e-16 of their magnitude, so tighter
    // tolerances shrink steps below h_min (the 90° cylinder bend fails at 3e-16, docs/design.md).
    if (s.tolerance < kMinTolerance)
      r.fail("integration.tolerance", detail::concat("must be at least ", kMinTolerance,
                                                     " (double precision resolves no less), got ", s.tolerance));
  }
  if (const json* steps = r.optional(j, "steps")) {
    if (s.method != IntegratorType::Rk4) r.fail("integration.steps", "only used by method 'rk4'");
    s.steps = r.integer(*steps, "integration.steps");
    if (s.steps < 1) r.fail("integration.steps", detail::concat("must be >= 1, got ", s.steps));
  }
  for (const auto& [key, value] : {std::pair{"h_initial", &s.h_initial}, std::pair{"h_max", &s.h_max}})
    if (const json* h = r.optional(j, key)) {
      const std::string name = std::string("integration.") + key;
      if (s.method != IntegratorType::Dopri5) r.fail(name, "only used by method 'dopri5'");
      *value = r.positive(*h, name);
      if (*value > 1.0) r.fail(name, detail::concat("must be <= 1 (the time interval), got ", *value));
    }
  return s;
}

RefineSettings parse_refine(const Reader& r, const json& j) {
  r.object(j, "refine");
  r.only_keys(j, "refine", {"epsilon", "max_vertices", "relative", "normal_angle_deg", "noise_factor", "split_deformed",
                               "coherent_steps", "fold_rounds"});
  RefineSettings s;
  if (const json* e = r.optional(j, "epsilon")) s.epsilon = r.positive(*e, "refine.epsilon");
  if (const json* m = r.optional(j, "max_vertices")) {
    s.max_vertices = r.integer(*m, "refine.max_vertices");
    if (s.max_vertices < 0) r.fail("refine.max_vertices", detail::concat("must be >= 0 (0: 8 x the vertices), got ", s.max_vertices));
  }
  if (const json* x = r.optional(j, "relative")) {
    s.relative = r.number(*x, "refine.relative");
    if (s.relative < 0.0) r.fail("refine.relative", detail::concat("must be >= 0 (0: off), got ", s.relative));
  }
  if (const json* a = r.optional(j, "normal_angle_deg")) {
    s.normal_angle_deg = r.number(*a, "refine.normal_angle_deg");
    if (s.normal_angle_deg < 0.0 || s.normal_angle_deg >= 180.0)
      r.fail("refine.normal_angle_deg", detail::concat("must be in [0, 180) (0: off), got ", s.normal_angle_deg));
  }
  if (const json* x = r.optional(j, "noise_factor")) {
    s.noise_factor = r.number(*x, "refine.noise_factor");
    if (s.noise_factor < 0.0) r.fail("refine.noise_factor", detail::concat("must be >= 0 (0: no floor), got ", s.noise_factor));
  }
  if (const json* x = r.optional(j, "split_deformed")) s.split_deformed = r.boolean(*x, "refine.split_deformed");
  if (const json* x = r.optional(j, "coherent_steps")) {
    const long long n = r.integer(*x, "refine.coherent_steps");
    if (n < -1 || n > 100000)
      r.fail("refine.coherent_steps", detail::concat("must be -1 (auto), 0 (never) or 1..100000 RK4 steps, got ", n));
    s.coherent_steps = static_cast<int>(n);
  }
  if (const json* x = r.optional(j, "fold_rounds")) {
    s.fold_rounds = r.integer(*x, "refine.fold_rounds");
    if (s.fold_rounds < 0) r.fail("refine.fold_rounds", detail::concat("must be >= 0 (0: off), got ", s.fold_rounds));
  }
  return s;
}

json vec_json(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json boundary_json(const BoundarySpec& b) {
  json pts = json::array();
  for (const auto& p : b.points) pts.push_back(vec_json(p));
  return {{"points", pts}, {"threshold", b.threshold}, {"weight", b.weight}};
}

std::string file_label(const std::filesystem::path& source) {
  return source.empty() ? std::string("<string>") : source.string();
}

}  // namespace

Scenario parse_scenario(const std::string& json_text, const std::filesystem::path& source) {
  const std::string file = file_label(source);
  json root;
  try {
    root = json::parse(json_text);
  } catch (const json::parse_error& e) {
    // e.what() is "[json.exception.parse_error.101] parse error at line 1, column 2: ..."; keep the tail.
    std::string what = e.what();
    const auto colon = what.find(": ");
    const std::string detail_text = colon == std::string::npos ? what : what.substr(colon + 2);
    VFSD_THROW(InvalidInput, file, ": JSON parse error at byte ", e.byte, ": ", detail_text);
  } catch (const json::exception& e) {
    // e.g. out_of_range.406 "number overflow parsing '1e999'": not finite, so not a valid number.
    std::string what = e.what();
    const auto bracket = what.find("] ");
    VFSD_THROW(InvalidInput, file, ": JSON parse error: ",
               bracket == std::string::npos ? what : what.substr(bracket + 2));
  }
  const Reader r(file);
  if (!root.is_object()) VFSD_THROW(InvalidInput, file, ": expected a JSON object at the top level, got ",
                                    type_name(root));
  r.only_keys(root, "", {"name", "mesh", "boundaries", "handle", "motion", "integration", "refine"});

  Scenario s;
  s.source = source;
  if (const json* name = r.optional(root, "name")) s.name = r.string(*name, "name");
  else s.name = source.empty() ? std::string("unnamed") : source.stem().string();

  s.mesh = r.string(r.require(root, "", "mesh"), "mesh");
  if (s.mesh.empty()) r.fail("mesh", "must not be empty");
  if (s.mesh.rfind("builtin:", 0) != 0) {
    const std::filesystem::path mesh_path(s.mesh);
    if (mesh_path.is_relative() && source.has_parent_path())
      s.mesh = (source.parent_path() / mesh_path).lexically_normal().string();
  }

  const json& boundaries = r.object(r.require(root, "", "boundaries"), "boundaries");
  r.only_keys(boundaries, "boundaries", {"k", "inner", "outer", "central", "central_fraction"});
  if (const json* k = r.optional(boundaries, "k")) {
    s.k = r.integer(*k, "boundaries.k");
    if (s.k < 1) r.fail("boundaries.k", detail::concat("must be >= 1, got ", s.k));
  }
  s.inner = parse_boundary(r, r.require(boundaries, "boundaries", "inner"), "boundaries.inner");
  s.outer = parse_boundary(r, r.require(boundaries, "boundaries", "outer"), "boundaries.outer");
  if (const json* central = r.optional(boundaries, "central")) {
    if (central->is_string()) {
      const std::string v = central->get<std::string>();
      if (v != "auto") r.fail("boundaries.central", "must be a boundary object or 'auto', got '" + v + "'");
      s.central_auto = true;
    } else {
      s.central = parse_boundary(r, *central, "boundaries.central");
    }
  }
  if (const json* f = r.optional(boundaries, "central_fraction")) {
    if (!s.central && !s.central_auto) r.fail("boundaries.central_fraction", "needs 'boundaries.central'");
    const double a = r.number(*f, "boundaries.central_fraction");
    if (!(a > 0.0 && a < 1.0)) r.fail("boundaries.central_fraction", detail::concat("must be in (0, 1), got ", a));
    s.central_fraction = a;
  }

  const json& handle = r.object(r.require(root, "", "handle"), "handle");
  r.only_keys(handle, "handle", {"knob", "joint"});
  s.knob = r.vec3(r.require(handle, "handle", "knob"), "handle.knob");
  if (const json* joint = r.optional(handle, "joint")) s.joint = r.vec3(*joint, "handle.joint");

  s.motion = parse_motion(r, r.require(root, "", "motion"));
  if (s.motion.type != MotionType::Translate && !s.joint)
    r.fail("handle.joint", std::string("required by motion type '") +
                               (s.motion.type == MotionType::Rotate ? "rotate" : "twist") + "' (the rotation centre)");

  if (const json* integration = r.optional(root, "integration")) s.integration = parse_integration(r, *integration);
  if (const json* refine = r.optional(root, "refine")) s.refine = parse_refine(r, *refine);
  return s;
}

Scenario load_scenario(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) VFSD_THROW(IoError, path.string(), ": cannot open: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) VFSD_THROW(IoError, path.string(), ": cannot open: ", std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) VFSD_THROW(IoError, path.string(), ": read failed");
  return parse_scenario(text.str(), path);
}

std::string scenario_to_json(const Scenario& s) {
  json root;
  root["name"] = s.name;
  // Written relative to the scenario's folder when it was resolved from one, so that the text
  // parses back to the same Scenario with the same source.
  std::string mesh = s.mesh;
  if (mesh.rfind("builtin:", 0) != 0 && s.source.has_parent_path()) {
    const std::filesystem::path p(mesh);
    if (p.is_relative()) {
      const auto rel = p.lexically_relative(s.source.parent_path());
      if (!rel.empty()) mesh = rel.string();
    }
  }
  root["mesh"] = mesh;
  root["boundaries"] = {{"k", s.k}, {"inner", boundary_json(s.inner)}, {"outer", boundary_json(s.outer)}};
  if (s.central) root["boundaries"]["central"] = boundary_json(*s.central);
  else if (s.central_auto) root["boundaries"]["central"] = "auto";
  if (s.central_fraction) root["boundaries"]["central_fraction"] = *s.central_fraction;
  json handle = {{"knob", vec_json(s.knob)}};
  if (s.joint) handle["joint"] = vec_json(*s.joint);
  root["handle"] = handle;

  json motion;
  const MotionSpec& m = s.motion;
  switch (m.type) {
    case MotionType::Rotate:
      motion["type"] = "rotate";
      if (m.knob_to) {
        motion["knob_to"] = vec_json(*m.knob_to);
      } else {
        if (m.axis) motion["axis"] = vec_json(*m.axis);
        if (m.angle_deg) motion["angle_deg"] = *m.angle_deg;
      }
      break;
    case MotionType::Translate:
      motion["type"] = "translate";
      if (m.offset) motion["offset"] = vec_json(*m.offset);
      else if (m.knob_to) motion["knob_to"] = vec_json(*m.knob_to);
      break;
    case MotionType::Twist:
      motion["type"] = "twist";
      if (m.angle_deg) motion["angle_deg"] = *m.angle_deg;
      motion["field"] = m.quadratic_twist ? "quadratic" : "rotation";
      break;
  }
  root["motion"] = motion;

  json integration;
  if (s.integration.method == IntegratorType::Dopri5) {
    integration["method"] = "dopri5";
    integration["tolerance"] = s.integration.tolerance;
    const IntegrationSpec defaults;  // the step limits only where set, so written scenarios stay as they were
    if (s.integration.h_initial != defaults.h_initial) integration["h_initial"] = s.integration.h_initial;
    if (s.integration.h_max != defaults.h_max) integration["h_max"] = s.integration.h_max;
  } else {
    integration["method"] = "rk4";
    integration["steps"] = s.integration.steps;
  }
  root["integration"] = integration;
  if (s.refine)
    root["refine"] = {{"epsilon", s.refine->epsilon},
                      {"max_vertices", s.refine->max_vertices},
                      {"relative", s.refine->relative},
                      {"normal_angle_deg", s.refine->normal_angle_deg},
                      {"noise_factor", s.refine->noise_factor},
                      {"split_deformed", s.refine->split_deformed},
                      {"coherent_steps", s.refine->coherent_steps},
                      {"fold_rounds", s.refine->fold_rounds}};
  return root.dump(2) + "\n";
}

}  // namespace vfsd
