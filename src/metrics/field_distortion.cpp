// The only OpenVDB translation unit of the testbed (docs/design.md: heavy headers stay inside few TUs):
// the field distortion (metrics/field_distortion.h) and the shape/velocity export (metrics/vdb_export.h).
#include "metrics/field_distortion.h"

#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/PoissonSolver.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <tuple>
#include <unordered_map>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/progress.h"
#include "core/statistics.h"
#include "core/timer.h"
#include "mesh/validate.h"
#include "metrics/singular_values.h"
#include "metrics/vdb_export.h"

namespace vfsd {

void FieldDistortionSettings::validate() const {
  VFSD_CHECK(std::isfinite(voxel_size) && voxel_size >= 0.0,
             "FieldDistortionSettings: voxel_size must be >= 0 (0 = automatic), got ", voxel_size);
  VFSD_CHECK(std::isfinite(voxels_per_diagonal) && voxels_per_diagonal >= 4.0,
             "FieldDistortionSettings: voxels_per_diagonal must be >= 4, got ", voxels_per_diagonal);
  VFSD_CHECK(exterior_band >= 0 && exterior_band <= 2,
             "FieldDistortionSettings: exterior_band must be 0, 1 or 2, got ", exterior_band);
  VFSD_CHECK(max_voxels >= 1.0, "FieldDistortionSettings: max_voxels must be >= 1, got ", max_voxels);
  VFSD_CHECK(poisson_tolerance > 0.0 && poisson_tolerance < 1.0,
             "FieldDistortionSettings: poisson_tolerance must be in (0, 1), got ", poisson_tolerance);
  VFSD_CHECK(poisson_max_iterations >= 1, "FieldDistortionSettings: poisson_max_iterations must be >= 1, got ",
             poisson_max_iterations);
  VFSD_CHECK(min_boundary_fraction >= 1e-6 && min_boundary_fraction <= 0.5,
             "FieldDistortionSettings: min_boundary_fraction must be in [1e-6, 0.5], got ", min_boundary_fraction);
}

bool field_distortion_supported() { return true; }

double field_voxel_size(const Positions& rest, const FieldDistortionSettings& s) {
  return s.voxel_size > 0.0 ? s.voxel_size : bounding_box_diagonal(rest) / s.voxels_per_diagonal;
}

namespace {

using openvdb::Coord;

void init_openvdb() {
  static std::once_flag flag;
  std::call_once(flag, [] { openvdb::initialize(); });
}

/// Closest point on triangle (a,b,c) to p (Ericson, Real-Time Collision Detection §5.1.5), returned
/// as barycentric weights.
Eigen::Vector3d closest_barycentric(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return {1, 0, 0};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double v = d1 / (d1 - d3);
    return {1 - v, v, 0};
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double w = d2 / (d2 - d6);
    return {1 - w, 0, w};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - w, w};
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {1 - v - w, v, w};
}

std::vector<openvdb::Vec3s> world_points(const Positions& V, double scale) {
  std::vector<openvdb::Vec3s> p(static_cast<std::size_t>(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i)
    p[i] = openvdb::Vec3s(float(V(i, 0) * scale), float(V(i, 1) * scale), float(V(i, 2) * scale));
  return p;
}

std::vector<openvdb::Vec3I> triangles(const Faces& F) {
  std::vector<openvdb::Vec3I> t(static_cast<std::size_t>(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) t[f] = openvdb::Vec3I(F(f, 0), F(f, 1), F(f, 2));
  return t;
}

/// Writes `grids` (and the file metadata) to a temporary file next to `path`, then renames it over `path`.
void write_grids(const std::filesystem::path& path, const openvdb::GridPtrVec& grids,
                 const openvdb::MetaMap& metadata = {}) {
  const auto tmp = temporary_path_for(path);
  try {
    openvdb::io::File file(tmp.string());
    file.write(grids, metadata);
    file.close();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": cannot write VDB: ", e.what());
  }
  commit_temporary(tmp, path);
}

// ---------------------------------------------------------------------------------------------------------------
// Step 1: voxelise the rest shape.

/// A grid-line crossing counts within this fraction of h beyond either end of the segment: the SDF
/// sign that chose the segment is float, the intersection double, and they may disagree by rounding.
constexpr double kCrossingSlack = 1e-3;

/// A boundary point of the harmonic extension: where the grid line from a voxel centre to an axis
/// neighbour outside the rest surface crosses it, at `fraction`·h from the centre, with the exact
/// displacement there (barycentric interpolation of the vertex displacements on the crossed triangle).
struct Crossing {
  double fraction = 1.0;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< u at the (clamped) boundary point
  Eigen::Vector3d w = Eigen::Vector3d::Zero();  ///< u minus the affine fit there: the Poisson data
};

/// The least-squares affine fit u ≈ A·X + c of the vertex displacements. The harmonic extension is
/// linear in its data and reproduces affine maps, so it is solved for the remainder w = u − (A·X + c):
/// for an affine map w ≡ 0, whatever the solver tolerance and the boundary-point clamping.
struct AffineFit {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator()(const Eigen::Vector3d& X) const { return A * X + c; }
};

/// The sampled voxels and what the later steps compute on them.
struct Samples {
  double h = 0.0;
  openvdb::math::Transform::Ptr xf;
  openvdb::FloatGrid::Ptr sdf;     ///< interior-filled signed distance of the rest mesh
  std::vector<Coord> coord;        ///< sampled voxels
  std::vector<float> dist;         ///< their signed distance
  openvdb::Int32Tree::Ptr slots;   ///< ijk → position in `coord`, -1 elsewhere
  std::vector<Eigen::Vector3d> u;  ///< step 2: displacement φ(X) − X
  std::vector<unsigned char> failed;
  /// Harmonic only: 6 entries per sample (direction 2·axis + (step > 0)) into `crossings`, -1 for none.
  std::vector<int> crossing_of;
  std::vector<Crossing> crossings;
  AffineFit affine;  ///< harmonic only

  std::size_t size() const { return coord.size(); }
  Eigen::Vector3d centre(std::size_t i) const { return h * Eigen::Vector3d(coord[i].x(), coord[i].y(), coord[i].z()); }
};

/// Interior-filled SDF (exterior band band+2 voxels: the sampled region reaches band+1, the stencil
/// and the boundary points need no more) and the voxels with SDF < reach.
Samples voxelise(const Mesh& rest, double h, int band, float reach) {
  Samples s;
  s.h = h;
  s.xf = openvdb::math::Transform::createLinearTransform(h);
  const auto pts = world_points(rest.V, 1.0 / h);  // index space for the adapter
  const auto tris = triangles(rest.F);
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(pts, tris);
  s.sdf = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *s.xf, float(band + 2),
                                                            std::numeric_limits<float>::max());
  s.sdf->tree().voxelizeActiveTiles();
  for (auto it = s.sdf->tree().cbeginValueOn(); it; ++it) {
    if (*it < reach) {
      s.coord.push_back(it.getCoord());
      s.dist.push_back(*it);
    }
  }
  s.slots = std::make_shared<openvdb::Int32Tree>(-1);
  openvdb::tree::ValueAccessor<openvdb::Int32Tree> acc(*s.slots);
  for (std::size_t i = 0; i < s.size(); ++i) acc.setValue(s.coord[i], static_cast<openvdb::Int32>(i));
  s.u.assign(s.size(), Eigen::Vector3d::Zero());
  s.failed.assign(s.size(), 0);
  return s;
}

// ---------------------------------------------------------------------------------------------------------------
// Step 2a: the space map at every sampled voxel centre.

/// Per-voxel det F, ‖FᵀF − I‖_F and σmax/σmin; det NaN where F could not be evaluated.
struct VoxelFields {
  explicit VoxelFields(std::size_t n) : det(n, std::numeric_limits<double>::quiet_NaN()), iso(n, 0.0), conf(n, 0.0) {}
  void record(std::size_t i, const Eigen::Matrix3d& F) {
    det[i] = F.determinant();
    iso[i] = (F.transpose() * F - Eigen::Matrix3d::Identity()).norm();
    const Eigen::Vector3d s = singular_values(F);
    conf[i] = conformal_ratio(s(0), s(2));
  }
  bool evaluated(std::size_t i) const { return !std::isnan(det[i]); }
  std::vector<double> det, iso, conf;
};

/// Runs `map_one(i)` over the samples in parallel; a voxel whose map throws or is not finite is failed.
template <class MapOne>
void for_each_mapped(Samples& s, std::size_t grain, const MapOne& map_one) {
  const ProgressPhase phase("field samples", static_cast<std::int64_t>(s.size()));  // a terminal's line (core/progress.h)
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.size(), grain), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      try {
        if (!map_one(i)) s.failed[i] = 1;
      } catch (const std::exception&) {
        s.failed[i] = 1;
      }
    }
    progress_advance(static_cast<std::int64_t>(r.size()));
  });
}

