#include "baselines/baseline_factory.h"

#include <gtest/gtest.h>

#include "baseline_fixtures.h"

namespace vfsd {
namespace {

TEST(BaselineFactory, NamesMatchTheDeformers) {
  const std::vector<std::string> expected = {"membrane", "thin-plate", "minimal-variation", "lse",
                                             "arap", "sr-arap", "spokes-rims"};
  EXPECT_EQ(baseline_method_names(), expected);
  for (const auto& name : expected) {
    auto d = make_baseline_deformer(name, 1);
    ASSERT_NE(d, nullptr) << name;
    EXPECT_EQ(d->method(), name);
  }
  EXPECT_EQ(make_baseline_deformer("vfsd", 1), nullptr);
  EXPECT_EQ(make_baseline_deformer("harmonic", 1), nullptr);
}

// Every method leaves O ∪ Fx exactly in place and puts H ∪ I exactly on T(x).
TEST(BaselineFactory, EveryMethodHonoursTheConstraints) {
  auto p = test::cylinder_scenario(test::kBend90, 16, 20);
  for (const auto& name : baseline_method_names()) {
    auto d = make_baseline_deformer(name, 1);
    d->prepare(p);
    const DeformResult r = d->deform(1.0);
    EXPECT_FALSE(r.integration.has_value());
    for (int v = 0; v < p->rest.num_vertices(); ++v) {
      if (p->regions.is_rigid(v)) {
        ASSERT_EQ((r.positions.row(v).transpose() - p->rigid_target(v, 1.0)).norm(), 0.0) << name << " " << v;
      } else if (p->regions.labels[v] != Region::Support) {
        ASSERT_EQ((r.positions.row(v) - p->rest.V.row(v)).norm(), 0.0) << name << " " << v;
      }
    }
  }
}

}  // namespace
}  // namespace vfsd
