#include "scenario/problem_builder.h"

#include <cmath>

#include "core/errors.h"
#include "deform/central_boundary.h"
#include "deform/controls.h"
#include "mesh/io.h"

namespace vfsd {

namespace {
std::string label(const Scenario& s) {
  return s.source.empty() ? "scenario '" + s.name + "'" : s.source.string();
}
}  // namespace

Mesh load_scenario_mesh(const Scenario& s) {
  return load_mesh(s.mesh);
}

RigidMotion scenario_motion(const Scenario& s) {
  const MotionSpec& m = s.motion;
  const double deg = M_PI / 180.0;
  const Eigen::Vector3d centre_t = [&] {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const auto& p : s.inner.points) c += p;
    return Eigen::Vector3d(c / static_cast<double>(s.inner.points.size()));
  }();
  switch (m.type) {
    case MotionType::Rotate:
      VFSD_CHECK(s.joint.has_value(), label(s), ": key 'handle.joint': required by a rotation");
      if (m.knob_to) return rotation_from_knob(s.knob, *m.knob_to, *s.joint);
      VFSD_CHECK(m.axis && m.angle_deg, label(s), ": key 'motion': rotate needs axis and angle_deg, or knob_to");
      return RigidMotion::rotation(*m.axis, *m.angle_deg * deg, *s.joint);
    case MotionType::Translate:
      if (m.knob_to) return translation_from_knob(s.knob, *m.knob_to, centre_t);
      VFSD_CHECK(m.offset.has_value(), label(s), ": key 'motion': translate needs offset or knob_to");
      return RigidMotion::translation(*m.offset, centre_t);
    case MotionType::Twist:
      VFSD_CHECK(s.joint.has_value(), label(s), ": key 'handle.joint': required by a twist");
      VFSD_CHECK(m.angle_deg.has_value(), label(s), ": key 'motion.angle_deg': required by a twist");
      return twist_from_knob(s.knob, *s.joint, *m.angle_deg * deg);
  }
  VFSD_THROW(InvalidInput, label(s), ": key 'motion.type': unknown");
}

std::shared_ptr<Problem> build_problem(const Scenario& s) { return build_problem(s, load_scenario_mesh(s)); }

std::shared_ptr<Problem> build_problem(const Scenario& s, Mesh rest) {
  try {
    Boundaries b{PolygonDistance(s.inner.points, s.k), PolygonDistance(s.outer.points, s.k),
                 BlendParams{s.inner.threshold, s.outer.threshold, s.inner.weight, s.outer.weight}};
    const RigidMotion motion = scenario_motion(s);
    IntegratorSettings is;
    is.method = s.integration.method == IntegratorType::Rk4 ? Integrator::Rk4 : Integrator::Dopri5;
    is.rk4_steps = s.integration.steps;
    const double diag = bounding_box_diagonal(rest.V);
    is.atol = s.integration.tolerance * diag;
    is.h_initial = s.integration.h_initial;
    is.h_max = s.integration.h_max;
    const bool quadratic = s.motion.type == MotionType::Twist && s.motion.quadratic_twist;
    auto problem = make_problem(s.name, std::move(rest), std::move(b), s.knob, motion, is, quadratic);
    problem->refine = s.refine;
    if (s.central_auto)
      VFSD_THROW(InvalidInput, "key 'boundaries.central': 'auto' is placed by plane slicing, which only vfsd deform "
                 "does (--central auto); give the polygon here");
    if (s.central)
      problem->central = make_central_stages(
          *problem, CentralBoundary{s.central->points, s.central->threshold, s.central->weight, s.central_fraction,
                                    "scenario"});
    return problem;
  } catch (const InvalidInput& e) {
    const std::string what = e.what();
    const std::string prefix = label(s) + ": ";
    if (what.rfind(prefix, 0) == 0) throw;
    throw InvalidInput(prefix + what);
  }
}

}  // namespace vfsd