/// φ at every sample (displacements); with the map's Jacobian also F on the evaluated voxels
/// (SDF ≤ eval_reach; no stencil, so no extra sampled shell is needed there).
void sample_space_map(const SpaceMap& map, float eval_reach, Samples& s, VoxelFields& fields) {
  if (map.with_jacobian) {
    for_each_mapped(s, 16, [&](std::size_t i) {
      if (s.dist[i] > eval_reach) return true;
      const Eigen::Vector3d X = s.centre(i);
      Eigen::Matrix3d F;
      const Eigen::Vector3d Y = map.with_jacobian(X, F);
      if (!Y.allFinite() || !F.allFinite()) return false;
      s.u[i] = Y - X;
      fields.record(i, F);
      return true;
    });
    return;
  }
  for_each_mapped(s, 64, [&](std::size_t i) {
    const Eigen::Vector3d X = s.centre(i);
    const Eigen::Vector3d Y = map(X);
    if (!Y.allFinite()) return false;
    s.u[i] = Y - X;
    return true;
  });
}

// ---------------------------------------------------------------------------------------------------------------
// Step 2b: the harmonic extension (boundary points on the surface, Poisson solve inside).

AffineFit fit_affine(const Positions& rest, const Positions& deformed) {
  const Eigen::RowVector3d centre = rest.colwise().mean();
  Eigen::MatrixXd M(rest.rows(), 4);
  M.leftCols(3) = rest.rowwise() - centre;  // centred: a well-conditioned least-squares problem
  M.col(3).setOnes();
  const Eigen::MatrixXd B = M.colPivHouseholderQr().solve(Eigen::MatrixXd(deformed - rest));  // 4×3
  AffineFit fit;
  fit.A = B.topRows(3).transpose();
  fit.c = B.row(3).transpose() - fit.A * centre.transpose();
  return fit;
}

