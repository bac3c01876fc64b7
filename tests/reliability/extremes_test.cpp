// Issue 9, point 3: numerical extremes. Each case is either computed correctly (small volume change, no
// band violations, finite everywhere) or refused with a clear InvalidInput; never NaN or Inf.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/errors.h"
#include "field/deformation_field.h"
#include "field/polygon_distance.h"
#include "mesh/builtin.h"
#include "reliability_support.h"

namespace vfsd::reliability {
namespace {

using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::HasSubstr;

DeformResult deform(const std::shared_ptr<Problem>& p, double amount = 1.0, KernelPath kernel = KernelPath::Fastest) {
  VfsdDeformer d({.kernel = kernel});
  d.prepare(p);
  return d.deform(amount);
}

/// Runs the case and returns the InvalidInput message ("" when it was accepted).
std::string refusal(const CylinderScenario& c) {
  try {
    const auto p = cylinder_problem(c);
    (void)deform(p);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

void expect_valid(const std::shared_ptr<Problem>& p, const DeformResult& r, double max_volume_change) {
  ASSERT_TRUE(r.positions.allFinite());
  ASSERT_TRUE(r.normals.allFinite());
  ASSERT_TRUE(r.integration.has_value());
  EXPECT_EQ(r.integration->band_violations, 0);
  EXPECT_LT(std::abs(volume_change(*p, r.positions)), max_volume_change);
  // O ∪ Fx bit-identical.
  for (int v = 0; v < p->rest.num_vertices(); ++v) {
    if (p->regions.labels[v] == Region::Fixed || p->regions.labels[v] == Region::OuterBand) {
      ASSERT_TRUE((r.positions.row(v).array() == p->rest.V.row(v).array()).all()) << "vertex " << v;
    }
  }
}

// ---- bends ------------------------------------------------------------------------------------------

TEST(Extremes, Bend179_9AboutTheMidJointIsRefusedByThePreflight) {
  // The joint lies midway between the rings: at ~180° the inner ring lands on the outer one (docs/method.md §6.2).
  CylinderScenario c;
  c.angle_deg = 179.9;
  EXPECT_THAT(refusal(c), AllOf(HasSubstr("pre-flight"), HasSubstr("amount 1")));
}

TEST(Extremes, Bend179_9AboutAnOffsetJointIsComputed) {
  // The same bend about a joint beside the cylinder, away from the outer ring: the handle swings round
  // to the side (a U-turn) and the tubes never meet. The short support is stretched about 5×, so the
  // discrete volume error of the coarse mesh (docs/method.md §6.8 (i)) is large (measured 2.4 % at 32×40), but
  // it is discretisation, not the flow: it falls with refinement and no vertex enters a tube.
  CylinderScenario c;
  c.z_inner = 2.6;
  c.z_outer = 1.4;
  c.joint = {0, 2, 2};
  c.angle_deg = -179.9;
  const auto p = cylinder_problem(c);
  const DeformResult r = deform(p);
  expect_valid(p, r, 4e-2);
  // The handle really turned: the knob's vertex went to the far side of the joint.
  const Eigen::Vector3d k = r.positions.row(p->regions.knob_vertex);
  EXPECT_GT(k.y(), 3.0);
  CylinderScenario fine = c;
  fine.segments = 64;
  fine.rings = 80;
  const auto pf = cylinder_problem(fine);
  const DeformResult rf = deform(pf);
  expect_valid(pf, rf, 4e-2);
  EXPECT_LT(std::abs(volume_change(*pf, rf.positions)), 0.5 * std::abs(volume_change(*p, r.positions)));
}

TEST(Extremes, FullAndOneAndAHalfTurnBendsAreRefusedByThePreflight) {
  // A 360° or 540° bend sweeps the handle through the outer ring on the way.
  for (double deg : {360.0, 540.0, -720.0}) {
    CylinderScenario c;
    c.angle_deg = deg;
    EXPECT_THAT(refusal(c), HasSubstr("pre-flight")) << deg;
  }
}

TEST(Extremes, FullAndOneAndAHalfTurnTwistsAreComputed) {
  // Twisting about the cylinder axis keeps the rings apart at every t, so 360° and 540° are valid. The
  // coarse mesh's discrete volume error grows with the twist (measured 2.5 % and 4.9 % at 32×40).
  for (double deg : {360.0, 540.0}) {
    CylinderScenario c;
    c.motion = "twist";
    c.angle_deg = deg;
    const auto p = cylinder_problem(c);
    const DeformResult r = deform(p);
    SCOPED_TRACE(deg);
    expect_valid(p, r, 7e-2);
    // A full turn brings the handle back: rigid vertices are where they started (to rounding).
    if (deg == 360.0) {
      for (int v = 0; v < p->rest.num_vertices(); ++v) {
        if (p->regions.labels[v] == Region::Handle) {
          ASSERT_LT((r.positions.row(v) - p->rest.V.row(v)).norm(), 1e-12);
        }
      }
    }
  }
}

TEST(Extremes, KnobDraggedOppositeTheJointIsRefused) {
  // rotate with knob_to exactly across the joint: the axis is ambiguous (docs/method.md §4g).
  Scenario s = parse_scenario(cylinder_json({}), "");
  s.motion.axis.reset();
  s.motion.angle_deg.reset();
  s.motion.knob_to = Eigen::Vector3d(0, 0, 0);  // knob (0,0,4), joint (0,0,2)
  try {
    (void)build_problem(s);
    FAIL() << "accepted";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("ambiguous"));
  }
}

// ---- translations -----------------------------------------------------------------------------------

TEST(Extremes, TranslationsLongerThanTheShapeAreComputed) {
  // 10 along the axis (2.5× the height) and 6 sideways (3× the diameter). The support is stretched far,
  // so the discrete volume error of the coarse mesh grows (measured up to 5.4 %), but the flow stays valid.
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d(0, 0, 10), Eigen::Vector3d(6, 0, 0)}) {
    CylinderScenario c;
    c.motion = "translate";
    c.offset = offset;
    const auto p = cylinder_problem(c);
    const DeformResult r = deform(p);
    SCOPED_TRACE(offset.transpose());
    expect_valid(p, r, 8e-2);
    const int k = p->regions.knob_vertex;
    EXPECT_LT((r.positions.row(k) - p->rest.V.row(k) - offset.transpose()).norm(), 1e-12);
  }
}

TEST(Extremes, TranslationThroughTheOuterRingIsRefused) {
  CylinderScenario c;
  c.motion = "translate";
  c.offset = {0, 0, -2.8};  // the inner ring onto the outer one
  EXPECT_THAT(refusal(c), HasSubstr("pre-flight"));
}

// ---- thresholds -------------------------------------------------------------------------------------

TEST(Extremes, ThresholdFarBelowTheEdgeLengthIsRefused) {
  // Edge length ≈ 0.1–0.2. Between two vertex rows the tube catches no vertex: empty band.
  CylinderScenario c;
  c.z_inner = 3.45;
  c.t_inner = 1e-4;
  EXPECT_THAT(refusal(c), HasSubstr("empty inner band"));
  // On a vertex row only the 8 polygon corners are caught; the chords run inside the surface, so the
  // band has gaps and the handle region leaks past it (measured: "does not separate").
  CylinderScenario d;
  d.t_inner = 1e-4;
  EXPECT_THAT(refusal(d), AnyOf(HasSubstr("band leak"), HasSubstr("the inner band does not separate")));
  CylinderScenario e;
  e.t_outer = 1e-9;
  e.z_outer = 0.65;
  EXPECT_THAT(refusal(e), HasSubstr("empty outer band"));
}

TEST(Extremes, ThresholdFarAboveTheEdgeLengthIsRefused) {
  for (double t : {2.0, 1e3, 1e300}) {
    CylinderScenario c;
    c.t_inner = c.t_outer = t;
    EXPECT_THAT(refusal(c), HasSubstr("overlapping bands")) << t;
  }
}

// ---- scale --------------------------------------------------------------------------------------------

TEST(Extremes, ScalingTheWholeScenarioScalesTheResult) {
  // Tolerances are relative to the bounding box, so a scenario scaled by s gives s × the result (to the
  // integration tolerance) and the same relative volume change. In double precision the scaled runs
  // take the same steps (1e-6 × diagonal). Single-precision segment sums are kept in units of the
  // polygon, so every scale fits float's range; they round differently at each scale, and a flipped
  // accept/reject moves a path line by at most its global error (150·atol).
  for (KernelPath kernel : {KernelPath::Double, KernelPath::Fastest}) {
    for (const char* motion : {"rotate", "translate", "twist"}) {
      CylinderScenario base;
      base.motion = motion;
      base.angle_deg = std::string(motion) == "twist" ? 120 : 60;
      base.offset = {0, 0.8, 0.4};
      const auto p1 = cylinder_problem(base);
      const DeformResult r1 = deform(p1, 1.0, kernel);
      const double dv1 = volume_change(*p1, r1.positions);
      const double tol = kernel == KernelPath::Double ? 1e-6 * p1->bbox_diagonal : 150 * p1->integration.atol;
      for (double s : {1e-9, 1e-6, 1e6, 1e10}) {
        SCOPED_TRACE(std::string(motion) + " scale " + std::to_string(s) +
                     (kernel == KernelPath::Double ? " double" : " fastest"));
        CylinderScenario c = base;
        c.scale = s;
        const auto ps = cylinder_problem(c);
        ASSERT_EQ(ps->regions.labels, p1->regions.labels);
        const DeformResult rs = deform(ps, 1.0, kernel);
        expect_valid(ps, rs, 1e-2);
        const double err = (rs.positions / s - r1.positions).cwiseAbs().maxCoeff();
        EXPECT_LT(err, tol);
        EXPECT_NEAR(volume_change(*ps, rs.positions), dv1, 1e-6);
      }
    }
  }
}

// ---- degenerate polygons -----------------------------------------------------------------------------

std::vector<Eigen::Vector3d> repeated(const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& x : p) out.insert(out.end(), {x, x});
  return out;
}
std::vector<Eigen::Vector3d> with_midpoints(const std::vector<Eigen::Vector3d>& p) {
  std::vector<Eigen::Vector3d> out;
  for (std::size_t i = 0; i < p.size(); ++i) out.insert(out.end(), {p[i], 0.5 * (p[i] + p[(i + 1) % p.size()])});
  return out;
}
std::vector<Eigen::Vector3d> nearly_doubled(const std::vector<Eigen::Vector3d>& p, double eps) {
  std::vector<Eigen::Vector3d> out;
  for (const auto& x : p) out.insert(out.end(), {x, x + Eigen::Vector3d(eps, -eps, eps)});
  return out;
}

