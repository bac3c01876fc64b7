// docs/method.md §8 items 26–28: classification counts, every classification error, renumbering invariance.
#include "deform/regions.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

#include "core/errors.h"
#include "mesh/builtin.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

using ::testing::HasSubstr;

std::vector<Eigen::Vector3d> ring(double z, double r = 1.0, int n = 8) {
  std::vector<Eigen::Vector3d> p;
  for (int j = 0; j < n; ++j) p.emplace_back(r * std::cos(2 * M_PI * j / n), r * std::sin(2 * M_PI * j / n), z);
  return p;
}

Regions classify(const Mesh& mesh, const PolygonDistance& in, const PolygonDistance& out, double ti, double to,
                 const Eigen::Vector3d& knob) {
  return classify_regions(mesh, vertex_adjacency(mesh.F, mesh.num_vertices()), {&in, &out, ti, to}, knob);
}

TEST(Regions, CylinderCountsAreSymmetricAndRegionsAreWhereExpected) {
  const auto P = test::cylinder_problem();
  const Regions& R = P->regions;
  for (int r = 0; r < 5; ++r) EXPECT_GT(R.counts[r], 0) << region_name(static_cast<Region>(r));
  // The rings sit symmetrically (z = 0.6 and 3.4 on a cylinder of height 4): counts mirror exactly.
  EXPECT_EQ(R.count(Region::Handle), R.count(Region::Fixed));
  EXPECT_EQ(R.count(Region::InnerBand), R.count(Region::OuterBand));
  EXPECT_EQ(std::accumulate(R.counts.begin(), R.counts.end(), 0), P->rest.num_vertices());
  for (int v = 0; v < P->rest.num_vertices(); ++v) {
    const Eigen::Vector3d x = P->rest.V.row(v);
    const double di = P->boundaries.inner.value(x), dd = P->boundaries.outer.value(x);
    switch (R.labels[v]) {
      case Region::InnerBand: EXPECT_LE(di, 0.1); break;
      case Region::OuterBand: EXPECT_LE(dd, 0.1); break;
      case Region::Handle: EXPECT_GT(x.z(), 3.4); EXPECT_GT(di, 0.1); break;
      case Region::Fixed: EXPECT_LT(x.z(), 0.6); EXPECT_GT(dd, 0.1); break;
      case Region::Support: EXPECT_GT(x.z(), 0.6 - 0.1); EXPECT_LT(x.z(), 3.4 + 0.1); break;
    }
  }
  // The 32×40 side rows lie at z = 0.1 j: the bands hold the rows at 3.3/3.4/3.5 only where the
  // octagon is close; every row strictly between 0.7 and 3.3 is support (32 vertices per row).
  int support_rows = 0;
  for (int j = 8; j <= 32; ++j) {
    int in_row = 0;
    for (int v = 0; v < P->rest.num_vertices(); ++v)
      if (std::abs(P->rest.V(v, 2) - 0.1 * j) < 1e-9 && std::abs(P->rest.V.row(v).head<2>().norm() - 1) < 1e-9 &&
          R.labels[v] == Region::Support)
        ++in_row;
    if (in_row == 32) ++support_rows;
  }
  EXPECT_EQ(support_rows, 25);
}

TEST(Regions, InvariantUnderVertexRenumbering) {
  const Mesh mesh = make_cylinder({.segments = 24, .rings = 30});
  const PolygonDistance in(ring(3.4), 2), out(ring(0.6), 2);
  const Eigen::Vector3d knob(0, 0, 4);
  const Regions a = classify(mesh, in, out, 0.1, 0.1, knob);
  std::vector<int> perm(mesh.num_vertices());
  std::iota(perm.begin(), perm.end(), 0);
  std::mt19937 rng(7);
  std::shuffle(perm.begin(), perm.end(), rng);  // new index of old vertex v is perm[v]
  Mesh shuffled = mesh;
  for (int v = 0; v < mesh.num_vertices(); ++v) shuffled.V.row(perm[v]) = mesh.V.row(v);
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) shuffled.F(f, c) = perm[mesh.F(f, c)];
  const Regions b = classify(shuffled, in, out, 0.1, 0.1, knob);
  for (int v = 0; v < mesh.num_vertices(); ++v) EXPECT_EQ(a.labels[v], b.labels[perm[v]]);
  EXPECT_EQ(a.counts, b.counts);
}

TEST(Regions, KnobOnABandIsAnError) {
  const Mesh mesh = make_cylinder({.segments = 32, .rings = 40});
  const PolygonDistance in(ring(3.4), 2), out(ring(0.6), 2);
  try {
    classify(mesh, in, out, 0.1, 0.1, Eigen::Vector3d(1, 0, 3.4));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("knob on a band"));
  }
}

TEST(Regions, BandThatDoesNotSeparateIsAnError) {
  // A small loop on the side of the cylinder does not cut it: the handle BFS reaches O.
  const Mesh mesh = make_cylinder({.segments = 32, .rings = 40});
  std::vector<Eigen::Vector3d> patch;
  for (int j = 0; j < 8; ++j) {
    const double a = 2 * M_PI * j / 8;
    const double phi = 0.3 * std::cos(a);
    patch.emplace_back(std::cos(phi), std::sin(phi), 3.0 + 0.3 * std::sin(a));
  }
  const PolygonDistance in(patch, 2), out(ring(0.6), 2);
  try {
    classify(mesh, in, out, 0.1, 0.1, Eigen::Vector3d(0, 0, 4));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("does not separate"));
  }
}

TEST(Regions, OverlappingBandsAreAnError) {
  const Mesh mesh = make_cylinder({.segments = 32, .rings = 40});
  const PolygonDistance in(ring(2.05), 2), out(ring(1.95), 2);
  try {
    classify(mesh, in, out, 0.1, 0.1, Eigen::Vector3d(0, 0, 4));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("overlapping bands"));
  }
}

TEST(Regions, EmptyBandIsAnError) {
  const Mesh mesh = make_cylinder({.segments = 32, .rings = 40});
  const PolygonDistance in(ring(3.45), 2), out(ring(0.6), 2);  // between rows 3.4 and 3.5
  try {
    classify(mesh, in, out, 0.01, 0.1, Eigen::Vector3d(0, 0, 4));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("empty inner band"));
  }
}

TEST(Regions, BandLeakIsAnError) {
  // Coarse rows (spacing 0.5) and a tilted ring whose thin tube crosses edges between rows; it
  // touches row vertices only near where it crosses them, so edges elsewhere jump over the band.
  const Mesh mesh = make_cylinder({.segments = 32, .rings = 8});
  std::vector<Eigen::Vector3d> tilted;
  for (int j = 0; j < 16; ++j) {
    const double a = 2 * M_PI * j / 16;
    tilted.emplace_back(std::cos(a), std::sin(a), 3.0 + 0.45 * std::cos(a));
  }
  const PolygonDistance in(tilted, 2), out(ring(0.5), 2);
  try {
    classify(mesh, in, out, 0.05, 0.1, Eigen::Vector3d(0, 0, 4));
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("band leak"));
  }
}

TEST(Regions, VerticesListsMatchCounts) {
  const auto P = test::cylinder_problem();
  for (int r = 0; r < 5; ++r) {
    const auto vs = P->regions.vertices(static_cast<Region>(r));
    EXPECT_EQ(static_cast<int>(vs.size()), P->regions.counts[r]);
    EXPECT_TRUE(std::is_sorted(vs.begin(), vs.end()));
  }
}

}  // namespace
}  // namespace vfsd