/// Rest triangles binned by the voxel cells their bounding boxes touch: the grid line between two
/// neighbouring voxel centres lies in those two cells, so their bins hold every triangle it can cross.
class TriangleBins {
 public:
  TriangleBins(const Mesh& rest, double h) {
    const double eps = 1e-9;  // a triangle on a cell face belongs to both cells
    for (Eigen::Index f = 0; f < rest.F.rows(); ++f) {
      Eigen::Vector3d lo = rest.V.row(rest.F(f, 0)), hi = lo;
      for (int k = 1; k < 3; ++k) {
        lo = lo.cwiseMin(rest.V.row(rest.F(f, k)).transpose());
        hi = hi.cwiseMax(rest.V.row(rest.F(f, k)).transpose());
      }
      const auto cell = [&](double x, double shift) { return static_cast<int>(std::floor(x / h + 0.5 + shift)); };
      for (int i = cell(lo.x(), -eps); i <= cell(hi.x(), eps); ++i)
        for (int j = cell(lo.y(), -eps); j <= cell(hi.y(), eps); ++j)
          for (int k = cell(lo.z(), -eps); k <= cell(hi.z(), eps); ++k) bins_[key(Coord(i, j, k))].push_back(int(f));
    }
  }
  const std::vector<int>* find(const Coord& c) const {
    const auto it = bins_.find(key(c));
    return it == bins_.end() ? nullptr : &it->second;
  }

 private:
  static std::uint64_t key(const Coord& c) {
    const auto part = [](int v) { return static_cast<std::uint64_t>(static_cast<std::uint32_t>(v) & 0x1FFFFFu); };
    return part(c.x()) | part(c.y()) << 21 | part(c.z()) << 42;
  }
  std::unordered_map<std::uint64_t, std::vector<int>> bins_;
};

/// Where the segment X + t·d (t ∈ [−slack, 1 + slack]) crosses triangle (a, b, c) (Möller–Trumbore):
/// t and the barycentric weights, or nothing.
bool segment_hit(const Eigen::Vector3d& X, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
                 const Eigen::Vector3d& b, const Eigen::Vector3d& c, double slack, double& t, Eigen::Vector3d& w) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) <= 1e-14 * e1.norm() * e2.norm() * d.norm()) return false;  // parallel to the line
  const Eigen::Vector3d s = X - a, q = s.cross(e1);
  const double v = s.dot(p) / det, w2 = d.dot(q) / det;
  const double tol = 1e-10;  // hits on shared edges count for both triangles (same t)
  if (v < -tol || w2 < -tol || v + w2 > 1.0 + tol) return false;
  t = e2.dot(q) / det;
  if (t < -slack || t > 1.0 + slack) return false;
  w = {1.0 - v - w2, v, w2};
  return true;
}

/// The boundary point on the grid line from sample i towards its outside neighbour `nb`.
/// Exact: the first crossing of the segment with a rest triangle, its displacement interpolated on
/// that triangle. Fallback when none is found (the SDF sign and the triangles disagree within float
/// rounding): the SDF's linear zero on the segment, displacement of the closest point on the candidate
/// triangles. nullopt when no triangle is near (cannot happen for a closed mesh).
std::optional<Crossing> find_crossing(const Mesh& rest, const Positions& deformed, const TriangleBins& bins,
                                      const Samples& s, std::size_t i, const Coord& nb, float nb_dist,
                                      double min_fraction, bool& approximate) {
  const Eigen::Vector3d X = s.centre(i);
  const Eigen::Vector3d d = s.h * Eigen::Vector3d(nb.x() - s.coord[i].x(), nb.y() - s.coord[i].y(),
                                                  nb.z() - s.coord[i].z());
  std::vector<int> candidates;
  for (const Coord& c : {s.coord[i], nb})
    if (const auto* b = bins.find(c)) candidates.insert(candidates.end(), b->begin(), b->end());
  if (candidates.empty()) return std::nullopt;
  const auto corner = [&](const Positions& P, int f, int k) -> Eigen::Vector3d { return P.row(rest.F(f, k)); };
  const auto displacement = [&](int f, const Eigen::Vector3d& w) {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) u += w(k) * (corner(deformed, f, k) - corner(rest.V, f, k));
    return u;
  };
  double best_t = std::numeric_limits<double>::infinity();
  Crossing out;
  for (int f : candidates) {
    double t;
    Eigen::Vector3d w;
    if (segment_hit(X, d, corner(rest.V, f, 0), corner(rest.V, f, 1), corner(rest.V, f, 2), kCrossingSlack, t, w) &&
        t < best_t) {
      best_t = t;
      out.u = displacement(f, w);
    }
  }
  approximate = !std::isfinite(best_t);
  if (approximate) {
    const double di = s.dist[i];
    best_t = di / (di - double(nb_dist));
    const Eigen::Vector3d C = X + best_t * d;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (int f : candidates) {
      const Eigen::Vector3d a = corner(rest.V, f, 0), b = corner(rest.V, f, 1), c = corner(rest.V, f, 2);
      const Eigen::Vector3d w = closest_barycentric(C, a, b, c);
      const double d2 = (w(0) * a + w(1) * b + w(2) * c - C).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        out.u = displacement(f, w);
      }
    }
  }
  // A crossing at (or, within rounding, behind) the centre would make the stencil weight 1/fraction
  // unbounded: clamp, moving the value with the affine fit (exact for affine maps; otherwise an
  // O(min_fraction·h·|∇w|) shift).
  out.fraction = std::clamp(best_t, min_fraction, 1.0);
  out.u += s.affine.A * ((out.fraction - best_t) * d);
  out.w = out.u - s.affine(X + out.fraction * d);
  return out;
}

