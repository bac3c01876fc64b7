// CGAL Surface_mesh_deformation adapter. License: CGAL's Surface_mesh_deformation package is
// GPL-3.0-or-later; it is linked PRIVATE into vfsd_baselines and included in this file only.
#include "baselines/cgal_arap.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>

#include "baselines/constraint_split.h"
#include "core/errors.h"
#include "core/timer.h"

namespace vfsd {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
using VertexIndex = SurfaceMesh::Vertex_index;

/// The CGAL objects behind a virtual interface, one instantiation per algorithm tag.
struct Backend {
  virtual ~Backend() = default;
  virtual bool preprocess() = 0;
  virtual void reset() = 0;
  virtual void set_target(int v, const Eigen::Vector3d& p) = 0;
  virtual void deform(unsigned iterations, double tolerance) = 0;
  virtual Eigen::Vector3d point(int v) const = 0;
};

template <CGAL::Deformation_algorithm_tag Tag>
struct BackendT final : Backend {
  using Deformation = CGAL::Surface_mesh_deformation<SurfaceMesh, CGAL::Default, CGAL::Default, Tag>;
  SurfaceMesh mesh;
  std::unique_ptr<Deformation> def;

  BackendT(SurfaceMesh m, const std::vector<int>& roi, const std::vector<int>& control, double alpha)
      : mesh(std::move(m)) {
    def = std::make_unique<Deformation>(mesh);  // weights computed here (SRE_ARAP copies the mesh)
    if constexpr (Tag == CGAL::SRE_ARAP) def->set_sre_arap_alpha(alpha);
    for (int v : roi) def->insert_roi_vertex(VertexIndex(v));
    for (int v : control) def->insert_control_vertex(VertexIndex(v));
  }
  bool preprocess() override { return def->preprocess(); }
  void reset() override { def->reset(); }
  void set_target(int v, const Eigen::Vector3d& p) override {
    def->set_target_position(VertexIndex(v), Point(p.x(), p.y(), p.z()));
  }
  void deform(unsigned iterations, double tolerance) override { def->deform(iterations, tolerance); }
  Eigen::Vector3d point(int v) const override {
    const Point& p = mesh.point(VertexIndex(v));
    return {p.x(), p.y(), p.z()};
  }
};

}  // namespace

struct CgalArapDeformer::Impl {
  std::shared_ptr<const Problem> problem;
  ConstraintSplit split;
  std::unique_ptr<Backend> backend;
};

const char* arap_method_name(ArapVariant variant) {
  switch (variant) {
    case ArapVariant::Original: return "arap";
    case ArapVariant::SmoothRotationEnhanced: return "sr-arap";
    case ArapVariant::SpokesAndRims: return "spokes-rims";
  }
  return "arap";
}

void ArapSettings::validate() const {
  const char* m = arap_method_name(variant);
  VFSD_CHECK(iterations >= 1, m, " settings: iterations must be >= 1, got ", iterations);
  VFSD_CHECK(std::isfinite(tolerance) && tolerance >= 0.0, m, " settings: tolerance must be finite and >= 0, got ",
             tolerance);
  VFSD_CHECK(std::isfinite(sre_alpha) && sre_alpha > 0.0, m, " settings: sre_alpha must be finite and > 0, got ",
             sre_alpha);
}

CgalArapDeformer::CgalArapDeformer(ArapSettings settings) : settings_(settings) { settings_.validate(); }
CgalArapDeformer::~CgalArapDeformer() = default;

void CgalArapDeformer::prepare(std::shared_ptr<const Problem> problem) {
  const std::string name = method();
  VFSD_CHECK(problem != nullptr, name, ": no problem given");
  Stopwatch watch;
  auto impl = std::make_unique<Impl>();
  impl->problem = problem;
  impl->split = split_constraints(*problem, name);
  const ConstraintSplit& s = impl->split;
  if (!s.free.empty()) {
    const Mesh& rest = problem->rest;
    SurfaceMesh sm;
    sm.reserve(rest.num_vertices(), 3 * rest.num_faces() / 2, rest.num_faces());
    for (int v = 0; v < rest.num_vertices(); ++v) sm.add_vertex(Point(rest.V(v, 0), rest.V(v, 1), rest.V(v, 2)));
    for (int f = 0; f < rest.num_faces(); ++f) {
      const auto face = sm.add_face(VertexIndex(rest.F(f, 0)), VertexIndex(rest.F(f, 1)), VertexIndex(rest.F(f, 2)));
      if (face == SurfaceMesh::null_face())
        VFSD_THROW(InvalidInput, name, ": face ", f, " (vertices ", rest.F(f, 0), ", ", rest.F(f, 1), ", ",
                   rest.F(f, 2), ") cannot be added to a halfedge mesh (non-manifold or inconsistently oriented)");
    }
    std::vector<int> roi = s.free;
    roi.insert(roi.end(), s.rigid.begin(), s.rigid.end());
    switch (settings_.variant) {
      case ArapVariant::Original:
        impl->backend = std::make_unique<BackendT<CGAL::ORIGINAL_ARAP>>(std::move(sm), roi, s.rigid, settings_.sre_alpha);
        break;
      case ArapVariant::SmoothRotationEnhanced:
        impl->backend = std::make_unique<BackendT<CGAL::SRE_ARAP>>(std::move(sm), roi, s.rigid, settings_.sre_alpha);
        break;
      case ArapVariant::SpokesAndRims:
        impl->backend = std::make_unique<BackendT<CGAL::SPOKES_AND_RIMS>>(std::move(sm), roi, s.rigid, settings_.sre_alpha);
        break;
    }
    if (!impl->backend->preprocess())
      VFSD_THROW(SolverFailure, name, ": CGAL Surface_mesh_deformation::preprocess() failed (SparseLU factorisation of the ",
                 roi.size(), "-vertex region of interest; rank deficient or non-finite cotangent weights)");
  }
  impl_ = std::move(impl);
  setup_ms_ = watch.elapsed_ms();
}

DeformResult CgalArapDeformer::deform(double amount) {
  const std::string name = method();
  require_deformable(impl_ != nullptr, amount);
  Impl& m = *impl_;
  const Problem& P = *m.problem;
  DeformResult result;
  Stopwatch watch;
  result.positions = constrained_positions(P, m.split, amount);
  constraint_error_ = 0.0;
  if (m.backend) {
    m.backend->reset();
    for (int v : m.split.rigid) m.backend->set_target(v, result.positions.row(v).transpose());
    m.backend->deform(static_cast<unsigned>(settings_.iterations), settings_.tolerance);
    for (int v : m.split.free) result.positions.row(v) = m.backend->point(v).transpose();
    for (int v : m.split.rigid)
      constraint_error_ = std::max(constraint_error_, (m.backend->point(v) - result.positions.row(v).transpose()).norm());
  }
  result.deform_ms = watch.elapsed_ms();
  finish_result(result, P, settings_.compute_normals, name);
  return result;
}

}  // namespace vfsd
