#include "deform/central_boundary.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/errors.h"
#include "deform/problem_field.h"

namespace vfsd {

namespace {

std::shared_ptr<Problem> stage_problem(const Problem& P, const char* stage, const PolygonDistance& inner,
                                       double t_inner, double w_inner, const PolygonDistance& outer,
                                       double t_outer, double w_outer) {
  const Eigen::Vector3d knob = P.rest.V.row(P.regions.knob_vertex).transpose();
  try {
    auto s = make_problem(P.name + " (" + stage + ")", P.rest, Boundaries{inner, outer, {t_inner, t_outer, w_inner, w_outer}},
                          knob, P.motion, P.integration, false);
    return s;
  } catch (const InvalidInput& e) {
    VFSD_THROW(InvalidInput, "central boundary: ", stage, ": ", e.what());
  }
}

double margin(const PreflightReport& r) { return r.min_gap - (r.inner_radius + r.outer_radius); }

}  // namespace

RigidMotion central_stage_inner_motion(const Problem& problem, double amount) {
  VFSD_ASSERT(problem.central != nullptr);
  return problem.motion.scaled(amount * (1.0 - problem.central->fraction));
}

RigidMotion central_motion(const Problem& problem, double amount) {
  VFSD_ASSERT(problem.central != nullptr);
  return problem.motion.scaled(amount * problem.central->fraction);
}

CentralPreflight preflight_central(const CentralStages& st, const RigidMotion& full, double amount) {
  CentralPreflight out;
  const Boundaries& a = st.inner_stage->boundaries;
  const Boundaries& b = st.outer_stage->boundaries;
  out.inner_stage = preflight_tubes(a.inner, a.outer, st.inner_radii, full.scaled(amount * (1.0 - st.fraction)));
  out.outer_stage = preflight_tubes(b.inner, b.outer, st.outer_radii, full.scaled(amount * st.fraction));
  out.ok = out.inner_stage.ok && out.outer_stage.ok;
  if (!out.inner_stage.ok) out.message = "inner and central boundary: " + out.inner_stage.message;
  if (!out.outer_stage.ok)
    out.message += (out.message.empty() ? "" : "; ") + std::string("central and outer boundary: ") + out.outer_stage.message;
  if (!out.ok) out.message += detail::concat(" (central fraction ", st.fraction, ")");
  return out;
}

double choose_central_fraction(const CentralStages& st, const RigidMotion& full) {
  const Boundaries& a = st.inner_stage->boundaries;
  const Boundaries& b = st.outer_stage->boundaries;
  double best = 0.5, best_margin = -std::numeric_limits<double>::infinity();
  for (int k = 1; k <= 19; ++k) {  // ties: the first, i.e. the smallest α
    const double alpha = k / 20.0;
    const double m = std::min(margin(preflight_tubes(a.inner, a.outer, st.inner_radii, full.scaled(1.0 - alpha))),
                              margin(preflight_tubes(b.inner, b.outer, st.outer_radii, full.scaled(alpha))));
    if (m > best_margin + 1e-12 * std::abs(best_margin)) {
      best_margin = m;
      best = alpha;
    }
  }
  return best;
}

std::shared_ptr<const CentralStages> make_central_stages(const Problem& P, CentralBoundary central) {
  VFSD_CHECK(!P.quadratic_twist, "central boundary: the quadratic twist is not supported (its field is normalised on "
                                 "the inner polygon; use the default twist field)");
  VFSD_CHECK(central.threshold > 0.0 && std::isfinite(central.threshold), "central boundary: threshold must be > 0, got ",
             central.threshold);
  VFSD_CHECK(central.weight > 0.0 && std::isfinite(central.weight), "central boundary: weight must be > 0, got ",
             central.weight);
  if (central.fraction)
    VFSD_CHECK(*central.fraction > 0.0 && *central.fraction < 1.0, "central boundary: fraction must be in (0, 1), got ",
               *central.fraction);
  const PolygonDistance polygon(central.points, P.boundaries.inner.k());
  const Boundaries& B = P.boundaries;
  auto st = std::make_shared<CentralStages>();
  st->inner_stage = stage_problem(P, "inner stage", B.inner, B.params.t_inner, B.params.w_inner, polygon,
                                  central.threshold, central.weight);
  st->outer_stage = stage_problem(P, "outer stage", polygon, central.threshold, central.weight, B.outer,
                                  B.params.t_outer, B.params.w_outer);
  const Regions& a = st->inner_stage->regions;
  const Regions& b = st->outer_stage->regions;
  for (int v = 0; v < P.rest.num_vertices(); ++v) {
    const Region L = P.regions.labels[v], ra = a.labels[v], rb = b.labels[v];
    bool ok = false;
    switch (L) {
      case Region::Handle: ok = ra == Region::Handle && rb == Region::Handle; break;
      case Region::InnerBand: ok = ra == Region::InnerBand && rb == Region::Handle; break;
      case Region::Support:
        ok = (ra == Region::Support && rb == Region::Handle) || (ra == Region::OuterBand && rb == Region::InnerBand) ||
             (ra == Region::Fixed && rb == Region::Support);
        break;
      case Region::OuterBand: ok = ra == Region::Fixed && rb == Region::OuterBand; break;
      case Region::Fixed: ok = ra == Region::Fixed && rb == Region::Fixed; break;
    }
    if (!ok) {
      const Eigen::Vector3d x = P.rest.V.row(v).transpose();
      VFSD_THROW(InvalidInput, "central boundary: vertex ", v, " at (", x.x(), ", ", x.y(), ", ", x.z(), ") is ",
                 region_name(L), " between inner and outer, but ", region_name(ra), " between inner and central and ",
                 region_name(rb), " between central and outer: the central band must lie in the support and split it");
    }
    if (ra == Region::OuterBand) st->central_band.push_back(v);
  }
  const Boundaries& sa = st->inner_stage->boundaries;
  const Boundaries& sb = st->outer_stage->boundaries;
  st->inner_radii = tube_radii(sa.inner, sa.params.t_inner, sa.outer, sa.params.t_outer);
  st->outer_radii = tube_radii(sb.inner, sb.params.t_inner, sb.outer, sb.params.t_outer);
  st->boundary = std::move(central);
  if (st->boundary.fraction) {
    st->fraction = *st->boundary.fraction;
  } else {
    st->fraction = P.motion.is_identity() ? 0.5 : choose_central_fraction(*st, P.motion);
    st->fraction_chosen = true;
  }
  return st;
}

CentralField make_central_field(const Problem& P, double amount) {
  VFSD_CHECK(P.central != nullptr, "central field: the problem has no central boundary");
  const CentralStages& st = *P.central;
  const RigidMotion a = central_stage_inner_motion(P, amount), c = central_motion(P, amount);
  return CentralField(make_vfsd_field(*st.inner_stage, a), make_vfsd_field(*st.outer_stage, c), c);
}

CentralSide central_side(const CentralStages& st, int v) {
  return st.outer_stage->regions.labels[v] == Region::Support ? CentralSide::Outer : CentralSide::Inner;
}

}  // namespace vfsd
