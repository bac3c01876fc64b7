#include "field/blend.h"

namespace vfsd {

double blend_value(double di, double dd, const BlendParams& p) {
  if (di <= 0.0) return 1.0;
  if (dd <= 0.0) return 0.0;
  const double q = di / dd;
  const double rho = (p.w_outer / p.w_inner) * q * q * q;
  if (rho <= 1.0) return 1.0 / (1.0 + rho);
  const double sigma = 1.0 / rho;
  return sigma / (1.0 + sigma);
}

BlendValue blend(const DistanceValue& inner, const DistanceValue& outer, const BlendParams& p,
                 bool with_hessian) {
  BlendValue out;
  const double di = inner.value - p.t_inner;
  const double dd = outer.value - p.t_outer;
  if (di <= 0.0) {
    out.b = 1.0;
    out.zone = BlendZone::InnerTube;
    return out;
  }
  if (dd <= 0.0) {
    out.b = 0.0;
    out.zone = BlendZone::OuterTube;
    return out;
  }
  // scaled(a, c) = β δ_i^(−a) δ_o^(−c), formed without dividing by a vanishing δ:
  //   ρ ≤ 1: β = r δ_i³ δ_o^(−3)/(1+ρ)²       (r = ω_o/ω_i)
  //   ρ > 1: β = r⁻¹ δ_o³ δ_i^(−3)/(1+σ)²     (σ = 1/ρ)
  const double r = p.w_outer / p.w_inner;
  const double q = di / dd;
  const double rho = r * q * q * q;
  const bool small = rho <= 1.0;
  const double sigma = small ? 0.0 : 1.0 / rho;
  out.b = small ? 1.0 / (1.0 + rho) : sigma / (1.0 + sigma);
  const double denom = small ? (1.0 + rho) * (1.0 + rho) : (1.0 + sigma) * (1.0 + sigma);
  out.beta = small ? rho / denom : sigma / denom;
  // Written through the bounded ratio q = δ_i/δ_o (q ≤ r^(−1/3) when ρ ≤ 1, 1/q < r^(1/3) otherwise) so
  // that no intermediate power of δ over- or underflows unless both δ are tiny:
  //   ρ ≤ 1: r q^(3−a) δ_o^(−a−c) / (1+ρ)²,   ρ > 1: r⁻¹ q^(−(3−c)) δ_i^(−a−c) / (1+σ)².
  auto scaled = [&](int a, int c) {
    if (small) {
      double v = r / denom;
      for (int i = 0; i < 3 - a; ++i) v *= q;
      for (int i = 0; i < a + c; ++i) v /= dd;
      return v;
    }
    const double qinv = dd / di;
    double v = 1.0 / (r * denom);
    for (int i = 0; i < 3 - c; ++i) v *= qinv;
    for (int i = 0; i < a + c; ++i) v /= di;
    return v;
  };
  const double bi = scaled(1, 0), bo = scaled(0, 1);
  out.gradient = 3.0 * (bo * outer.gradient - bi * inner.gradient);
  if (with_hessian) {
    const double bii = scaled(2, 0), bio = scaled(1, 1), boo = scaled(0, 2);
    const Eigen::Vector3d& gi = inner.gradient;
    const Eigen::Vector3d& go = outer.gradient;
    // β∇g∇gᵀ with ∇g = 3(∇d_i/δ_i − ∇d_o/δ_o)
    const Eigen::Matrix3d beta_gg = 9.0 * (bii * gi * gi.transpose() -
                                           bio * (gi * go.transpose() + go * gi.transpose()) +
                                           boo * go * go.transpose());
    // βH_g = 3(β/δ_i H_di − β/δ_i² ∇d_i∇d_iᵀ) − 3(β/δ_o H_do − β/δ_o² ∇d_o∇d_oᵀ)
    const Eigen::Matrix3d beta_Hg = 3.0 * (bi * inner.hessian - bii * gi * gi.transpose()) -
                                    3.0 * (bo * outer.hessian - boo * go * go.transpose());
    out.hessian = (1.0 - 2.0 * out.b) * beta_gg - beta_Hg;
  }
  return out;
}

}  // namespace vfsd
