// vfsd.comp — implicit-boundary VFSD path lines, one support vertex per invocation (docs/method.md §4a–4e, §4h).
// The same field, moving inner boundary and DOPRI5 as the CPU deformer (src/field, src/deform/integrator.h).
// Injected by the host before `#line 1` (see glsl_deformer.cpp):
//   VFSD_DOUBLE  0 | 1      precision of every computation
//   MAX_SEG      capacity of each polygon's segment array in the Params block
//   FIELD_KIND   0 translation | 1 rotation | 2 quadratic twist   (closed forms; generic form for twist)
//   MOTION_KIND  0 translation | 1 rotation                       (how the inner polygon moves with t)
//   WG_SIZE      work-group size in x
//   INTEGRATOR   0 DOPRI5 | 1 classic RK4 (one variant each keeps the JIT-compiled code small)
//   K_EXP        the exponent k of Eq. 6 (a constant, so that ratio_pow and inv_root loop a constant number
//                of times, which the compiler unrolls, instead of a number read from the uniform block)
//   JACOBIAN     0 path lines | 1 path lines with the variational equation dF/dt = J_v F in one state
//                (docs/method.md §4i, as deform/flow_gradient.cpp): the state is (x, c·F) with c = L/s
//                (L the bbox diagonal, s the frame scale), so one atol in frame units holds both, exactly as
//                the CPU's (x, L·F) against atol in mesh units; F itself is frame invariant (J_v' = J_v).
// Every length (positions, polygons, centres, offsets, thresholds, atol) is in the host's ShaderFrame:
// x' = (x − o)/s near both polygons (glsl_deformer.h), so float keeps its digits far from the origin.
//
// Passes (docs/method.md §4h, "GLSL passes"): one dispatch runs at most u_attempts steps of every path line;
// an unfinished one saves its integrator state in pass_state and the host dispatches again. Mesa's
// llvmpipe ends every loop of an invocation once all its loops together have run 65,535 iterations
// (gallivm's LP_MAX_TGSI_LOOP_ITERATIONS), silently: a path line that needs more stops where it is. The
// host sizes u_attempts under that budget, and a sentinel loop at the end of the pass detects an exhausted
// budget; such a path line discards the pass (its state stays the one before it) and the host retries
// with fewer attempts per pass.
#ifndef JACOBIAN
#define JACOBIAN 0
#endif
#if VFSD_DOUBLE
#define REAL double
#define VEC3 dvec3
#define VEC4 dvec4
#define MAT3 dmat3
#define MAT4X3 dmat4x3
#else
#define REAL float
#define VEC3 vec3
#define VEC4 vec4
#define MAT3 mat3
#define MAT4X3 mat4x3
#endif

layout(local_size_x = WG_SIZE) in;

// Segment j of the inner polygon is seg_p[j], seg_s[j]; of the outer polygon seg_p[MAX_SEG + j].
// seg_p.xyz = P, seg_p.w = 1/|Q−P|² (0 when degenerate: then seg_s.xyz = 0 and the segment is the point P);
// seg_s.xyz = Q − P, seg_s.w = on-curve tolerance 16ε(|P|+|Q|) (in float at least 8 float ulps).
layout(std140, binding = 0) uniform Params {
  VEC4 seg_p[2 * MAX_SEG];
  VEC4 seg_s[2 * MAX_SEG];
  VEC4 field_centre;   // xyz: c (y = x − c)
  VEC4 field_dir;      // xyz: d̂ (translation) or â (rotation, twist); w: L, θ or β
  VEC4 motion_centre;  // xyz: rotation centre of T_t; w: angle θ of T_1
  VEC4 motion_vec;     // xyz: rotation axis â or translation offset D of T_1
  VEC4 blend_params;   // t_i, t_o, ω_i, ω_o
  VEC4 integ;          // atol, h_initial, h_max, h_min
  VEC4 integ2;         // x: 1 − 1e−14 (last-step threshold), y: RK4 step 1/N, z: on-curve floor,
                       // w: c = L/s, the scale of F in the JACOBIAN state
  ivec4 counts;        // n_inner, n_outer, k (the shader uses K_EXP), max_steps
  ivec4 modes;         // x: 0 DOPRI5 | 1 RK4 (as INTEGRATOR), y: RK4 steps, z: 7 (the sentinel's trip count)
};

layout(std430, binding = 0) readonly buffer InPos { VEC4 in_pos[]; };
layout(std430, binding = 1) writeonly buffer OutPos { VEC4 out_pos[]; };
layout(std430, binding = 2) buffer OutStats { uvec4 out_stats[]; };  // read back between passes
#if JACOBIAN
// Per vertex three entries: the columns of c·F at t = 1 (the host divides by c).
layout(std430, binding = 3) writeonly buffer OutGrad { VEC4 out_grad[]; };
#endif

