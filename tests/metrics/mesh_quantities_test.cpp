// PLY quantities (mesh/ply_properties.h, metrics/mesh_quantities.h), read back by a second reader:
// CGAL's PLY reader (CGAL::IO::read_PLY into a Surface_mesh, which keeps every extra property as a
// property map "v:NAME" / "f:NAME" of the file's type). The only CGAL translation unit of this suite.
#include "metrics/mesh_quantities.h"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <typeinfo>
#include <unistd.h>

#include "core/errors.h"
#include "deform/vfsd_deformer.h"
#include "mesh/builtin.h"
#include "metrics/self_intersections.h"
#include "metrics/surface_distortion.h"
#include "support/scenarios.h"

namespace vfsd {
namespace {

namespace fs = std::filesystem;
using Kernel = CGAL::Simple_cartesian<double>;
using SurfaceMesh = CGAL::Surface_mesh<Kernel::Point_3>;

fs::path temp_file(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vfsd_mesh_quantities_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

SurfaceMesh read_back(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  SurfaceMesh sm;
  std::string comments;
  EXPECT_TRUE(CGAL::IO::read_PLY(in, sm, comments)) << path;
  return sm;
}

/// The values of property `name` of type T on vertices (Index = SurfaceMesh::Vertex_index) or faces.
template <class Index, class T>
std::vector<double> property(const SurfaceMesh& sm, const std::string& name) {
  const std::string prefix = std::is_same_v<Index, SurfaceMesh::Vertex_index> ? "v:" : "f:";
  const auto [map, found] = sm.template property_map<Index, T>(prefix + name);  // CGAL 5.5: (map, found)
  EXPECT_TRUE(found) << prefix << name << " not read back with type " << typeid(T).name();
  std::vector<double> out;
  if (!found) return out;
  if constexpr (std::is_same_v<Index, SurfaceMesh::Vertex_index>)
    for (auto v : sm.vertices()) out.push_back(static_cast<double>(map[v]));
  else
    for (auto f : sm.faces()) out.push_back(static_cast<double>(map[f]));
  return out;
}
using V = SurfaceMesh::Vertex_index;
using F = SurfaceMesh::Face_index;

Mesh small_cylinder() { return make_cylinder({.segments = 16, .rings = 8}); }

TEST(PlyProperties, EveryTypeRoundTripsThroughCgalsReader) {
  const Mesh mesh = small_cylinder();
  const auto nv = static_cast<std::size_t>(mesh.num_vertices()), nf = static_cast<std::size_t>(mesh.num_faces());
  std::vector<double> ints(nv), floats(nv), doubles(nv), uchars(nf);
  for (std::size_t v = 0; v < nv; ++v) {
    ints[v] = static_cast<double>(v) - 7.0;
    floats[v] = 0.1 * static_cast<double>(v);
    doubles[v] = std::sqrt(static_cast<double>(v));
  }
  for (std::size_t f = 0; f < nf; ++f) uchars[f] = static_cast<double>(f % 256);
  const fs::path p = temp_file("types.ply");
  write_ply_with_properties(p, mesh,
                            {{"label", PlyType::Int, ints}, {"q", PlyType::Float, floats}, {"d", PlyType::Double, doubles}},
                            {{"flag", PlyType::UChar, uchars}});
  const SurfaceMesh sm = read_back(p);
  ASSERT_EQ(sm.number_of_vertices(), nv);
  ASSERT_EQ(sm.number_of_faces(), nf);
  std::size_t i = 0;
  for (auto v : sm.vertices()) {
    const auto& pt = sm.point(v);
    EXPECT_EQ(pt.x(), mesh.V(static_cast<Eigen::Index>(i), 0));
    EXPECT_EQ(pt.z(), mesh.V(static_cast<Eigen::Index>(i), 2));
    ++i;
  }
  EXPECT_EQ((property<V, std::int32_t>(sm, "label")), ints);
  const auto q = property<V, float>(sm, "q");
  ASSERT_EQ(q.size(), nv);
  for (std::size_t v = 0; v < nv; ++v) EXPECT_EQ(q[v], static_cast<double>(static_cast<float>(floats[v])));
  EXPECT_EQ((property<V, double>(sm, "d")), doubles);
  EXPECT_EQ((property<F, std::uint8_t>(sm, "flag")), uchars);
  std::size_t f = 0;
  for (auto face : sm.faces()) {  // the faces keep their corners in cyclic order (CGAL reads them in file order)
    std::vector<int> corners;
    for (auto v : CGAL::vertices_around_face(sm.halfedge(face), sm)) corners.push_back(static_cast<int>(v));
    ASSERT_EQ(corners.size(), 3u);
    const auto row = static_cast<Eigen::Index>(f);
    bool same = false;
    for (int k = 0; k < 3; ++k)
      same = same || (corners[k] == mesh.F(row, 0) && corners[(k + 1) % 3] == mesh.F(row, 1) &&
                      corners[(k + 2) % 3] == mesh.F(row, 2));
    EXPECT_TRUE(same) << "face " << f;
    ++f;
  }
}

TEST(PlyProperties, BadPropertiesThrowNamingThemAndWriteNothing) {
  const Mesh mesh = small_cylinder();
  const auto nv = static_cast<std::size_t>(mesh.num_vertices());
  const fs::path p = temp_file("bad.ply");
  fs::remove(p);
  auto expect_throw = [&](const std::vector<PlyProperty>& vp, const std::string& needle) {
    try {
      write_ply_with_properties(p, mesh, vp, {});
      ADD_FAILURE() << "no exception for " << needle;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(p)) << needle;
  };
  std::vector<double> ok(nv, 1.0), nan = ok, frac = ok, big = ok;
  nan[3] = std::nan("");
  frac[2] = 0.5;
  big[1] = 300;
  expect_throw({{"a", PlyType::Float, nan}}, "non-finite value nan at vertex 3");
  expect_throw({{"a", PlyType::Int, frac}}, "value 0.5 at vertex 2 does not fit its type int");
  expect_throw({{"a", PlyType::UChar, big}}, "value 300 at vertex 1 does not fit its type uchar");
  expect_throw({{"a", PlyType::Float, ok}, {"a", PlyType::Float, ok}}, "'a' given twice");
  expect_throw({{"x", PlyType::Float, ok}}, "'x' given twice (or reserved)");
  expect_throw({{"two words", PlyType::Float, ok}}, "name 'two words'");
  expect_throw({{"a", PlyType::Float, std::vector<double>(nv - 1, 1.0)}}, "has " + std::to_string(nv - 1) + " values");
}

TEST(MeshQuantities, UniformScalingHasItsClosedFormValues) {
  // x' = s x: every face's area ratio is s², so |ln(A'/A)| = 2|ln s| at every vertex, σ₁/σ₂ = 1,
  // displacement (s − 1)|x|, nothing flips or intersects anew.
  const Mesh rest = small_cylinder();
  const double s = 1.3;
  const Positions deformed = s * rest.V;
  QuantityInput in;
  in.rest = &rest;
  in.deformed = &deformed;
  const fs::path p = temp_file("scaled.ply");
  const std::vector<std::string> left_out = write_quantities_ply(p, in);
  // Without a scenario: no region, no det F; one line each saying why.
  ASSERT_EQ(left_out.size(), 2u);
  EXPECT_EQ(left_out[0], "region (no scenario)");
  EXPECT_EQ(left_out[1].rfind("det_f_error (", 0), 0u) << left_out[1];
  const SurfaceMesh sm = read_back(p);
  const auto disp = property<V, float>(sm, "displacement");
  const auto area = property<V, float>(sm, "area_distortion");
  const auto conf = property<V, float>(sm, "conformal_distortion");
  ASSERT_EQ(disp.size(), static_cast<std::size_t>(rest.num_vertices()));
  for (int v = 0; v < rest.num_vertices(); ++v) {
    const auto i = static_cast<std::size_t>(v);
    EXPECT_NEAR(disp[i], (s - 1.0) * rest.V.row(v).norm(), 1e-6);  // float: 2^-24 relative
    EXPECT_NEAR(area[i], 2.0 * std::log(s), 1e-6);
    EXPECT_NEAR(conf[i], 1.0, 1e-6);
  }
  for (double f : property<F, std::uint8_t>(sm, "flipped")) EXPECT_EQ(f, 0.0);
  for (double f : property<F, std::uint8_t>(sm, "new_self_intersection")) EXPECT_EQ(f, 0.0);
}

TEST(MeshQuantities, FaceFlagsAgreeWithTheMetricsCounts) {
  // The top cap's centre slid sideways past its ring (part of its fan turns over) and the bottom cap's
  // centre pushed up through the top cap (its fan pierces the other side).
  const Mesh rest = small_cylinder();
  Positions deformed = rest.V;
  auto cap_centre = [&](double z) {
    for (int v = 0; v < rest.num_vertices(); ++v)
      if (std::abs(rest.V(v, 2) - z) < 1e-12 && rest.V.row(v).head<2>().norm() < 1e-12) return v;
    ADD_FAILURE() << "no cap centre at z = " << z;
    return 0;
  };
  deformed(cap_centre(4.0), 0) = 3.0;  // rest: radius 1, z in [0, 4]
  deformed(cap_centre(0.0), 2) = 5.0;
  QuantityInput in;
  in.rest = &rest;
  in.deformed = &deformed;
  const MeshQuantities q = compute_mesh_quantities(in);
  auto face_prop = [&](const std::string& name) {
    for (const auto& p : q.face)
      if (p.name == name) return p.values;
    ADD_FAILURE() << name << " missing";
    return std::vector<double>{};
  };
  const auto flipped = face_prop("flipped"), fresh = face_prop("new_self_intersection");
  const SurfaceDistortion sd = evaluate_surface_distortion(rest, deformed);
  SelfIntersectionSettings keep;
  keep.keep_pairs = true;
  const SelfIntersectionMetrics si = evaluate_self_intersections(rest, deformed, keep);
  double nflipped = 0;
  for (double f : flipped) nflipped += f;
  EXPECT_GT(sd.flipped_faces, 0);
  EXPECT_EQ(nflipped, sd.flipped_faces);
  ASSERT_GT(si.new_pairs, 0);
  std::vector<double> expected(static_cast<std::size_t>(rest.num_faces()), 0.0);
  for (std::size_t k = 0; k < si.deformed_pair_list.size(); ++k)
    if (si.deformed_pair_is_new[k]) {
      expected[static_cast<std::size_t>(si.deformed_pair_list[k].first)] = 1.0;
      expected[static_cast<std::size_t>(si.deformed_pair_list[k].second)] = 1.0;
    }
  EXPECT_EQ(fresh, expected);
}

TEST(MeshQuantities, VfsdDeformationCarriesRegionsAndASmallDetFError) {
  test::CylinderCase c;  // the paper-style cylinder, octagons at z = 0.6 / 3.4, 90° bend
  const auto problem = test::cylinder_problem(c);
  VfsdDeformer deformer;
  deformer.prepare(problem);
  const DeformResult r = deformer.deform(1.0);
  QuantityInput in;
  in.rest = &problem->rest;
  in.deformed = &r.positions;
  in.problem = problem.get();
  in.amount = 1.0;
  in.space_deformation = true;
  const fs::path p = temp_file("vfsd.ply");
  EXPECT_TRUE(write_quantities_ply(p, in).empty());
  const SurfaceMesh sm = read_back(p);
  const auto region = property<V, std::int32_t>(sm, "region");
  const auto det = property<V, float>(sm, "det_f_error");
  const auto disp = property<V, float>(sm, "displacement");
  ASSERT_EQ(region.size(), problem->regions.labels.size());
  double det_max = 0.0;
  for (std::size_t v = 0; v < region.size(); ++v) {
    const Region label = problem->regions.labels[v];
    EXPECT_EQ(region[v], static_cast<int>(label)) << v;
    EXPECT_NEAR(disp[v], (r.positions.row(static_cast<Eigen::Index>(v)) - problem->rest.V.row(static_cast<Eigen::Index>(v))).norm(), 1e-5);
    if (label == Region::Handle || label == Region::Fixed) {
      EXPECT_EQ(det[v], 0.0) << v;
    }
    det_max = std::max(det_max, det[v]);
  }
  // The flow is divergence-free (docs/method.md §4d): det F = 1 up to DOPRI5 at the scenario's
  // tolerance 1e-7 × diagonal; 1e-4 leaves room for the steep field near the tubes.
  EXPECT_LT(det_max, 1e-4);
  EXPECT_GT(det_max, 0.0);  // the support really was integrated
}

}  // namespace
}  // namespace vfsd