/// Boundary points for every sample next to the surface (an axis neighbour with SDF ≥ 0). Returns
/// how many were approximate (see find_crossing); a sample with an unresolvable neighbour is failed.
long long find_boundary_points(const Mesh& rest, const Positions& deformed, double min_fraction, Samples& s) {
  s.affine = fit_affine(rest.V, deformed);
  std::vector<std::pair<std::size_t, int>> pairs;  // (sample, direction)
  {
    openvdb::tree::ValueAccessor<const openvdb::Int32Tree> acc(*s.slots);
    for (std::size_t i = 0; i < s.size(); ++i)
      for (int dir = 0; dir < 6; ++dir) {
        Coord nb = s.coord[i];
        nb[dir / 2] += dir % 2 ? 1 : -1;
        if (acc.getValue(nb) < 0) pairs.emplace_back(i, dir);
      }
  }
  const TriangleBins bins(rest, s.h);
  s.crossing_of.assign(6 * s.size(), -1);
  s.crossings.assign(pairs.size(), Crossing{});
  std::vector<unsigned char> approximate(pairs.size(), 0), missing(pairs.size(), 0);
  const tbb::blocked_range<std::size_t> all_pairs(0, pairs.size(), 64);
  tbb::parallel_for(all_pairs, [&](const tbb::blocked_range<std::size_t>& r) {
    openvdb::FloatGrid::ConstAccessor sdf = s.sdf->getConstAccessor();
    for (std::size_t p = r.begin(); p != r.end(); ++p) {
      const auto [i, dir] = pairs[p];
      Coord nb = s.coord[i];
      nb[dir / 2] += dir % 2 ? 1 : -1;
      bool approx = false;
      const auto c = find_crossing(rest, deformed, bins, s, i, nb, sdf.getValue(nb), min_fraction, approx);
      approximate[p] = approx;
      missing[p] = !c;
      if (c) s.crossings[p] = *c;
    }
  });
  long long approximate_count = 0;
  for (std::size_t p = 0; p < pairs.size(); ++p) {
    const auto [i, dir] = pairs[p];
    s.crossing_of[6 * i + dir] = static_cast<int>(p);
    approximate_count += approximate[p];
    if (missing[p]) s.failed[i] = 1;
  }
  return approximate_count;
}

/// Dirichlet data at the boundary points, second order and symmetric (Gibou, Fedkiw, Cheng, Kang
/// 2002): the outside neighbour's value is extrapolated linearly from u_i and the boundary value g at
/// fraction θ, u_ghost = (g + (θ − 1)·u_i)/θ, so the 7-point row gets (g − u_i)/θ for that neighbour.
/// Exact for affine u; only the diagonal changes, so the matrix stays symmetric (PCG applies).
struct BoundaryPointCondition {
  const Samples* s;
  int component;
  void operator()(const Coord& ijk, const Coord& nb, double& source, double& diagonal) const {
    const int i = s->slots->getValue(ijk);
    int dir = 0;
    for (int k = 0; k < 3; ++k)
      if (nb[k] != ijk[k]) dir = 2 * k + (nb[k] > ijk[k]);
    const int c = i < 0 ? -1 : s->crossing_of[6 * static_cast<std::size_t>(i) + dir];
    if (c < 0) return;  // unresolved boundary point (sample failed): zero flux, the value is not used
    const Crossing& x = s->crossings[c];
    source -= x.w(component) / x.fraction;
    diagonal -= 1.0 / x.fraction;
  }
};