// Between passes, per vertex: the state x (x[0].w = t), the FSAL stage k1 (k1[0].w = h) and the controller
// (h_acc, y_acc, cap, 0); out_stats holds the counters with STATUS_PENDING set.
layout(std430, binding = 4) buffer PassState { VEC4 pass_state[]; };
layout(std430, binding = 5) buffer PassCounters {
  uint pass_unfinished;  // path lines that saved their state for the next pass
  uint pass_retry;       // path lines whose pass ran into the loop budget (state unchanged)
};

uniform uint u_count;    // vertices in the bound chunk
uniform uint u_base;     // first vertex of this dispatch within the chunk
uniform uint u_pass;     // 0: start every path line from in_pos; else continue from pass_state
uniform uint u_attempts;  // steps (accepted or rejected) per path line in this pass

// Outcomes in out_stats.w (bits 0–7; bit 8: band violation), decoded by path_line_status.h.
const uint STATUS_OK = 0u;
const uint STATUS_NONFINITE = 1u;
const uint STATUS_HMIN = 2u;
const uint STATUS_MAX_STEPS = 3u;
const uint STATUS_PENDING = 1u << 9;  // between passes only; never in a finished path line's word

REAL ratio_pow(REAL q, int k) {
  if (k == 2) return q * q;
  if (k == 1) return q;
  if (k == 3) return q * q * q;
  REAL v = q;
  for (int i = 1; i < k; ++i) v *= q;
  return v;
}

// S^(−1/k) for S ≥ 1 (generic exponent k; k = 2 uses sqrt).
REAL inv_root(REAL S, int k) {
  REAL y = REAL(pow(float(S), -1.0 / float(k)));
#if VFSD_DOUBLE
  for (int it = 0; it < 2; ++it) y = y * (REAL(k + 1) - S * ratio_pow(y, k)) / REAL(k);  // Newton on y^−k = S
#endif
  return y;
}

// The smooth polygon distance of Eq. 6 and its gradient (docs/method.md §4b), in one pass: the running sums
// S = Σ (m/l_j)^k and G = Σ (m/l_j)^(k+1) ∇l_j are rescaled whenever the running minimum m drops.
// Returns false (d = 0, ∇d = 0) when x lies on the polygon, as PolygonDistance::evaluate.
bool polygon_distance(int base, int n, VEC3 x, out REAL d, out VEC3 grad) {
  const int k = K_EXP;
  REAL m = REAL(0);
  REAL S = REAL(0);
  VEC3 G = VEC3(0);
  d = REAL(0);
  grad = VEC3(0);
  for (int j = 0; j < n; ++j) {
    const VEC4 P = seg_p[base + j];
    const VEC4 Sg = seg_s[base + j];
    const VEC3 xp = x - P.xyz;
    REAL tau = dot(xp, Sg.xyz) * P.w;
    if (tau <= REAL(0)) tau = REAL(0);
    else if (tau >= REAL(1)) tau = REAL(1);
    const VEC3 r = xp - tau * Sg.xyz;
    const REAL l = length(r);
    if (!(l > max(Sg.w, integ2.z))) return false;  // on the curve
    const VEC3 nj = r / l;
    if (j == 0) {
      m = l;
    } else if (l < m) {
      const REAL q = l / m;
      const REAL qk = ratio_pow(q, k);
      S *= qk;
      G *= qk * q;
      m = l;
    }
    const REAL q = m / l;
    const REAL qk = ratio_pow(q, k);
    S += qk;
    G += (qk * q) * nj;
  }
  d = k == 2 ? m / sqrt(S) : m * inv_root(S, k);
  const REAL dm = d / m;
  grad = (ratio_pow(dm, k) * dm) * G;  // Σ (d/l_j)^(k+1) ∇l_j
  return true;
}