TEST(Extremes, DegeneratePolygonsGiveAFiniteDistance) {
  // d is defined for repeated, collinear and nearly coincident points: zero-length segments act as points.
  const auto oct = ring_points(0.0);
  std::vector<std::vector<Eigen::Vector3d>> polys = {
      repeated(oct), with_midpoints(oct), nearly_doubled(oct, 1e-15), nearly_doubled(oct, 1e-300),
      {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(2, 0, 0)},  // all collinear
      {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(1, 1, 1)},  // one point
  };
  for (std::size_t i = 0; i < polys.size(); ++i) {
    const PolygonDistance d(polys[i], 2);
    for (double x = -2; x <= 2; x += 0.25)
      for (double z = -1; z <= 1; z += 0.5) {
        const Eigen::Vector3d q(x, 0.3 * x, z);
        const DistanceValue v = d.evaluate(q, true);
        ASSERT_TRUE(std::isfinite(v.value)) << i << " at " << q.transpose();
        ASSERT_TRUE(v.gradient.allFinite()) << i << " at " << q.transpose();
        ASSERT_TRUE(v.hessian.allFinite()) << i << " at " << q.transpose();
        ASSERT_GE(v.value, 0.0);
        ASSERT_LE(v.value, d.true_distance(q) * (1 + 1e-12));
      }
    // On the polygon's own points: d = 0, derivatives zero, never NaN.
    for (const auto& p : polys[i]) {
      const DistanceValue v = d.evaluate(p, true);
      ASSERT_EQ(v.value, 0.0) << i;
      ASSERT_TRUE(v.gradient.allFinite() && v.hessian.allFinite()) << i;
    }
  }
}

