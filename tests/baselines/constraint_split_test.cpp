#include "baselines/constraint_split.h"

#include <gtest/gtest.h>

#include "baseline_fixtures.h"
#include "core/errors.h"

namespace vfsd {
namespace {

Mesh strip() { return test::grid_mesh(11, 3, 1.0, 0.2, [](double, double) { return 0.0; }); }

std::string error_of(const Problem& p) {
  try {
    split_constraints(p, "membrane");
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(ConstraintSplit, SplitsTheScenarioRegions) {
  const auto p = test::cylinder_scenario(test::kBend90);
  const ConstraintSplit s = split_constraints(*p, "membrane");
  EXPECT_EQ(static_cast<int>(s.free.size()), p->regions.count(Region::Support));
  EXPECT_EQ(static_cast<int>(s.rigid.size()), p->regions.count(Region::Handle) + p->regions.count(Region::InnerBand));
  EXPECT_EQ(static_cast<int>(s.fixed.size()), p->regions.count(Region::OuterBand) + p->regions.count(Region::Fixed));
  const Positions X = constrained_positions(*p, s, 0.5);
  for (int v : s.rigid) EXPECT_EQ((X.row(v).transpose() - p->rigid_target(v, 0.5)).norm(), 0.0);
  for (int v : s.fixed) EXPECT_EQ((X.row(v) - p->rest.V.row(v)).norm(), 0.0);
}

TEST(ConstraintSplit, EmptySupportBetweenMovingAndFixedIsAnError) {
  const auto p = test::hand_problem(strip(), [](int v) { return v % 11 < 5 ? Region::Fixed : Region::Handle; },
                                    RigidMotion::translation({0, 0, 1}, {0, 0, 0}));
  const std::string e = error_of(*p);
  EXPECT_NE(e.find("membrane"), std::string::npos) << e;
  EXPECT_NE(e.find("empty support"), std::string::npos) << e;
}

TEST(ConstraintSplit, UnconstrainedSupportComponentIsRankDeficient) {
  // two strips: one properly constrained, one entirely support
  Mesh a = strip(), b = strip();
  Mesh m;
  m.V.resize(a.V.rows() * 2, 3);
  m.V << a.V, b.V.rowwise() + Eigen::RowVector3d(0, 5, 0);
  m.F.resize(a.F.rows() * 2, 3);
  m.F << a.F, b.F.array() + static_cast<int>(a.V.rows());
  const int na = static_cast<int>(a.V.rows());
  const auto p = test::hand_problem(
      m,
      [na](int v) {
        if (v >= na) return Region::Support;
        const int i = v % 11;
        return i < 2 ? Region::Fixed : i > 8 ? Region::Handle : Region::Support;
      },
      RigidMotion::translation({0, 0, 1}, {0, 0, 0}));
  const std::string e = error_of(*p);
  EXPECT_NE(e.find("membrane"), std::string::npos) << e;
  EXPECT_NE(e.find("rank deficient"), std::string::npos) << e;
}

TEST(ConstraintSplit, DegenerateFaceNextToTheSupportIsNamed) {
  Mesh m = strip();
  m.V.row(16) = m.V.row(5);  // vertex 16 (row 1, column 5) onto vertex 5: faces around them collapse
  const auto p = test::hand_problem(m, [](int v) { const int i = v % 11; return i < 2 ? Region::Fixed : i > 8 ? Region::Handle : Region::Support; },
                                    RigidMotion::translation({0, 0, 1}, {0, 0, 0}));
  const std::string e = error_of(*p);
  EXPECT_NE(e.find("membrane: face"), std::string::npos) << e;
  EXPECT_NE(e.find("degenerate"), std::string::npos) << e;
}

TEST(ConstraintSplit, NonManifoldEdgeIsAnError) {
  Mesh m = strip();
  const int n = m.num_vertices();
  m.V.conservativeResize(n + 1, 3);
  m.V.row(n) << 0.05, 0.05, 1.0;
  m.F.conservativeResize(m.F.rows() + 1, 3);
  m.F.row(m.F.rows() - 1) << 0, 12, n;  // a third face on edge (0, 12)
  const auto p = test::hand_problem(m, [](int v) { return Region::Support; }, RigidMotion::identity());
  const std::string e = error_of(*p);
  EXPECT_NE(e.find("non-manifold"), std::string::npos) << e;
}

}  // namespace
}  // namespace vfsd