#if VFSD_DOUBLE
// sin and cos in double precision (GLSL has none): Cody–Waite reduction by π/2, Taylor on |r| ≤ π/4.
void sin_cos(double x, out double s, out double c) {
  const double two_over_pi = 6.36619772367581382433e-01lf;
  const double pio2_1 = 1.57079632673412561417e+00lf;   // first 33 bits of π/2
  const double pio2_1t = 6.07710050650619224932e-11lf;  // π/2 − pio2_1
  const double kq = floor(x * two_over_pi + 0.5lf);
  const double r = (x - kq * pio2_1) - kq * pio2_1t;
  const double r2 = r * r;
  double ps = 2.8114572543455206e-15lf;
  ps = ps * r2 - 7.647163731819816e-13lf;
  ps = ps * r2 + 1.6059043836821613e-10lf;
  ps = ps * r2 - 2.505210838544172e-08lf;
  ps = ps * r2 + 2.7557319223985893e-06lf;
  ps = ps * r2 - 1.984126984126984e-04lf;
  ps = ps * r2 + 8.333333333333333e-03lf;
  ps = ps * r2 - 1.6666666666666666e-01lf;
  const double sr = r + r * r2 * ps;
  double pc = 4.779477332387385e-14lf;
  pc = pc * r2 - 1.1470745597729725e-11lf;
  pc = pc * r2 + 2.08767569878681e-09lf;
  pc = pc * r2 - 2.755731922398589e-07lf;
  pc = pc * r2 + 2.48015873015873e-05lf;
  pc = pc * r2 - 1.388888888888889e-03lf;
  pc = pc * r2 + 4.1666666666666664e-02lf;
  pc = pc * r2 - 0.5lf;
  const double cr = 1.0lf + r2 * pc;
  const int quadrant = int(kq - 4.0lf * floor(kq * 0.25lf));
  if (quadrant == 0) { s = sr; c = cr; }
  else if (quadrant == 1) { s = cr; c = -sr; }
  else if (quadrant == 2) { s = -sr; c = -cr; }
  else { s = -cr; c = sr; }
}
#else
void sin_cos(float x, out float s, out float c) {
  s = sin(x);
  c = cos(x);
}
#endif

// R_t = R(â, tθ) as Eigen::AngleAxis::toRotationMatrix builds it.
MAT3 rotation_at(REAL t) {
  REAL sn, cs;
  sin_cos(t * motion_centre.w, sn, cs);
  const VEC3 a = motion_vec.xyz;
  const VEC3 sa = sn * a;
  const VEC3 c1 = (REAL(1) - cs) * a;
  const REAL r01 = c1.x * a.y - sa.z, r10 = c1.x * a.y + sa.z;
  const REAL r02 = c1.x * a.z + sa.y, r20 = c1.x * a.z - sa.y;
  const REAL r12 = c1.y * a.z - sa.x, r21 = c1.y * a.z + sa.x;
  const REAL r00 = c1.x * a.x + cs, r11 = c1.y * a.y + cs, r22 = c1.z * a.z + cs;
  return MAT3(r00, r10, r20, r01, r11, r21, r02, r12, r22);  // column-major
}

// v from the blend b and ∇b: the closed forms of field/blended_velocity.cpp (translation, rotation) and the
// expanded generic form (twist).
VEC3 field_velocity(VEC3 x, REAL b, VEC3 gb) {
  const VEC3 y = x - field_centre.xyz;
  const VEC3 a = field_dir.xyz;
  const REAL mag = field_dir.w;
#if FIELD_KIND == 0
  return mag * (b * b * a + b * cross(gb, cross(a, y)));  // L[b² d̂ + b ∇b × (d̂ × y)]
#elif FIELD_KIND == 1
  const REAL s = dot(a, y);
  const VEC3 yp = y - s * a;
  return mag * (b * b * cross(a, y) + REAL(0.5) * b * cross(gb, REAL(2) * s * yp - dot(yp, yp) * a));
#else
  const REAL s = dot(a, y);
  const VEC3 yp = y - s * a;
  const REAL e = mag * s * s;
  const REAL f = dot(yp, yp);
  const VEC3 ge = (REAL(2) * mag * s) * a;
  const VEC3 gf = REAL(2) * yp;
  return b * b * cross(ge, gf) + b * cross(gb, e * gf - f * ge);  // b²(∇e×∇f) + b∇b×(e∇f − f∇e)
#endif
}

