#include "deform/tube_fatness.h"

#include <gtest/gtest.h>

#include <cmath>

namespace vfsd {
namespace {

PolygonDistance ring(double r, int n) {
  std::vector<Eigen::Vector3d> pts;
  for (int j = 0; j < n; ++j) pts.emplace_back(r * std::cos(2 * M_PI * j / n), r * std::sin(2 * M_PI * j / n), 1.0);
  return PolygonDistance(pts, 2);
}

TEST(TubeFatnessTest, RatioToTheLoopRadius) {
  const PolygonDistance p = ring(2.0, 8);
  EXPECT_NEAR(loop_radius(p), 2.0, 1e-12);
  EXPECT_NEAR(tube_fatness(p, 0.3), 0.15, 1e-12);
  EXPECT_TRUE(fat_tube_warning(p, 0.2, p, 0.3).empty());
  const std::string w = fat_tube_warning(p, 0.2, p, 0.5);
  EXPECT_NE(w.find("outer tube is fat"), std::string::npos) << w;
  EXPECT_NE(w.find("0.25"), std::string::npos) << w;
  EXPECT_EQ(w.find("inner"), std::string::npos) << w;
}

}  // namespace
}  // namespace vfsd
