#include "baselines/kelvinlet.h"

#include <cmath>
#include <numbers>

#include "core/errors.h"

namespace vfsd {

KelvinletMaterial KelvinletMaterial::from(double shear_modulus, double poisson_ratio) {
  VFSD_CHECK(std::isfinite(shear_modulus) && shear_modulus > 0.0, "kelvinlet: shear modulus must be positive, got ",
             shear_modulus);
  VFSD_CHECK(std::isfinite(poisson_ratio) && poisson_ratio >= 0.0 && poisson_ratio <= 0.5,
             "kelvinlet: Poisson ratio must lie in [0, 0.5], got ", poisson_ratio);
  KelvinletMaterial m;
  m.a = 1.0 / (4.0 * std::numbers::pi * shear_modulus);
  m.b = m.a / (4.0 * (1.0 - poisson_ratio));
  return m;
}

Eigen::Vector3d kelvinlet_grab(const Eigen::Vector3d& r, const Eigen::Vector3d& force, double epsilon,
                               const KelvinletMaterial& m) {
  const double e2 = epsilon * epsilon;
  const double re = std::sqrt(r.squaredNorm() + e2);
  const double re3 = re * re * re;
  return ((m.a - m.b) / re + m.a * e2 / (2.0 * re3)) * force + (m.b / re3) * r.dot(force) * r;
}

Eigen::Vector3d kelvinlet_twist(const Eigen::Vector3d& r, const Eigen::Vector3d& torque, double epsilon,
                                const KelvinletMaterial& m) {
  const double e2 = epsilon * epsilon;
  const double re2 = r.squaredNorm() + e2;
  const double re = std::sqrt(re2);
  const double re3 = re2 * re;
  return -m.a * (1.0 / re3 + 1.5 * e2 / (re3 * re2)) * torque.cross(r);
}

Eigen::Vector3d grab_brush(const Eigen::Vector3d& r, const Eigen::Vector3d& delta, double eps1, double eps2,
                           const KelvinletMaterial& m) {
  // Centre value per unit force: (3a − 2b)/(2ε) for one radius, the difference for two.
  const double c = m.a * 1.5 - m.b;
  const double centre = c / eps1 - (eps2 > 0.0 ? c / eps2 : 0.0);
  const Eigen::Vector3d f = delta / centre;
  Eigen::Vector3d u = kelvinlet_grab(r, f, eps1, m);
  if (eps2 > 0.0) u -= kelvinlet_grab(r, f, eps2, m);
  return u;
}

namespace {
/// 1/r_ε³ + 3ε²/(2 r_ε⁵), the twist's radial factor (without −a).
double twist_factor(double r2, double eps) {
  const double e2 = eps * eps;
  const double re2 = r2 + e2;
  const double re3 = re2 * std::sqrt(re2);
  return 1.0 / re3 + 1.5 * e2 / (re3 * re2);
}
}  // namespace

double twist_brush_profile(double r_norm, double eps1, double eps2) {
  const double r2 = r_norm * r_norm;
  double value = twist_factor(r2, eps1);
  double centre = twist_factor(0.0, eps1);  // 5/(2ε³)
  if (eps2 > 0.0) {
    value -= twist_factor(r2, eps2);
    centre -= twist_factor(0.0, eps2);
  }
  return value / centre;
}

}  // namespace vfsd