// v(x, t) (docs/method.md §4d–e) with δ_i(x,t) and δ_o(x).
VEC3 velocity(VEC3 x, REAL t, out REAL delta_i, out REAL delta_o) {
  REAL di, dd;
  VEC3 gi, go;
#if MOTION_KIND == 0
  polygon_distance(0, counts.x, x - t * motion_vec.xyz, di, gi);   // d_i⁰(x − tD)
#else
  const MAT3 R = rotation_at(t);
  const VEC3 c = motion_centre.xyz;
  polygon_distance(0, counts.x, transpose(R) * (x - c) + c, di, gi);  // d_i⁰(R_tᵀ(x − c) + c)
  gi = R * gi;
#endif
  polygon_distance(MAX_SEG, counts.y, x, dd, go);
  delta_i = di - blend_params.x;
  delta_o = dd - blend_params.y;
  // Blend of Eq. 7 in closed form (docs/method.md §4c), overflow-free quotients as in field/blend.cpp.
  REAL b;
  VEC3 gb;
  if (delta_i <= REAL(0)) {
    b = REAL(1);
    gb = VEC3(0);
  } else if (delta_o <= REAL(0)) {
    b = REAL(0);
    gb = VEC3(0);
  } else {
    const REAL r = blend_params.w / blend_params.z;
    const REAL q = delta_i / delta_o;
    const REAL rho = r * q * q * q;
    REAL bi, bo;
    if (rho <= REAL(1)) {
      b = REAL(1) / (REAL(1) + rho);
      const REAL base = r / ((REAL(1) + rho) * (REAL(1) + rho));
      bi = base * q * q / delta_o;
      bo = base * q * q * q / delta_o;
    } else {
      const REAL sigma = REAL(1) / rho;
      b = sigma / (REAL(1) + sigma);
      const REAL base = REAL(1) / (r * ((REAL(1) + sigma) * (REAL(1) + sigma)));
      const REAL qinv = delta_o / delta_i;
      bi = base * qinv * qinv * qinv / delta_i;
      bo = base * qinv * qinv / delta_i;
    }
    gb = REAL(3) * (bo * go - bi * gi);
  }
  return field_velocity(x, b, gb);
}

VEC3 v_at(VEC3 x, REAL t) {
  REAL a, b;
  return velocity(x, t, a, b);
}

#if JACOBIAN
// The smooth polygon distance with its Hessian (PolygonDistance::evaluate_with_hessian, docs/method.md §4b):
//   H_d = Σ w_j (H_l_j − (k+1) ∇l_j ∇l_jᵀ / l_j) + (k+1) ∇d ∇dᵀ / d,   w_j = (d/l_j)^(k+1),
// H_l_j = (I − ŝŝᵀ − n nᵀ)/l inside the segment's slab, (I − n nᵀ)/l in the end-cap zones (segment_distance.cpp).
// The sum runs with weights (m/l_j)^(k+1) rescaled like G in polygon_distance, then times (d/m)^(k+1).
bool polygon_distance_h(int base, int n, VEC3 x, out REAL d, out VEC3 grad, out MAT3 H) {
  const int k = K_EXP;
  REAL m = REAL(0);
  REAL S = REAL(0);
  VEC3 G = VEC3(0);
  MAT3 A = MAT3(0);
  d = REAL(0);
  grad = VEC3(0);
  H = MAT3(0);
  for (int j = 0; j < n; ++j) {
    const VEC4 P = seg_p[base + j];
    const VEC4 Sg = seg_s[base + j];
    const VEC3 xp = x - P.xyz;
    REAL tau = dot(xp, Sg.xyz) * P.w;
    bool inside = true;
    if (tau <= REAL(0)) {
      tau = REAL(0);
      inside = false;
    } else if (tau >= REAL(1)) {
      tau = REAL(1);
      inside = false;
    }
    const VEC3 r = xp - tau * Sg.xyz;
    const REAL l = length(r);
    if (!(l > max(Sg.w, integ2.z))) return false;  // on the curve
    const VEC3 nj = r / l;
    // H_l − (k+1) n nᵀ/l = (I − [inside] ŝŝᵀ − (k+2) n nᵀ)/l, with ŝŝᵀ = (Q−P)(Q−P)ᵀ/|Q−P|².
    MAT3 T = MAT3(REAL(1)) - REAL(k + 2) * outerProduct(nj, nj);
    if (inside) T -= P.w * outerProduct(Sg.xyz, Sg.xyz);
    T *= REAL(1) / l;
    if (j == 0) {
      m = l;
    } else if (l < m) {
      const REAL q = l / m;
      const REAL qk = ratio_pow(q, k);
      S *= qk;
      G *= qk * q;
      A *= qk * q;
      m = l;
    }
    const REAL q = m / l;
    const REAL qk = ratio_pow(q, k);
    S += qk;
    G += (qk * q) * nj;
    A += (qk * q) * T;
  }
  d = k == 2 ? m / sqrt(S) : m * inv_root(S, k);
  const REAL dm = d / m;
  const REAL w = ratio_pow(dm, k) * dm;
  grad = w * G;
  H = w * A + (REAL(k + 1) / d) * outerProduct(grad, grad);
  return true;
}

