#include "field/blended_velocity.h"

namespace vfsd {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}
}  // namespace

Eigen::Vector3d blended_velocity(const ScalarPair& ef, const BlendValue& b) {
  return b.b * b.b * ef.grad_e.cross(ef.grad_f) +
         b.b * b.gradient.cross(ef.e * ef.grad_f - ef.f * ef.grad_e);
}

Eigen::Vector3d brute_force_velocity(const ScalarPair& ef, const BlendValue& b) {
  const Eigen::Vector3d gp = b.b * ef.grad_e + ef.e * b.gradient;
  const Eigen::Vector3d gq = b.b * ef.grad_f + ef.f * b.gradient;
  return gp.cross(gq);
}

Eigen::Matrix3d blended_jacobian(const ScalarPair& ef, const BlendValue& b) {
  const Eigen::Vector3d gp = b.b * ef.grad_e + ef.e * b.gradient;
  const Eigen::Vector3d gq = b.b * ef.grad_f + ef.f * b.gradient;
  const Eigen::Matrix3d Hp = b.b * ef.hess_e + b.gradient * ef.grad_e.transpose() +
                             ef.grad_e * b.gradient.transpose() + ef.e * b.hessian;
  const Eigen::Matrix3d Hq = b.b * ef.hess_f + b.gradient * ef.grad_f.transpose() +
                             ef.grad_f * b.gradient.transpose() + ef.f * b.hessian;
  return skew(gp) * Hq - skew(gq) * Hp;
}

Eigen::Vector3d translation_velocity(const MotionField& field, const Eigen::Vector3d& x, double b,
                                     const Eigen::Vector3d& grad_b) {
  const Eigen::Vector3d y = x - field.centre;
  const Eigen::Vector3d& d = field.direction;
  return field.magnitude * (b * b * d + b * grad_b.cross(d.cross(y)));
}

Eigen::Vector3d rotation_velocity(const MotionField& field, const Eigen::Vector3d& x, double b,
                                  const Eigen::Vector3d& grad_b) {
  const Eigen::Vector3d y = x - field.centre;
  const Eigen::Vector3d& a = field.direction;
  const double s = a.dot(y);
  const Eigen::Vector3d yp = y - s * a;
  return field.magnitude *
         (b * b * a.cross(y) + 0.5 * b * grad_b.cross(2.0 * s * yp - yp.squaredNorm() * a));
}

}  // namespace vfsd