/// Δw = 0 inside with the boundary points as Dirichlet data, one solve per component (OpenVDB's PCG
/// with incomplete Cholesky), then u = affine fit + w. The 7-point stencil is OpenVDB's "staggered"
/// Laplacian; its default collocated one spans two voxels (u_{i±2}) and would reach past the boundary
/// points.
void solve_harmonic(const FieldDistortionSettings& settings, Samples& s, FieldDistortion& out) {
  openvdb::DoubleTree source(0.0);
  {
    openvdb::tree::ValueAccessor<openvdb::DoubleTree> acc(source);
    for (const Coord& c : s.coord) acc.setValue(c, 0.0);
  }
  const ProgressPhase phase("harmonic extension", 3);  // one Poisson solve per coordinate (core/progress.h)
  for (int k = 0; k < 3; ++k) {
    openvdb::math::pcg::State state = openvdb::math::pcg::terminationDefaults<double>();
    state.iterations = settings.poisson_max_iterations;
    state.relativeError = settings.poisson_tolerance;
    state.absoluteError = 0.0;
    openvdb::util::NullInterrupter interrupter;
    const auto sol = openvdb::tools::poisson::solveWithBoundaryConditions(
        source, BoundaryPointCondition{&s, k}, state, interrupter, /*staggered=*/true);
    out.poisson_iterations = std::max(out.poisson_iterations, state.iterations);
    out.poisson_residual = std::max(out.poisson_residual, state.relativeError);
    openvdb::tree::ValueAccessor<const openvdb::DoubleTree> acc(*sol);
    for (std::size_t i = 0; i < s.size(); ++i) s.u[i](k) = acc.getValue(s.coord[i]);
    progress_advance(1);
  }
  for (std::size_t i = 0; i < s.size(); ++i) s.u[i] += s.affine(s.centre(i));
}

// ---------------------------------------------------------------------------------------------------------------
// Step 3: F = I + ∇u on the evaluated voxels.

/// A point of a derivative stencil on one grid line: its offset from the voxel centre and u there.
struct LinePoint {
  double x;
  Eigen::Vector3d u;
};

/// d/dx at 0 of the quadratic through three points (Lagrange): second order, exact for quadratics.
Eigen::Vector3d derivative_at_zero(const LinePoint& p0, const LinePoint& p1, const LinePoint& p2) {
  const auto weight = [](double xj, double xa, double xb) { return -(xa + xb) / ((xj - xa) * (xj - xb)); };
  return weight(p0.x, p1.x, p2.x) * p0.u + weight(p1.x, p0.x, p2.x) * p1.u + weight(p2.x, p0.x, p1.x) * p2.u;
}

/// The points of sample i's grid line along axis k on one side (step ±1): up to two sampled
/// neighbours, or the boundary point. Returns how many (0: neither a neighbour nor a boundary point).
int line_points(const Samples& s, openvdb::tree::ValueAccessor<const openvdb::Int32Tree>& acc, std::size_t i, int k,
                int step, LinePoint out[2], bool& boundary) {
  boundary = false;
  int n = 0;
  for (int m = 1; m <= 2; ++m) {
    Coord nb = s.coord[i];
    nb[k] += step * m;
    const int j = acc.getValue(nb);
    if (j < 0 || s.failed[j]) break;
    out[n++] = {step * m * s.h, s.u[j]};
  }
  if (n > 0) return n;
  const int c = s.crossing_of.empty() ? -1 : s.crossing_of[6 * i + 2 * k + (step > 0)];
  if (c < 0) return 0;
  boundary = true;
  out[0] = {step * s.crossings[c].fraction * s.h, s.crossings[c].u};
  return 1;
}

/// ∂u/∂x_k at sample i: the quadratic through the nearest point on each side (a sampled neighbour or a
/// boundary point) and the centre; central differences between two neighbours. A boundary point
/// closer than h/2 is used with the two neighbours on the other side instead of the centre: through
/// the centre its weight would be ~1/θ and amplify the error of u_i.
bool axis_derivative(const Samples& s, openvdb::tree::ValueAccessor<const openvdb::Int32Tree>& acc, std::size_t i,
                     int k, Eigen::Vector3d& out) {
  LinePoint lo[2], hi[2];
  bool lo_boundary, hi_boundary;
  const int nlo = line_points(s, acc, i, k, -1, lo, lo_boundary), nhi = line_points(s, acc, i, k, 1, hi, hi_boundary);
  if (nlo == 0 || nhi == 0) return false;
  const double near = 0.5 * s.h;
  if (hi_boundary && hi[0].x < near && nlo == 2) {
    out = derivative_at_zero(lo[1], lo[0], hi[0]);
  } else if (lo_boundary && -lo[0].x < near && nhi == 2) {
    out = derivative_at_zero(lo[0], hi[0], hi[1]);
  } else {
    out = derivative_at_zero(lo[0], {0.0, s.u[i]}, hi[0]);
  }
  return true;
}

/// F on the samples with SDF ≤ eval_reach whose stencil is complete.
void differentiate(const Samples& s, float eval_reach, VoxelFields& fields) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, s.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
    openvdb::tree::ValueAccessor<const openvdb::Int32Tree> acc(*s.slots);
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (s.dist[i] > eval_reach || s.failed[i]) continue;
      Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) {
        Eigen::Vector3d col = Eigen::Vector3d::Zero();
        ok = axis_derivative(s, acc, i, k, col);
        F.col(k) += col;
      }
      if (ok) fields.record(i, F);
    }
  });
}