// β δ_i^(−a) δ_o^(−c) of field/blend.cpp ("scaled"), through the bounded ratio q = δ_i/δ_o.
REAL blend_scaled(int a, int c, bool small, REAL r, REAL q, REAL denom, REAL di, REAL dd) {
  if (small) {
    REAL v = r / denom;
    for (int i = 0; i < 3 - a; ++i) v *= q;
    for (int i = 0; i < a + c; ++i) v /= dd;
    return v;
  }
  const REAL qinv = dd / di;
  REAL v = REAL(1) / (r * denom);
  for (int i = 0; i < 3 - c; ++i) v *= qinv;
  for (int i = 0; i < a + c; ++i) v /= di;
  return v;
}

// b, ∇b and H_b = β[(1−2b)∇g∇gᵀ − H_g] (field/blend.cpp with the Hessian).
void blend_h(REAL d_i, VEC3 gi, MAT3 Hi, REAL d_o, VEC3 go, MAT3 Ho, out REAL b, out VEC3 gb, out MAT3 Hb) {
  const REAL di = d_i - blend_params.x;
  const REAL dd = d_o - blend_params.y;
  gb = VEC3(0);
  Hb = MAT3(0);
  if (di <= REAL(0)) {
    b = REAL(1);
    return;
  }
  if (dd <= REAL(0)) {
    b = REAL(0);
    return;
  }
  const REAL r = blend_params.w / blend_params.z;
  const REAL q = di / dd;
  const REAL rho = r * q * q * q;
  const bool small = rho <= REAL(1);
  const REAL sigma = small ? REAL(0) : REAL(1) / rho;
  b = small ? REAL(1) / (REAL(1) + rho) : sigma / (REAL(1) + sigma);
  const REAL denom = small ? (REAL(1) + rho) * (REAL(1) + rho) : (REAL(1) + sigma) * (REAL(1) + sigma);
  const REAL bi = blend_scaled(1, 0, small, r, q, denom, di, dd), bo = blend_scaled(0, 1, small, r, q, denom, di, dd);
  gb = REAL(3) * (bo * go - bi * gi);
  const REAL bii = blend_scaled(2, 0, small, r, q, denom, di, dd);
  const REAL bio = blend_scaled(1, 1, small, r, q, denom, di, dd);
  const REAL boo = blend_scaled(0, 2, small, r, q, denom, di, dd);
  const MAT3 gigi = outerProduct(gi, gi), gogo = outerProduct(go, go);
  const MAT3 beta_gg = REAL(9) * (bii * gigi - bio * (outerProduct(gi, go) + outerProduct(go, gi)) + boo * gogo);
  const MAT3 beta_Hg = REAL(3) * (bi * Hi - bii * gigi) - REAL(3) * (bo * Ho - boo * gogo);
  Hb = (REAL(1) - REAL(2) * b) * beta_gg - beta_Hg;
}

// [a]×, column-major.
MAT3 skew(VEC3 a) { return MAT3(REAL(0), a.z, -a.y, -a.z, REAL(0), a.x, a.y, -a.x, REAL(0)); }

// J_v = [∇p]× H_q − [∇q]× H_p with p = b e, q = b f (field/blended_velocity.cpp, blended_jacobian) and the
// scalar pair (e, f) of field/motion_fields.cpp in the frame (its magnitudes are the frame's, glsl_deformer.cpp).
MAT3 field_jacobian(VEC3 x, REAL b, VEC3 gb, MAT3 Hb) {
  const VEC3 y = x - field_centre.xyz;
  const VEC3 a = field_dir.xyz;
  const REAL mag = field_dir.w;
  REAL e, f;
  VEC3 ge, gf;
  MAT3 He = MAT3(0), Hf = MAT3(0);
#if FIELD_KIND == 0
  // û ⟂ d̂ as MotionField::from_motion picks it (any_perpendicular), ŵ = d̂ × û; J_v does not depend on û.
  const VEC3 helper = abs(a.x) < REAL(0.9) ? VEC3(1, 0, 0) : VEC3(0, 1, 0);
  const VEC3 u = normalize(helper - dot(helper, a) * a);
  const VEC3 w = cross(a, u);
  e = mag * dot(u, y);
  f = dot(w, y);
  ge = mag * u;
  gf = w;
#else
  const REAL s = dot(a, y);
  const VEC3 yp = y - s * a;
  f = dot(yp, yp);
  gf = REAL(2) * yp;
  Hf = REAL(2) * (MAT3(REAL(1)) - outerProduct(a, a));
#if FIELD_KIND == 1
  e = REAL(0.5) * mag * s;
  ge = (REAL(0.5) * mag) * a;
#else
  e = mag * s * s;
  ge = (REAL(2) * mag * s) * a;
  He = (REAL(2) * mag) * outerProduct(a, a);
#endif
#endif
  const VEC3 gp = b * ge + e * gb;
  const VEC3 gq = b * gf + f * gb;
  const MAT3 Hp = b * He + outerProduct(gb, ge) + outerProduct(ge, gb) + e * Hb;
  const MAT3 Hq = b * Hf + outerProduct(gb, gf) + outerProduct(gf, gb) + f * Hb;
  return skew(gp) * Hq - skew(gq) * Hp;
}

