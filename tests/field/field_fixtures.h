#pragma once
// Helpers shared by the field tests: vector aliases, a regular polygon ring and random points.
#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace vfsd::test {

using Vec = Eigen::Vector3d;
using Mat = Eigen::Matrix3d;

/// n points of a regular polygon of the given radius in the plane z, centred on the z axis.
inline std::vector<Vec> ring(double radius, double z, int n = 8) {
  std::vector<Vec> pts;
  for (int j = 0; j < n; ++j) {
    const double a = 2.0 * std::numbers::pi * j / n;
    pts.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
  }
  return pts;
}

inline Vec random_vec(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Vec(u(rng), u(rng), u(rng));
}

}  // namespace vfsd::test