// ---------------------------------------------------------------------------------------------------------------
// Step 4: statistics; step 5: VDB output.

/// Statistics over the evaluated samples that `in_region` selects; nullopt when there are none.
template <class InRegion>
std::optional<FieldVoxelStats> statistics(const VoxelFields& f, const InRegion& in_region) {
  FieldVoxelStats st;
  st.det_min = std::numeric_limits<double>::infinity();
  st.det_max = -st.det_min;
  double err = 0.0, isum = 0.0, csum = 0.0;
  long long nonpos = 0;
  std::vector<double> conf;
  for (std::size_t i = 0; i < f.det.size(); ++i) {
    if (!f.evaluated(i) || !in_region(i)) continue;
    ++st.voxels;
    st.det_min = std::min(st.det_min, f.det[i]);
    st.det_max = std::max(st.det_max, f.det[i]);
    err += std::abs(f.det[i] - 1.0);
    nonpos += f.det[i] <= 0.0;
    isum += f.iso[i];
    csum += f.conf[i];
    st.conformal_max = std::max(st.conformal_max, f.conf[i]);
    conf.push_back(f.conf[i]);
  }
  const auto p95 = percentile(std::move(conf), 0.95);
  if (st.voxels == 0 || !p95) return std::nullopt;
  const double n = static_cast<double>(st.voxels);
  st.det_abs_err_mean = err / n;
  st.det_nonpositive_fraction = static_cast<double>(nonpos) / n;
  st.isometric_mean = isum / n;
  st.conformal_mean = csum / n;
  st.conformal_p95 = *p95;
  return st;
}

/// det_F.vdb, conformal.vdb and isometric.vdb (FloatGrids on the evaluated voxels) into `dir`.
std::vector<std::filesystem::path> write_vdbs(const std::filesystem::path& dir, const Samples& s,
                                              const VoxelFields& f) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) VFSD_THROW(IoError, dir.string(), ": cannot create folder: ", ec.message());
  const std::tuple<const char*, const std::vector<double>*, float> grids[] = {
      {"det_F", &f.det, 1.0f}, {"conformal", &f.conf, 1.0f}, {"isometric", &f.iso, 0.0f}};
  std::vector<std::filesystem::path> files;
  for (const auto& [name, values, background] : grids) {
    auto g = openvdb::FloatGrid::create(background);
    g->setTransform(s.xf->copy());
    g->setName(name);
    g->setGridClass(openvdb::GRID_FOG_VOLUME);
    openvdb::FloatGrid::Accessor acc = g->getAccessor();
    for (std::size_t i = 0; i < s.size(); ++i)
      if (f.evaluated(i)) acc.setValue(s.coord[i], float((*values)[i]));
    files.push_back(dir / (std::string(name) + ".vdb"));
    write_grids(files.back(), {g});
  }
  return files;
}

/// Null reason when the bounding box holds more voxels than allowed; empty otherwise.
std::string voxel_budget_problem(const Positions& rest, double h, int band, double max_voxels) {
  const Eigen::Vector3d ext = rest.colwise().maxCoeff() - rest.colwise().minCoeff();
  double cells = 1.0;
  for (int k = 0; k < 3; ++k) cells *= ext(k) / h + 2.0 * (band + 3);
  if (cells <= max_voxels) return {};
  return detail::concat("voxel size ", h, " gives ~", cells, " voxels in the bounding box, above max_voxels ",
                        max_voxels, " (use a larger --voxel-size)");
}

/// h for the export: the settings' voxel size or the rest diagonal / voxels_per_diagonal.
double export_voxel_size(const Positions& rest, const VdbExportSettings& s) {
  return s.voxel_size > 0.0 ? s.voxel_size : bounding_box_diagonal(rest) / s.voxels_per_diagonal;
}

/// The voxel-index box of the velocity grids: voxel centres i·h covering `box`, widened by `pad`.
openvdb::CoordBBox velocity_index_box(const Eigen::AlignedBox3d& box, double h, int pad) {
  Coord lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[k] = static_cast<openvdb::Int32>(std::floor(box.min()(k) / h)) - pad;
    hi[k] = static_cast<openvdb::Int32>(std::ceil(box.max()(k) / h)) + pad;
  }
  return openvdb::CoordBBox(lo, hi);
}