// v(x, t) and J_v(x, t) from one evaluation of both polygon distances with their Hessians.
void velocity_jacobian(VEC3 x, REAL t, out VEC3 v, out MAT3 J) {
  REAL di, dd;
  VEC3 gi, go;
  MAT3 Hi, Ho;
#if MOTION_KIND == 0
  polygon_distance_h(0, counts.x, x - t * motion_vec.xyz, di, gi, Hi);
#else
  const MAT3 R = rotation_at(t);
  const VEC3 c = motion_centre.xyz;
  polygon_distance_h(0, counts.x, transpose(R) * (x - c) + c, di, gi, Hi);
  gi = R * gi;
  Hi = R * Hi * transpose(R);
#endif
  polygon_distance_h(MAX_SEG, counts.y, x, dd, go, Ho);
  REAL b;
  VEC3 gb;
  MAT3 Hb;
  blend_h(di, gi, Hi, dd, go, Ho, b, gb, Hb);
  v = field_velocity(x, b, gb);
  J = field_jacobian(x, b, gb, Hb);
}

// The integrated state: column 0 the position, columns 1–3 the columns of c·F.
#define STATE MAT4X3
STATE rhs(STATE y, REAL t) {
  VEC3 v;
  MAT3 J;
  velocity_jacobian(y[0], t, v, J);
  const MAT3 M = J * MAT3(y[1], y[2], y[3]);
  return MAT4X3(v, M[0], M[1], M[2]);
}
REAL max_abs(VEC3 e) {
  const VEC3 a = abs(e);
  return max(a.x, max(a.y, a.z));
}
REAL max_abs(STATE e) { return max(max(max_abs(e[0]), max_abs(e[1])), max(max_abs(e[2]), max_abs(e[3]))); }
const uint STATE_SLOTS = 4u;
void save_state(uint at, STATE y, REAL w) {
  pass_state[at] = VEC4(y[0], w);
  pass_state[at + 1u] = VEC4(y[1], REAL(0));
  pass_state[at + 2u] = VEC4(y[2], REAL(0));
  pass_state[at + 3u] = VEC4(y[3], REAL(0));
}
STATE load_state(uint at, out REAL w) {
  w = pass_state[at].w;
  return MAT4X3(pass_state[at].xyz, pass_state[at + 1u].xyz, pass_state[at + 2u].xyz, pass_state[at + 3u].xyz);
}
bool finite3(VEC3 v) { return !any(isnan(v)) && !any(isinf(v)); }
bool finite_state(STATE y) { return finite3(y[0]) && finite3(y[1]) && finite3(y[2]) && finite3(y[3]); }
VEC3 position(STATE y) { return y[0]; }
STATE initial_state(VEC3 x) {
  const REAL c = integ2.w;
  return MAT4X3(x, VEC3(c, 0, 0), VEC3(0, c, 0), VEC3(0, 0, c));
}
#else
#define STATE VEC3
STATE rhs(STATE x, REAL t) { return v_at(x, t); }
REAL max_abs(VEC3 e) {
  const VEC3 a = abs(e);
  return max(a.x, max(a.y, a.z));
}
bool finite3(VEC3 v) { return !any(isnan(v)) && !any(isinf(v)); }
bool finite_state(STATE y) { return finite3(y); }
VEC3 position(STATE y) { return y; }
STATE initial_state(VEC3 x) { return x; }
const uint STATE_SLOTS = 1u;
void save_state(uint at, STATE y, REAL w) { pass_state[at] = VEC4(y, w); }
STATE load_state(uint at, out REAL w) {
  w = pass_state[at].w;
  return pass_state[at].xyz;
}
#endif
const uint PASS_SLOTS = 2u * STATE_SLOTS + 1u;  // x, k1, controller

// err^(−1/5) for err clamped to [1.8e−4, 1900], where the elementary factor's clamps saturate; double
// refines the float estimate by Newton on y^−5 = err.
REAL inv_fifth_root(REAL err) {
  const REAL e = clamp(err, REAL(18) / REAL(100000), REAL(1900));
  REAL y = REAL(pow(float(e), -0.2));
#if VFSD_DOUBLE
  for (int it = 0; it < 2; ++it) {
    const REAL y2 = y * y;
    y = y * (REAL(6) - e * y2 * y2 * y) / REAL(5);
  }
#endif
  return y;
}

