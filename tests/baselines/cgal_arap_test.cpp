#include "baselines/cgal_arap.h"

#include <gtest/gtest.h>

#include "baseline_fixtures.h"
#include "core/errors.h"

namespace vfsd {
namespace {

constexpr ArapVariant kVariants[] = {ArapVariant::Original, ArapVariant::SmoothRotationEnhanced, ArapVariant::SpokesAndRims};

TEST(CgalArap, NamesAndSettings) {
  EXPECT_STREQ(arap_method_name(ArapVariant::Original), "arap");
  EXPECT_STREQ(arap_method_name(ArapVariant::SmoothRotationEnhanced), "sr-arap");
  EXPECT_STREQ(arap_method_name(ArapVariant::SpokesAndRims), "spokes-rims");
  EXPECT_THROW(CgalArapDeformer(ArapSettings{.iterations = 0}), InvalidInput);
  EXPECT_THROW(CgalArapDeformer(ArapSettings{.tolerance = -1}), InvalidInput);
  EXPECT_THROW(CgalArapDeformer(ArapSettings{.sre_alpha = 0}), InvalidInput);
}

// H ∪ I on T(x) within CGAL's solve precision (then written exactly), O ∪ Fx untouched.
TEST(CgalArap, ConstraintsHold) {
  auto p = test::cylinder_scenario(test::kBend90, 16, 20);
  for (ArapVariant variant : kVariants) {
    CgalArapDeformer d(ArapSettings{.variant = variant, .iterations = 4});
    d.prepare(p);
    EXPECT_GT(d.setup_ms(), 0.0);
    for (double a : {0.5, 1.0}) {
      const DeformResult r = d.deform(a);
      EXPECT_LT(d.last_constraint_error(), 1e-8 * p->bbox_diagonal) << d.method();
      double moved = 0.0;
      for (int v = 0; v < p->rest.num_vertices(); ++v) {
        if (p->regions.is_rigid(v)) {
          ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, a)).norm(), 0.0) << v;
        } else if (p->regions.labels[v] != Region::Support) {
          ASSERT_EQ((r.positions.row(v) - p->rest.V.row(v)).norm(), 0.0) << v;
        } else {
          moved = std::max(moved, (r.positions.row(v) - p->rest.V.row(v)).norm());
        }
      }
      EXPECT_GT(moved, 0.1) << d.method() << ": the support did not move";
    }
  }
}

TEST(CgalArap, FramesDoNotDependOnTheirOrder) {
  auto p = test::cylinder_scenario(test::kTranslate, 16, 20);
  CgalArapDeformer a(ArapSettings{.iterations = 3}), b(ArapSettings{.iterations = 3});
  a.prepare(p);
  b.prepare(p);
  a.deform(0.3);
  // reset() restores rest positions and identity rotations; what remains is round-off (measured 4e-15)
  EXPECT_LT((a.deform(1.0).positions - b.deform(1.0).positions).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(CgalArap, RigidMotionOfTheWholeMeshIsExact) {
  const Mesh cyl = make_builtin_mesh("builtin:cylinder?segments=16&rings=8");
  auto p = test::hand_problem(cyl, [](int) { return Region::Handle; }, RigidMotion::rotation({1, 0, 0}, 0.9, {0, 0, 2}));
  for (ArapVariant variant : kVariants) {
    CgalArapDeformer d(ArapSettings{.variant = variant});
    d.prepare(p);
    const DeformResult r = d.deform(1.0);
    for (int v = 0; v < cyl.num_vertices(); ++v) ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, 1.0)).norm(), 0.0);
  }
}

TEST(CgalArap, BadInputNamesTheMethod) {
  auto p = test::hand_problem(test::grid_mesh(11, 3, 1.0, 0.2, [](double, double) { return 0.0; }),
                              [](int v) { return v % 11 < 5 ? Region::Fixed : Region::Handle; },
                              RigidMotion::translation({0, 0, 1}, {0, 0, 0}));
  CgalArapDeformer d(ArapSettings{.variant = ArapVariant::SpokesAndRims});
  try {
    d.prepare(p);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("spokes-rims: empty support"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vfsd