/// v(·, t) on every voxel of `ibox` (dense, x fastest), in parallel. \throw SolverFailure at a
/// non-finite value, naming the point.
std::vector<openvdb::Vec3s> sample_velocity(const VdbExportInput& in, const openvdb::CoordBBox& ibox, double h,
                                            double t) {
  const openvdb::Coord dim = ibox.dim();
  const std::size_t nx = dim.x(), ny = dim.y(), n = ibox.volume();
  std::vector<openvdb::Vec3s> out(n);
  std::vector<unsigned char> bad(n, 0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 512), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t q = r.begin(); q != r.end(); ++q) {
      const Coord c = ibox.min() + Coord(int(q % nx), int(q / nx % ny), int(q / (nx * ny)));
      const Eigen::Vector3d v = in.velocity(h * Eigen::Vector3d(c.x(), c.y(), c.z()), t);
      bad[q] = !v.allFinite();
      out[q] = openvdb::Vec3s(float(v.x()), float(v.y()), float(v.z()));
    }
  });
  const auto first_bad = std::find(bad.begin(), bad.end(), 1);
  if (first_bad != bad.end()) {
    const std::size_t q = static_cast<std::size_t>(first_bad - bad.begin());
    const Coord c = ibox.min() + Coord(int(q % nx), int(q / nx % ny), int(q / (nx * ny)));
    VFSD_THROW(SolverFailure, "velocity at t = ", t, " is not finite at (", c.x() * h, ", ", c.y() * h, ", ",
               c.z() * h, ")");
  }
  return out;
}

}  // namespace

bool vdb_export_supported() { return true; }

VdbExport write_shape_vdb(const std::filesystem::path& path, const VdbExportInput& in,
                          const VdbExportSettings& settings) {
  settings.validate();
  VFSD_CHECK(in.rest && in.deformed && in.faces, "write_shape_vdb: rest, deformed and faces are required");
  VFSD_CHECK(in.deformed->rows() == in.rest->rows(), "write_shape_vdb: ", in.deformed->rows(),
             " deformed positions for ", in.rest->rows(), " rest vertices");
  {
    const Mesh deformed{*in.deformed, *in.faces};
    validate_mesh(deformed, path.string() + ": deformed mesh");
    const MeshReport report = analyze_mesh(deformed);
    VFSD_CHECK(report.closed(), path.string(), ": the deformed mesh is not closed (", report.boundary_edges,
               " boundary and ", report.non_manifold_edges, " non-manifold edges): its level set has no inside");
  }
  VdbExport out;
  out.file = path;
  const double h = export_voxel_size(*in.rest, settings);
  VFSD_CHECK(std::isfinite(h) && h > 0.0, path.string(), ": voxel size ", h,
             " (the rest mesh has a zero-size bounding box?)");
  out.voxel_size = h;
  // The level set is sparse, but its bounding box bounds the worst case: refuse what no machine holds.
  {
    const Eigen::Vector3d ext = in.deformed->colwise().maxCoeff() - in.deformed->colwise().minCoeff();
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) cells *= ext(k) / h + 2.0 * (settings.half_width + 1.0);
    VFSD_CHECK(cells <= settings.max_voxels, path.string(), ": voxel size ", h, " gives ~", cells,
               " voxels in the deformed bounding box, above max_voxels ", settings.max_voxels,
               " (use a larger voxel size)");
  }
  init_openvdb();
  const auto xf = openvdb::math::Transform::createLinearTransform(h);
  Stopwatch clock;
  openvdb::FloatGrid::Ptr surface = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(
      *xf, world_points(*in.deformed, 1.0), triangles(*in.faces), float(settings.half_width));
  surface->setName("surface");
  surface->setGridClass(openvdb::GRID_LEVEL_SET);
  out.level_set_voxels = static_cast<long long>(surface->activeVoxelCount());
  out.level_set_ms = clock.elapsed_ms();
  openvdb::GridPtrVec grids{surface};
  out.grids.push_back("surface");

  out.velocity_unavailable = in.velocity ? "" : in.velocity_unavailable.empty() ? "no velocity field given"
                                                                               : in.velocity_unavailable;
  if (in.velocity) {
    VFSD_CHECK(!in.velocity_box.isEmpty() && in.velocity_box.min().allFinite() && in.velocity_box.max().allFinite(),
               path.string(), ": the velocity box is empty or not finite");
    const openvdb::CoordBBox ibox = velocity_index_box(in.velocity_box, h, settings.velocity_padding);
    const double count = double(ibox.dim().x()) * ibox.dim().y() * ibox.dim().z();
    VFSD_CHECK(count <= settings.max_voxels, path.string(), ": voxel size ", h, " gives ", count,
               " velocity voxels, above max_voxels ", settings.max_voxels, " (use a larger voxel size)");
    clock.restart();
    for (const double t : {0.0, 1.0}) {
      const std::vector<openvdb::Vec3s> values = sample_velocity(in, ibox, h, t);
      auto grid = openvdb::Vec3SGrid::create(openvdb::Vec3s(0.0f));
      grid->setTransform(xf->copy());
      grid->setName(t == 0.0 ? "velocity_t0" : "velocity_t1");
      grid->setGridClass(openvdb::GRID_UNKNOWN);  // values at voxel centres (not staggered)
      grid->setVectorType(openvdb::VEC_CONTRAVARIANT_RELATIVE);
      grid->setIsInWorldSpace(true);
      grid->insertMeta("vfsd_time", openvdb::FloatMetadata(float(t)));
      openvdb::Vec3SGrid::Accessor acc = grid->getAccessor();
      std::size_t q = 0;
      for (int k = ibox.min().z(); k <= ibox.max().z(); ++k)
        for (int j = ibox.min().y(); j <= ibox.max().y(); ++j)
          for (int i = ibox.min().x(); i <= ibox.max().x(); ++i) acc.setValueOn(Coord(i, j, k), values[q++]);
      out.grids.push_back(grid->getName());
      grids.push_back(grid);
    }
    out.velocity_voxels = static_cast<long long>(count);
    out.velocity_ms = clock.elapsed_ms();
  }

  openvdb::MetaMap meta;
  for (const auto& [key, value] : in.metadata) meta.insertMeta(key, openvdb::StringMetadata(value));
  meta.insertMeta("vfsd_voxel_size", openvdb::DoubleMetadata(h));
  meta.insertMeta("vfsd_velocity", openvdb::StringMetadata(out.velocity_unavailable.empty()
                                                               ? "velocity_t0, velocity_t1"
                                                               : "unavailable: " + out.velocity_unavailable));
  clock.restart();
  write_grids(path, grids, meta);
  out.write_ms = clock.elapsed_ms();
  return out;
}