REAL clamp_factor(REAL f) { return clamp(f, REAL(1) / REAL(5), REAL(5)); }

// The step-size controller of dopri5_tableau.h (next_step_factor): after a rejection the elementary
// factor 0.9·err^(−1/5), at most 1; after an acceptance the smallest of the elementary factor,
// Gustafsson's predictive one 0.9·(h/h_acc)·(err_acc/err)^(1/5)·err^(−1/5) (from the previous
// accepted step, y_acc = err_acc^(−1/5) with err_acc ≥ 1e−2) and the cap (1 right after a rejection).
REAL next_step_factor(bool accepted, REAL y, REAL h, REAL h_acc, REAL y_acc, REAL cap) {
  const REAL elementary = clamp_factor(REAL(9) / REAL(10) * y);
  if (!accepted) return min(elementary, REAL(1));
  const REAL predictive = h_acc > REAL(0) ? clamp_factor(REAL(9) / REAL(10) * (h / h_acc) * (y * y / y_acc)) : REAL(5);
  return min(min(elementary, predictive), cap);
}

void main() {
  const uint lid = (gl_WorkGroupID.y * gl_NumWorkGroups.x + gl_WorkGroupID.x) * uint(WG_SIZE) +
                     gl_LocalInvocationIndex;
  const uint idx = u_base + lid;
  if (idx >= u_count) return;

  const uint at = idx * PASS_SLOTS;  // this path line's pass_state
  STATE x;
  STATE k1;
  uint status = STATUS_OK;
  REAL t = REAL(0);
  REAL h = REAL(0);
  REAL h_failed = REAL(0);  // STATUS_HMIN: the shrunk step, for the message (path_line_status.h)
  REAL h_acc = REAL(0), y_acc = REAL(1), cap = REAL(5);  // DOPRI5 controller history (StepHistory)
  int accepted = 0, rejected = 0, evaluations = 0;
  if (u_pass != 0u) {
    const uvec4 st = out_stats[idx];
    if ((st.w & STATUS_PENDING) == 0u) return;  // finished in an earlier pass
    accepted = int(st.x);
    rejected = int(st.y);
    evaluations = int(st.z);
    x = load_state(at, t);
    k1 = load_state(at + STATE_SLOTS, h);
    const VEC4 ctl = pass_state[at + 2u * STATE_SLOTS];
    h_acc = ctl.x;
    y_acc = ctl.y;
    cap = ctl.z;
  } else {
    x = initial_state(in_pos[idx].xyz);
    k1 = x;
  }

#if INTEGRATOR == 1
  {
    // Classic RK4, N equal steps (the test oracle); t = i·h after step i.
    const int steps = modes.y;
    const REAL hs = integ2.y;
    int i = accepted;
    const int end = min(steps, i + int(u_attempts));
    for (; i < end; ++i) {
      const REAL ti = REAL(i) * hs;
      const STATE q1 = rhs(x, ti);
      const STATE q2 = rhs(x + REAL(0.5) * hs * q1, ti + REAL(0.5) * hs);
      const STATE q3 = rhs(x + REAL(0.5) * hs * q2, ti + REAL(0.5) * hs);
      const STATE q4 = rhs(x + hs * q3, ti + hs);
      x += (hs / REAL(6)) * (q1 + REAL(2) * q2 + REAL(2) * q3 + q4);
    }
    accepted = i;
    evaluations = 4 * i;
    t = i >= steps ? REAL(1) : REAL(i) * hs;
  }
#else
  {
    // Dormand–Prince 5(4), FSAL (Dormand & Prince 1980), as integrate_dopri5.
    const REAL c2 = REAL(1) / REAL(5), c3 = REAL(3) / REAL(10), c4 = REAL(4) / REAL(5), c5 = REAL(8) / REAL(9);
    const REAL a21 = REAL(1) / REAL(5);
    const REAL a31 = REAL(3) / REAL(40), a32 = REAL(9) / REAL(40);
    const REAL a41 = REAL(44) / REAL(45), a42 = REAL(-56) / REAL(15), a43 = REAL(32) / REAL(9);
    const REAL a51 = REAL(19372) / REAL(6561), a52 = REAL(-25360) / REAL(2187), a53 = REAL(64448) / REAL(6561),
               a54 = REAL(-212) / REAL(729);
    const REAL a61 = REAL(9017) / REAL(3168), a62 = REAL(-355) / REAL(33), a63 = REAL(46732) / REAL(5247),
               a64 = REAL(49) / REAL(176), a65 = REAL(-5103) / REAL(18656);
    const REAL b1 = REAL(35) / REAL(384), b3 = REAL(500) / REAL(1113), b4 = REAL(125) / REAL(192),
               b5 = REAL(-2187) / REAL(6784), b6 = REAL(11) / REAL(84);
    const REAL e1 = REAL(71) / REAL(57600), e3 = REAL(-71) / REAL(16695), e4 = REAL(71) / REAL(1920),
               e5 = REAL(-17253) / REAL(339200), e6 = REAL(22) / REAL(525), e7 = REAL(-1) / REAL(40);
    const REAL atol = integ.x, h_max = integ.z, h_min = integ.w, t_last = integ2.x;
    const int max_steps = counts.w;
    const REAL y_acc_max = inv_fifth_root(REAL(1) / REAL(100));  // err_acc ≥ 1e−2

    if (u_pass == 0u) {
      h = min(integ.y, h_max);
      k1 = rhs(x, t);
      evaluations = 1;
    }
    int budget = int(u_attempts);
    while (t < REAL(1) && budget > 0) {
      --budget;
      bool last = false;
      if (t + h >= t_last) {
        h = REAL(1) - t;
        last = true;
      }
      const STATE k2 = rhs(x + h * (a21 * k1), t + c2 * h);
      const STATE k3 = rhs(x + h * (a31 * k1 + a32 * k2), t + c3 * h);
      const STATE k4 = rhs(x + h * (a41 * k1 + a42 * k2 + a43 * k3), t + c4 * h);
      const STATE k5 = rhs(x + h * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4), t + c5 * h);
      const STATE k6 = rhs(x + h * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), t + h);
      const STATE x_new = x + h * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
      const STATE k7 = rhs(x_new, t + h);
      evaluations += 6;
      // Max norm over every state component (integrate_dopri5_state).
      const REAL err = max_abs(h * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7)) / atol;
      if (isnan(err) || isinf(err) || !finite_state(x_new)) {
        status = STATUS_NONFINITE;
        break;
      }
      const bool ok = err <= REAL(1);
      const REAL y = inv_fifth_root(err);
      const REAL factor = next_step_factor(ok, y, h, h_acc, y_acc, cap);
      if (ok) {
        t = last ? REAL(1) : t + h;
        x = x_new;
        k1 = k7;  // FSAL
        ++accepted;
        h_acc = h;
        y_acc = min(y, y_acc_max);
        cap = REAL(5);
        h = min(h * factor, h_max);
      } else {
        ++rejected;
        cap = REAL(1);
        h *= factor;
        if (h < h_min) {
          status = STATUS_HMIN;
          h_failed = h;
          break;
        }
      }
      if (accepted + rejected > max_steps) {
        status = STATUS_MAX_STEPS;
        break;
      }
    }
  }
