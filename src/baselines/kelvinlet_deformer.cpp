#include "baselines/kelvinlet_deformer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

#include "baselines/constraint_split.h"
#include "baselines/kelvinlet.h"
#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

void KelvinletSettings::validate() const {
  VFSD_CHECK(steps >= 1 && steps <= 100000, "kelvinlet: steps must lie in [1, 100000], got ", steps);
  VFSD_CHECK(std::isfinite(poisson_ratio) && poisson_ratio >= 0.0 && poisson_ratio <= 0.5,
             "kelvinlet: poisson_ratio must lie in [0, 0.5], got ", poisson_ratio);
  VFSD_CHECK(scales == 1 || scales == 2, "kelvinlet: scales must be 1 or 2, got ", scales);
  VFSD_CHECK(std::isfinite(radius_scale) && radius_scale > 0.0, "kelvinlet: radius_scale must be positive, got ",
             radius_scale);
  VFSD_CHECK(threads >= 0, "kelvinlet: threads must be >= 0, got ", threads);
}

KelvinletDeformer::KelvinletDeformer(KelvinletSettings settings) : settings_(settings) {
  settings_.validate();
  const KelvinletMaterial m = KelvinletMaterial::from(1.0, settings_.poisson_ratio);
  a_ = m.a;
  b_ = m.b;
}

void KelvinletDeformer::prepare(std::shared_ptr<const Problem> problem) {
  const std::string name = method();
  const int n = require_labelled_problem(problem.get(), name);
  Stopwatch watch;
  support_.clear();
  inner_band_.clear();
  outer_band_.clear();
  rigid_.clear();
  for (int v = 0; v < n; ++v) {
    const Region r = problem->regions.labels[v];
    if (r == Region::Support) support_.push_back(v);
    if (r == Region::InnerBand) inner_band_.push_back(v);
    if (r == Region::OuterBand) outer_band_.push_back(v);
    if (problem->regions.is_rigid(v)) rigid_.push_back(v);
  }
  const PolygonDistance& inner = problem->boundaries.inner;
  centre_ = inner.barycenter();
  double sum2 = 0.0;
  for (const auto& q : inner.points()) sum2 += (q - centre_).squaredNorm();
  const double radius = std::sqrt(sum2 / static_cast<double>(inner.points().size()));
  VFSD_CHECK(std::isfinite(radius) && radius > 1e-12 * std::max(problem->bbox_diagonal, 1e-300), name,
             ": the inner polygon has RMS radius ", radius, " about its barycentre: no brush radius");
  if (settings_.mode == KelvinletMode::Brush) {
    eps1_ = settings_.radius_scale * radius;
    eps2_ = settings_.scales == 2 ? std::max(problem->boundaries.outer.true_distance(centre_), 2.0 * eps1_) : 0.0;
  } else {
    const auto mean_segment = [](const PolygonDistance& poly) {
      double sum = 0.0;
      for (const Segment& s : poly.segments()) sum += s.s.norm();
      return sum / static_cast<double>(poly.segments().size());
    };
    eps1_ = settings_.radius_scale * mean_segment(inner);
    eps2_ = settings_.radius_scale * mean_segment(problem->boundaries.outer);
    VFSD_CHECK(eps1_ > 0.0 && eps2_ > 0.0, name, ": a boundary polygon has zero mean segment length");
    anchor_rest_ = inner.points();
    inner_anchors_ = static_cast<int>(anchor_rest_.size());
    for (const auto& q : problem->boundaries.outer.points()) anchor_rest_.push_back(q);
    anchor_eps_.assign(anchor_rest_.size(), eps2_);
    std::fill(anchor_eps_.begin(), anchor_eps_.begin() + inner_anchors_, eps1_);
  }
  problem_ = std::move(problem);
  setup_ms_ = watch.elapsed_ms();
}

std::vector<KelvinletDeformer::Step> KelvinletDeformer::steps_for(double amount) const {
  // No step at λ = 0 (the rest mesh exactly), at least one otherwise.
  const int count = amount == 0.0 ? 0 : std::max(1, static_cast<int>(std::ceil(settings_.steps * std::abs(amount))));
  const RigidMotion& motion = problem_->motion;
  std::vector<Step> steps(count);
  if (settings_.mode == KelvinletMode::Anchored) {
    for (int k = 0; k < count; ++k)
      steps[k] = anchored_step(motion.scaled(amount * k / count), motion.scaled(amount * (k + 1) / count));
    return steps;
  }
  Eigen::Vector3d from = centre_;
  for (int k = 0; k < count; ++k) {
    const double t0 = amount * k / count, t1 = amount * (k + 1) / count;
    const Eigen::Vector3d to = motion.scaled(t1).apply(centre_);
    steps[k].centre = from;
    steps[k].delta = to - from;
    steps[k].omega = motion.kind == RigidMotion::Kind::Rotation ? Eigen::Vector3d((t1 - t0) * motion.angle * motion.axis)
                                                                : Eigen::Vector3d::Zero();
    from = to;
  }
  return steps;
}