TEST(Extremes, DeformationWithDegeneratePolygonsIsComputed) {
  using Poly = std::vector<Eigen::Vector3d>;
  const std::vector<std::pair<const char*, std::function<Poly(const Poly&)>>> variants = {
      {"repeated", repeated},
      {"collinear", with_midpoints},
      {"nearly coincident", [](const Poly& p) { return nearly_doubled(p, 1e-13); }},
  };
  for (const auto& [name, make] : variants) {
    SCOPED_TRACE(name);
    CylinderScenario c;
    c.angle_deg = 60;
    c.inner_points = make(ring_points(3.4));
    c.outer_points = make(ring_points(0.6));
    const auto p = cylinder_problem(c);
    expect_valid(p, deform(p), 1e-2);
  }
}

// ---- controls ------------------------------------------------------------------------------------------

TEST(Extremes, KnobOnABandIsRefused) {
  CylinderScenario c;
  c.knob = {1, 0, 3.4};  // a polygon corner, on the surface
  EXPECT_THAT(refusal(c), AllOf(HasSubstr("knob on a band"), HasSubstr("inner band")));
  CylinderScenario d;
  d.knob = {0, 1, 0.6};
  EXPECT_THAT(refusal(d), AllOf(HasSubstr("knob on a band"), HasSubstr("outer band")));
}