#endif

  const bool finished = status != STATUS_OK || t >= REAL(1);
  uint violation = 0u;
  if (finished && status == STATUS_OK) {
    REAL di, dd;
    velocity(position(x), REAL(1), di, dd);
    violation = (di <= REAL(0) || dd <= REAL(0)) ? 1u : 0u;
  }
  // The sentinel: a loop of modes.z (= 7, not known to the compiler) iterations runs fewer only when the
  // invocation's loop budget ran out during this pass, i.e. some loop above stopped early. Seven, not two,
  // so that a compiler that peeled or unrolled it by two would still count short.
  int probe = 0;
  for (int i = 0; i < modes.z; ++i) ++probe;
  if (probe != modes.z) {
    atomicAdd(pass_retry, 1u);
    return;
  }
  if (!finished) {
    save_state(at, x, t);
    save_state(at + STATE_SLOTS, k1, h);
    pass_state[at + 2u * STATE_SLOTS] = VEC4(h_acc, y_acc, cap, REAL(0));
    out_stats[idx] = uvec4(uint(accepted), uint(rejected), uint(evaluations), STATUS_PENDING);
    atomicAdd(pass_unfinished, 1u);
    return;
  }
  // A failed path line reports (the shrunk step, 0, 0, the time it is stuck at) instead of its position.
  out_pos[idx] = status == STATUS_OK ? VEC4(position(x), REAL(0)) : VEC4(h_failed, REAL(0), REAL(0), t);
#if JACOBIAN
  // Written out, not in a loop: the sentinel passed, but the budget may be spent by now.
  out_grad[3u * idx] = VEC4(x[1], REAL(0));
  out_grad[3u * idx + 1u] = VEC4(x[2], REAL(0));
  out_grad[3u * idx + 2u] = VEC4(x[3], REAL(0));
#endif
  out_stats[idx] = uvec4(uint(accepted), uint(rejected), uint(evaluations), status | (violation << 8));
}