KelvinletDeformer::Step KelvinletDeformer::anchored_step(const RigidMotion& from, const RigidMotion& to) const {
  const KelvinletMaterial m{a_, b_};
  const int n = static_cast<int>(anchor_rest_.size());
  Step s;
  s.anchors.resize(n);
  Eigen::VectorXd target = Eigen::VectorXd::Zero(3 * n);
  for (int i = 0; i < n; ++i) {
    const bool inner = i < inner_anchors_;
    s.anchors[i] = inner ? from.apply(anchor_rest_[i]) : anchor_rest_[i];
    if (inner) target.segment<3>(3 * i) = to.apply(anchor_rest_[i]) - s.anchors[i];
  }
  // K_ij = the grab kernel of anchor j (its ε) at anchor i: column by column with unit forces.
  Eigen::MatrixXd K(3 * n, 3 * n);
  for (int j = 0; j < n; ++j)
    for (int c = 0; c < 3; ++c)
      for (int i = 0; i < n; ++i)
        K.block<3, 1>(3 * i, 3 * j + c) =
            kelvinlet_grab(s.anchors[i] - s.anchors[j], Eigen::Vector3d::Unit(c), anchor_eps_[j], m);
  const Eigen::VectorXd f = K.partialPivLu().solve(target);
  const double scale = target.norm();
  if (scale > 0.0) {
    const double residual = (K * f - target).norm() / scale;
    if (!(std::isfinite(residual) && residual < 1e-8))
      VFSD_THROW(SolverFailure, method(), ": the anchor force system is singular (relative residual ", residual, ", ",
                 n, " anchors)");
  }
  s.forces.resize(n);
  for (int i = 0; i < n; ++i) s.forces[i] = f.segment<3>(3 * i);
  return s;
}

Eigen::Vector3d KelvinletDeformer::advance(Eigen::Vector3d p, const std::vector<Step>& steps) const {
  const KelvinletMaterial m{a_, b_};
  if (settings_.mode == KelvinletMode::Anchored) {
    for (const Step& s : steps) {
      Eigen::Vector3d u = Eigen::Vector3d::Zero();
      for (std::size_t j = 0; j < s.anchors.size(); ++j) u += kelvinlet_grab(p - s.anchors[j], s.forces[j], anchor_eps_[j], m);
      p += u;
    }
    return p;
  }
  for (const Step& s : steps) {
    const Eigen::Vector3d r = p - s.centre;
    const Eigen::Vector3d grab = grab_brush(r, s.delta, eps1_, eps2_, m);
    Eigen::Vector3d twisted = r;
    const double w = s.omega.norm();
    if (w > 0.0) {
      const double profile = twist_brush_profile(r.norm(), eps1_, eps2_);
      if (settings_.exact_twist)
        twisted = Eigen::AngleAxisd(profile * w, s.omega / w) * r;
      else
        twisted += profile * s.omega.cross(r);
    }
    p = s.centre + twisted + grab;
  }
  return p;
}

Eigen::Vector3d KelvinletDeformer::brush_map(const Eigen::Vector3d& x, double amount) const {
  require_deformable(problem_ != nullptr, amount);
  return advance(x, steps_for(amount));
}

DeformResult KelvinletDeformer::deform(double amount) {
  require_deformable(problem_ != nullptr, amount);
  DeformResult result;
  Stopwatch watch;
  const std::vector<Step> steps = steps_for(amount);
  ConstraintSplit split;
  split.rigid = rigid_;
  result.positions = constrained_positions(*problem_, split, amount);
  const Positions& rest = problem_->rest.V;
  const RigidMotion motion = problem_->motion.scaled(amount);
  // The support and, for the seam sizes, the two bands: one list, one parallel loop.
  std::vector<int> work = support_;
  work.insert(work.end(), inner_band_.begin(), inner_band_.end());
  work.insert(work.end(), outer_band_.begin(), outer_band_.end());
  std::vector<double> seam(work.size(), 0.0);
  const auto body = [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const int v = work[i];
      const Eigen::Vector3d x = rest.row(v).transpose();
      const Eigen::Vector3d y = advance(x, steps);
      if (i < support_.size())
        result.positions.row(v) = y.transpose();
      else if (i < support_.size() + inner_band_.size())
        seam[i] = (y - motion.apply(x)).norm();
      else
        seam[i] = (y - x).norm();
    }
  };
  tbb::task_arena arena(settings_.threads > 0 ? settings_.threads : tbb::task_arena::automatic);
  arena.execute([&] { tbb::parallel_for(tbb::blocked_range<std::size_t>(0, work.size(), 256), body); });
  const auto band_max = [&](std::size_t begin, std::size_t end) {
    double m = 0.0;
    for (std::size_t i = begin; i < end; ++i) m = std::max(m, seam[i]);
    return m / problem_->bbox_diagonal;
  };
  gap_inner_ = band_max(support_.size(), support_.size() + inner_band_.size());
  drift_outer_ = band_max(support_.size() + inner_band_.size(), work.size());
  last_steps_ = static_cast<int>(steps.size());
  result.deform_ms = watch.elapsed_ms();
  finish_result(result, *problem_, settings_.compute_normals, method());
  return result;
}

std::vector<std::pair<std::string, std::string>> KelvinletDeformer::backend_info() const {
  const auto num = [](double x) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", x);
    return std::string(buf);
  };
  std::vector<std::pair<std::string, std::string>> info = {
      {"kelvinlet_mode", settings_.mode == KelvinletMode::Anchored ? "anchored" : "brush"},
      {"kelvinlet_eps1", num(eps1_)},
      {"kelvinlet_eps2", num(eps2_)},
      {"kelvinlet_steps", std::to_string(last_steps_)},
      {"kelvinlet_gap_inner", num(gap_inner_)},
      {"kelvinlet_drift_outer", num(drift_outer_)}};
  if (settings_.mode == KelvinletMode::Brush)
    info.emplace_back("kelvinlet_twist", settings_.exact_twist ? "sphere_rotation" : "displacement");
  else
    info.emplace_back("kelvinlet_anchors", std::to_string(anchor_rest_.size()));
  return info;
}

}  // namespace vfsd
