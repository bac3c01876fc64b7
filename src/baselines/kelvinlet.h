#pragma once
/// \file kelvinlet.h
/// The closed-form regularized Kelvinlets of de Goes & James, "Regularized Kelvinlets: Sculpting Brushes
/// based on Fundamental Solutions of Elasticity" (SIGGRAPH 2017), docs/baselines.md §1(d).
///
/// With shear modulus μ, Poisson ratio ν, a = 1/(4πμ), b = a/(4(1−ν)) and r_ε = √(|r|² + ε²):
///   grab   u(r) = [ (a−b)/r_ε I + b/r_ε³ r rᵀ + a ε²/(2 r_ε³) I ] f        (grab brush)
///   twist  u(r) = −a (1/r_ε³ + 3ε²/(2 r_ε⁵)) (q × r)                         (twist brush)
/// The grab solves μΔu + μ/(1−2ν) ∇(∇·u) + ρ_ε(r) f = 0 with the regularized load
/// ρ_ε(r) = 15ε⁴/(8π r_ε⁷); its divergence is (2b − a)(1/r_ε³ + 3ε²/(2r_ε⁵))(r·f), zero for ν = ½. The twist
/// is tangent to every sphere around the centre, so it is divergence-free for every ν.
///
/// Brushes are normalised as in the paper: at the centre the grab moves by u(0) = (3a − 2b)/(2ε) f, so the
/// force that moves the centre by Δ is f = 2ε Δ/(3a − 2b); near the centre the twist is the rotation
/// u ≈ −(5a/(2ε³)) q × r, so the torque of the angular velocity ω is q = −2ε³ ω/(5a). The multi-scale
/// brushes (the paper's multi-scale extrapolation) subtract the kernel of a larger radius, u_ε1 − u_ε2,
/// which decays one order faster (1/r³ instead of 1/r for the grab), normalised at the centre again.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace vfsd {

/// The elastic constants of a Kelvinlet: a = 1/(4πμ), b = a/(4(1−ν)).
struct KelvinletMaterial {
  double a = 0.0;
  double b = 0.0;
  /// \throw InvalidInput for μ ≤ 0 or ν outside [0, 0.5] (the paper's range; ν = ½ is incompressible).
  static KelvinletMaterial from(double shear_modulus, double poisson_ratio);
};

/// The grab Kelvinlet u_ε(r) of the force f. \pre ε > 0.
Eigen::Vector3d kelvinlet_grab(const Eigen::Vector3d& r, const Eigen::Vector3d& force, double epsilon,
                               const KelvinletMaterial& m);

/// The twist Kelvinlet of the torque q: −a (1/r_ε³ + 3ε²/(2 r_ε⁵)) (q × r). \pre ε > 0.
Eigen::Vector3d kelvinlet_twist(const Eigen::Vector3d& r, const Eigen::Vector3d& torque, double epsilon,
                                const KelvinletMaterial& m);

/// A grab brush normalised so that its centre moves by Δ: Σ_i s_i u_εi(r) with f chosen from Δ; one
/// radius (ε2 = 0: single scale) or two (ε2 > ε1: the bi-scale brush u_ε1 − u_ε2).
/// \pre ε1 > 0, ε2 = 0 or ε2 > ε1.
Eigen::Vector3d grab_brush(const Eigen::Vector3d& r, const Eigen::Vector3d& delta, double eps1, double eps2,
                           const KelvinletMaterial& m);

/// The scalar profile s(|r|) of the normalised twist brush: u(r) = s(|r|) ω × r with s(0) = 1 (single or
/// bi-scale as grab_brush). The brush's exact flow over a time step rotates each sphere |r| = ρ about ω by
/// the angle s(ρ)|ω|. \pre as grab_brush.
double twist_brush_profile(double r_norm, double eps1, double eps2);

/// The normalised twist brush s(|r|) ω × r (the displacement the paper applies).
inline Eigen::Vector3d twist_brush(const Eigen::Vector3d& r, const Eigen::Vector3d& omega, double eps1, double eps2) {
  return twist_brush_profile(r.norm(), eps1, eps2) * omega.cross(r);
}

}  // namespace vfsd
