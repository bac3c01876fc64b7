// The only OpenVDB translation unit of the testbed (DESIGN.md: heavy headers stay inside few TUs).
#include "metrics/field_distortion.h"

#include <openvdb/openvdb.h>
#include <openvdb/io/File.h>
#include <openvdb/tools/LevelSetMeasure.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/PoissonSolver.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace vfsd {

void FieldDistortionSettings::validate() const {
  VFSD_CHECK(std::isfinite(voxel_size) && voxel_size >= 0.0,
             "FieldDistortionSettings: voxel_size must be >= 0 (0 = automatic), got ", voxel_size);
  VFSD_CHECK(std::isfinite(voxels_per_diagonal) && voxels_per_diagonal >= 4.0,
             "FieldDistortionSettings: voxels_per_diagonal must be >= 4, got ", voxels_per_diagonal);
  VFSD_CHECK(exterior_band >= 0 && exterior_band <= 2, "FieldDistortionSettings: exterior_band must be 0, 1 or 2, got ",
             exterior_band);
  VFSD_CHECK(max_voxels >= 1.0, "FieldDistortionSettings: max_voxels must be >= 1, got ", max_voxels);
  VFSD_CHECK(poisson_tolerance > 0.0 && poisson_tolerance < 1.0,
             "FieldDistortionSettings: poisson_tolerance must be in (0, 1), got ", poisson_tolerance);
  VFSD_CHECK(poisson_max_iterations >= 1, "FieldDistortionSettings: poisson_max_iterations must be >= 1, got ",
             poisson_max_iterations);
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

/// Orthonormal frame (edge, in-plane normal, normal) of a triangle; identity for a degenerate one.
Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e = b - a, n = e.cross(c - a);
  if (e.norm() == 0.0 || n.norm() == 0.0) return Eigen::Matrix3d::Identity();
  Eigen::Matrix3d M;
  M.col(0) = e.normalized();
  M.col(2) = n.normalized();
  M.col(1) = M.col(2).cross(M.col(0));
  return M;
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

/// Dirichlet boundary for the harmonic extension: exterior neighbours of the unknowns carry known u_k.
struct DirichletFromSlots {
  const openvdb::Int32Tree* slots;
  const std::vector<double>* values;       // u_k per domain slot
  const std::vector<unsigned char>* known; // 1 for Dirichlet slots
  void operator()(const Coord&, const Coord& nb, double& source, double& diagonal) const {
    const int j = slots->getValue(nb);
    if (j >= 0 && (*known)[j]) {
      source -= (*values)[j];
      diagonal -= 1.0;
    }
    // Otherwise the neighbour is outside the sampled region: zero-flux (Neumann), nothing to add.
  }
};

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(std::floor(q * (v.size() - 1) + 0.5)));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