TEST(Extremes, JointOnTheAxisOfSymmetry) {
  // Joints on the cylinder axis, including the centres of both rings where ∇d = 0 (the saddle of
  // docs/method.md §4b), bend and twist correctly.
  for (double zj : {2.0, 3.4, 0.6, 4.0}) {
    for (const char* motion : {"rotate", "twist"}) {
      SCOPED_TRACE(std::string(motion) + " joint z " + std::to_string(zj));
      CylinderScenario c;
      c.motion = motion;
      c.joint = {0, 0, zj};
      c.angle_deg = std::string(motion) == "twist" ? 90 : 30;
      if (zj == 4.0 && std::string(motion) == "twist") c.knob = {0, 0, 3.9};  // knob ≠ joint
      std::string why = refusal(c);
      if (!why.empty()) {
        EXPECT_THAT(why, HasSubstr("pre-flight"));
        continue;
      }
      const auto p = cylinder_problem(c);
      expect_valid(p, deform(p), 1e-2);
    }
  }
}

TEST(Extremes, FieldIsFiniteOnTheAxisAndAtTheRingCentres) {
  // The space map samples the field at voxel centres, which can fall on the axis, on a ring centre
  // (∇d = 0), on the polygons or exactly at the joint.
  for (const char* motion : {"rotate", "translate", "twist"}) {
    CylinderScenario c;
    c.motion = motion;
    c.angle_deg = 60;
    c.offset = {0.5, 0, 0};
    const auto p = cylinder_problem(c);
    const Boundaries& b = p->boundaries;
    const DeformationField field(b.inner, b.outer, b.params, p->motion, MotionField::from_motion(p->motion));
    std::vector<Eigen::Vector3d> points = {b.inner.barycenter(), b.outer.barycenter(), p->motion.centre,
                                           Eigen::Vector3d(0, 0, 2), Eigen::Vector3d(0, 0, 1e-300)};
    for (double z = -1; z <= 5; z += 0.05) points.emplace_back(0, 0, z);
    for (const auto& q : b.inner.points()) points.push_back(q);
    for (const auto& q : b.outer.points()) points.push_back(q);
    for (const auto& q : points)
      for (double t : {0.0, 0.5, 1.0}) {
        ASSERT_TRUE(field.velocity(q, t).allFinite()) << motion << " at " << q.transpose() << " t " << t;
        ASSERT_TRUE(field.jacobian(q, t).allFinite()) << motion << " at " << q.transpose() << " t " << t;
      }
  }
}

// ---- zero motion -------------------------------------------------------------------------------------

TEST(Extremes, ZeroMotionIsTheBitExactIdentity) {
  for (const char* motion : {"rotate", "translate", "twist"}) {
    CylinderScenario c;
    c.motion = motion;
    c.angle_deg = 0;
    const auto p = cylinder_problem(c);
    const DeformResult r = deform(p);
    EXPECT_TRUE((r.positions.array() == p->rest.V.array()).all()) << motion;
    // Amount 0 of a real motion, including a full turn.
    CylinderScenario d;
    d.motion = motion;
    d.angle_deg = 360;
    d.offset = {0, 0, 1};
    const auto q = cylinder_problem(d);
    EXPECT_TRUE((deform(q, 0.0).positions.array() == q->rest.V.array()).all()) << motion;
    EXPECT_TRUE((deform(q, -0.0).positions.array() == q->rest.V.array()).all()) << motion;
  }
}

TEST(Extremes, NonFiniteAmountIsRefused) {
  const auto p = cylinder_problem({});
  VfsdDeformer d;
  d.prepare(p);
  for (double a : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()})
    EXPECT_THROW(d.deform(a), InvalidInput);
}

}  // namespace
}  // namespace vfsd::reliability