std::optional<double> levelset_volume(const Positions& V, const Faces& F, double h) {
  VFSD_CHECK(h > 0.0 && std::isfinite(h), "levelset_volume: voxel size must be > 0, got ", h);
  init_openvdb();
  auto xf = openvdb::math::Transform::createLinearTransform(h);
  auto grid = openvdb::tools::meshToLevelSet<openvdb::FloatGrid>(*xf, world_points(V, 1.0), triangles(F), 3.0f);
  if (grid->tree().activeVoxelCount() == 0) return std::nullopt;
  return openvdb::tools::levelSetVolume(*grid);
}

FieldDistortion evaluate_field_distortion(const Mesh& rest, const Positions& deformed, const SpaceMap* space_map,
                                          const FieldDistortionSettings& settings) {
  settings.validate();
  VFSD_CHECK(deformed.rows() == rest.V.rows(), "evaluate_field_distortion: ", deformed.rows(),
             " deformed positions for ", rest.V.rows(), " rest vertices");
  init_openvdb();
  FieldDistortion out;
  out.extension = space_map ? "space_map" : "harmonic";
  out.gradient = space_map && space_map->with_jacobian ? "variational"
                 : space_map                            ? "central_differences"
                                                        : "boundary_points";
  const double h = field_voxel_size(rest.V, settings);
  out.voxel_size = h;
  if (!(h > 0.0)) {
    out.null_reason = "the rest mesh has a zero-size bounding box";
    return out;
  }
  const int band = settings.exterior_band;
  out.null_reason = voxel_budget_problem(rest.V, h, band, settings.max_voxels);
  if (!out.null_reason.empty()) return out;
  if (settings.levelset_volumes) {
    out.levelset_volume_rest = levelset_volume(rest.V, rest.F, h);
    out.levelset_volume_deformed = levelset_volume(deformed, rest.F, h);
  }

  // The space map is sampled one voxel beyond the evaluated band (the central-difference stencil);
  // the harmonic extension lives inside the rest surface only.
  const float eval_reach = space_map ? float(band * h) : 0.0f;
  const float reach = space_map ? std::nextafter(float((band + 1) * h), std::numeric_limits<float>::max()) : 0.0f;
  Samples s = voxelise(rest, h, band, reach);
  if (s.size() == 0) {
    out.null_reason = detail::concat("no voxel inside the rest mesh at voxel size ", h);
    return out;
  }
  VoxelFields fields(s.size());
  if (space_map) {
    sample_space_map(*space_map, eval_reach, s, fields);
  } else {
    out.boundary_points_approximate = find_boundary_points(rest, deformed, settings.min_boundary_fraction, s);
    out.boundary_points = static_cast<long long>(s.crossings.size());
    solve_harmonic(settings, s, out);
  }
  if (!(space_map && space_map->with_jacobian)) differentiate(s, eval_reach, fields);
  out.failed_voxels = std::count(s.failed.begin(), s.failed.end(), 1);

  const auto all = statistics(fields, [](std::size_t) { return true; });
  if (!all) {
    out.null_reason = detail::concat("no voxel with a complete stencil at voxel size ", h, " (", out.failed_voxels,
                                     " voxels could not be mapped)");
    return out;
  }
  const float band_edge = float(-h);
  out.interior = statistics(fields, [&](std::size_t i) { return s.dist[i] <= band_edge; });
  out.band = statistics(fields, [&](std::size_t i) { return s.dist[i] > band_edge; });
  out.available = true;
  out.voxels = all->voxels;
  out.det_min = all->det_min;
  out.det_max = all->det_max;
  out.det_abs_err_mean = all->det_abs_err_mean;
  out.det_nonpositive_fraction = all->det_nonpositive_fraction;
  out.isometric_mean = all->isometric_mean;
  out.conformal_mean = all->conformal_mean;
  out.conformal_p95 = all->conformal_p95;
  if (!settings.vdb_dir.empty()) out.vdb_files = write_vdbs(settings.vdb_dir, s, fields);
  return out;
}

}  // namespace vfsd