void write_grid(const std::filesystem::path& path, openvdb::GridBase::Ptr grid) {
  const auto tmp = temporary_path_for(path);
  try {
    openvdb::io::File file(tmp.string());
    openvdb::GridPtrVec grids{grid};
    file.write(grids);
    file.close();
  } catch (const std::exception& e) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    VFSD_THROW(IoError, path.string(), ": cannot write VDB: ", e.what());
  }
  commit_temporary(tmp, path);
}

}  // namespace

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
  const bool variational = space_map && space_map->with_jacobian;
  out.gradient = variational ? "variational" : "central_differences";
  const double h = field_voxel_size(rest.V, settings);
  out.voxel_size = h;
  if (!(h > 0.0)) {
    out.null_reason = "the rest mesh has a zero-size bounding box";
    return out;
  }
  const int band = settings.exterior_band;
  {
    const Eigen::Vector3d ext = rest.V.colwise().maxCoeff() - rest.V.colwise().minCoeff();
    double cells = 1.0;
    for (int k = 0; k < 3; ++k) cells *= ext(k) / h + 2.0 * (band + 3);
    if (cells > settings.max_voxels) {
      out.null_reason = detail::concat("voxel size ", h, " gives ~", cells, " voxels in the bounding box, above max_voxels ",
                                       settings.max_voxels, " (use a larger --voxel-size)");
      return out;
    }
  }

  if (settings.levelset_volumes) {
    out.levelset_volume_rest = levelset_volume(rest.V, rest.F, h);
    out.levelset_volume_deformed = levelset_volume(deformed, rest.F, h);
  }

  // Interior-filled SDF of the rest mesh with the closest-triangle index, exterior band band+2 voxels
  // (the sampled region reaches band+1, the stencil needs no more).
  auto xf = openvdb::math::Transform::createLinearTransform(h);
  const auto pts = world_points(rest.V, 1.0 / h);  // index space for the adapter
  const auto tris = triangles(rest.F);
  openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(pts, tris);
  auto index_grid = openvdb::Int32Grid::create(std::numeric_limits<openvdb::Int32>::max());
  index_grid->setTransform(xf->copy());
  auto sdf = openvdb::tools::meshToVolume<openvdb::FloatGrid>(adapter, *xf, float(band + 2),
                                                               std::numeric_limits<float>::max(), 0, index_grid.get());
  sdf->tree().voxelizeActiveTiles();

  // Sampled domain: active voxels with sdf ≤ (band+1)·h; slot grid maps ijk → domain index.
  std::vector<Coord> dom;
  std::vector<float> dom_sdf;
  const float reach = float((band + 1) * h);
  for (auto it = sdf->tree().cbeginValueOn(); it; ++it) {
    if (*it <= reach) {
      dom.push_back(it.getCoord());
      dom_sdf.push_back(*it);
    }
  }
  const std::size_t n = dom.size();
  if (n == 0) {
    out.null_reason = detail::concat("no voxel inside the rest mesh at voxel size ", h);
    return out;
  }
  openvdb::Int32Tree slots(-1);
  {
    openvdb::tree::ValueAccessor<openvdb::Int32Tree> acc(slots);
    for (std::size_t i = 0; i < n; ++i) acc.setValue(dom[i], static_cast<openvdb::Int32>(i));
  }

  std::vector<Eigen::Vector3d> U(n, Eigen::Vector3d::Zero());
  std::vector<unsigned char> failed(n, 0);
  const float eval_reach = float(band * h);
  std::vector<double> det(n, std::numeric_limits<double>::quiet_NaN()), iso(n, 0.0), conf(n, 0.0);
  const auto record = [&](std::size_t i, const Eigen::Matrix3d& F) {
    det[i] = F.determinant();
    iso[i] = (F.transpose() * F - Eigen::Matrix3d::Identity()).norm();
    const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
    conf[i] = s(2) > 1e-12 * s(0) ? std::min(1e12, s(0) / s(2)) : 1e12;
  };
  if (variational) {
    // F straight from the map, on the evaluated voxels only (no stencil, so no extra sampled shell).
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (dom_sdf[i] > eval_reach) continue;
        const Eigen::Vector3d X(dom[i].x() * h, dom[i].y() * h, dom[i].z() * h);
        try {
          Eigen::Matrix3d F;
          const Eigen::Vector3d Y = space_map->with_jacobian(X, F);
          if (Y.allFinite() && F.allFinite()) {
            U[i] = Y - X;
            record(i, F);
          } else {
            failed[i] = 1;
          }
        } catch (const std::exception&) {
          failed[i] = 1;
        }
      }
    });
  } else if (space_map) {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 64), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        const Eigen::Vector3d X(dom[i].x() * h, dom[i].y() * h, dom[i].z() * h);
        try {
          const Eigen::Vector3d Y = (*space_map)(X);
          if (Y.allFinite())
            U[i] = Y - X;
          else
            failed[i] = 1;
        } catch (const std::exception&) {
          failed[i] = 1;
        }
      }
    });
  } else {
    // Dirichlet values on and outside the surface, from the closest rest triangle.
    std::vector<unsigned char> known(n, 0);
    std::vector<Eigen::Matrix3d> rot(static_cast<std::size_t>(rest.F.rows()));
    tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, rest.F.rows(), 256), [&](const tbb::blocked_range<Eigen::Index>& r) {
      for (Eigen::Index f = r.begin(); f != r.end(); ++f) {
        const Eigen::Matrix3d M0 = triangle_frame(rest.V.row(rest.F(f, 0)), rest.V.row(rest.F(f, 1)), rest.V.row(rest.F(f, 2)));
        const Eigen::Matrix3d M1 =
            triangle_frame(deformed.row(rest.F(f, 0)), deformed.row(rest.F(f, 1)), deformed.row(rest.F(f, 2)));
        rot[f] = M1 * M0.transpose();
      }
    });
    const auto& index_tree = index_grid->tree();
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
      openvdb::tree::ValueAccessor<const openvdb::Int32Tree> acc(index_tree);
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (dom_sdf[i] < 0.0f) continue;
        const int t = acc.getValue(dom[i]);
        if (t < 0 || t >= rest.F.rows()) {
          failed[i] = 1;
          continue;
        }
        const Eigen::Vector3d X(dom[i].x() * h, dom[i].y() * h, dom[i].z() * h);
        const int a = rest.F(t, 0), b = rest.F(t, 1), c = rest.F(t, 2);
        const Eigen::Vector3d w = closest_barycentric(X, rest.V.row(a), rest.V.row(b), rest.V.row(c));
        const Eigen::Vector3d P = w(0) * rest.V.row(a) + w(1) * rest.V.row(b) + w(2) * rest.V.row(c);
        const Eigen::Vector3d P1 = w(0) * deformed.row(a) + w(1) * deformed.row(b) + w(2) * deformed.row(c);
        U[i] = P1 + rot[t] * (X - P) - X;
        known[i] = 1;
      }
    });
    // Interior: Δu = 0 per component with OpenVDB's Poisson solver.
    openvdb::DoubleTree source(0.0);
    bool any_unknown = false;
    {
      openvdb::tree::ValueAccessor<openvdb::DoubleTree> acc(source);
      for (std::size_t i = 0; i < n; ++i)
        if (dom_sdf[i] < 0.0f) {
          acc.setValue(dom[i], 0.0);
          any_unknown = true;
        }
    }
    if (any_unknown) {
      std::vector<double> comp(n);
      for (int k = 0; k < 3; ++k) {
        for (std::size_t i = 0; i < n; ++i) comp[i] = U[i](k);
        DirichletFromSlots op{&slots, &comp, &known};
        openvdb::math::pcg::State state = openvdb::math::pcg::terminationDefaults<double>();
        state.iterations = settings.poisson_max_iterations;
        state.relativeError = settings.poisson_tolerance;
        state.absoluteError = 0.0;
        openvdb::util::NullInterrupter interrupter;
        auto sol = openvdb::tools::poisson::solveWithBoundaryConditions(source, op, state, interrupter);
        out.poisson_iterations = std::max(out.poisson_iterations, state.iterations);
        out.poisson_residual = std::max(out.poisson_residual, state.relativeError);
        openvdb::tree::ValueAccessor<const openvdb::DoubleTree> sacc(*sol);
        for (std::size_t i = 0; i < n; ++i)
          if (dom_sdf[i] < 0.0f) U[i](k) = sacc.getValue(dom[i]);
      }
    }
  }

  // F = I + ∇u (central differences) on voxels with sdf ≤ band·h whose 6 neighbours were sampled.
  if (!variational) tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 256), [&](const tbb::blocked_range<std::size_t>& r) {
    openvdb::tree::ValueAccessor<const openvdb::Int32Tree> acc(slots);
    for (std::size_t i = r.begin(); i != r.end(); ++i) {
      if (dom_sdf[i] > eval_reach || failed[i]) continue;
      Eigen::Matrix3d G;
      bool ok = true;
      for (int k = 0; k < 3 && ok; ++k) {
        Coord lo = dom[i], hi = dom[i];
        lo[k] -= 1;
        hi[k] += 1;
        const int jl = acc.getValue(lo), jh = acc.getValue(hi);
        if (jl < 0 || jh < 0 || failed[jl] || failed[jh]) {
          ok = false;
          break;
        }
        G.col(k) = (U[jh] - U[jl]) / (2.0 * h);
      }
      if (!ok) continue;
      record(i, Eigen::Matrix3d::Identity() + G);
    }
  });

  std::vector<double> conf_eval;
  conf_eval.reserve(n);
  double det_min = std::numeric_limits<double>::infinity(), det_max = -det_min, err = 0.0, isum = 0.0, csum = 0.0;
  long long count = 0, nonpos = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (failed[i]) ++out.failed_voxels;
    if (std::isnan(det[i])) continue;
    ++count;
    det_min = std::min(det_min, det[i]);
    det_max = std::max(det_max, det[i]);
    err += std::abs(det[i] - 1.0);
    nonpos += det[i] <= 0.0;
    isum += iso[i];
    csum += conf[i];
    conf_eval.push_back(conf[i]);
  }
  if (count == 0) {
    out.null_reason = detail::concat("no voxel with a complete stencil at voxel size ", h, " (", out.failed_voxels,
                                     " voxels could not be mapped)");
    return out;
  }
  out.available = true;
  out.voxels = count;
  out.det_min = det_min;
  out.det_max = det_max;
  out.det_abs_err_mean = err / count;
  out.det_nonpositive_fraction = static_cast<double>(nonpos) / count;
  out.isometric_mean = isum / count;
  out.conformal_mean = csum / count;
  out.conformal_p95 = percentile(std::move(conf_eval), 0.95);

  if (!settings.vdb_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(settings.vdb_dir, ec);
    if (ec) VFSD_THROW(IoError, settings.vdb_dir.string(), ": cannot create folder: ", ec.message());
    auto make = [&](const char* name, const std::vector<double>& values, float background) {
      auto g = openvdb::FloatGrid::create(background);
      g->setTransform(xf->copy());
      g->setName(name);
      g->setGridClass(openvdb::GRID_FOG_VOLUME);
      openvdb::FloatGrid::Accessor acc = g->getAccessor();
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isnan(det[i])) acc.setValue(dom[i], float(values[i]));
      return g;
    };
    const std::pair<const char*, const std::vector<double>*> fields[] = {{"det_F", &det}, {"conformal", &conf}, {"isometric", &iso}};
    for (const auto& [name, values] : fields) {
      const auto path = settings.vdb_dir / (std::string(name) + ".vdb");
      write_grid(path, make(name, *values, std::string(name) == "isometric" ? 0.0f : 1.0f));
      out.vdb_files.push_back(path);
    }
  }
  return out;
}

}  // namespace vfsd
