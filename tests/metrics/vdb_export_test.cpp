// metrics/vdb_export.h: the file is read back with OpenVDB (grid names, classes, vector types), the
// level set against exact distances and the mesh, the velocity grids against the field evaluated
// directly. The only OpenVDB translation unit of the tests (built where OpenVDB is found).
#include "metrics/vdb_export.h"

#include <gtest/gtest.h>
#include <openvdb/io/File.h>
#include <openvdb/openvdb.h>
#include <openvdb/tools/Interpolation.h>

#include <cmath>
#include <filesystem>
#include <unistd.h>

#include "core/errors.h"
#include "deform/problem_field.h"
#include "deform/vfsd_deformer.h"
#include "support/scenarios.h"
#include "test_shapes.h"

namespace vfsd {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vfsd_vdb_export_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

struct ReadBack {
  openvdb::GridPtrVec grids;
  openvdb::MetaMap::Ptr meta;
  template <class G>
  typename G::Ptr grid(const std::string& name) const {
    for (const auto& g : grids)
      if (g->getName() == name) return openvdb::gridPtrCast<G>(g);
    return nullptr;
  }
};

ReadBack read_back(const fs::path& path) {
  openvdb::initialize();
  openvdb::io::File file(path.string());
  file.open();
  ReadBack r;
  r.grids = *file.getGrids();
  r.meta = file.getMetadata();
  file.close();
  return r;
}

std::string string_meta(const openvdb::MetaMap& m, const std::string& key) {
  const auto v = m.getMetadata<openvdb::StringMetadata>(key);
  return v ? v->value() : std::string("<missing>");
}

/// The bent cylinder (builtin:cylinder 32×40, bend 60°) and its VFSD result.
struct Bent {
  std::shared_ptr<const Problem> problem;
  DeformResult result;
};
Bent bent_cylinder() {
  test::CylinderCase c;
  c.motion = R"({"type":"rotate","axis":[1,0,0],"angle_deg":60})";
  Bent b{test::cylinder_problem(c), {}};
  VfsdDeformer deformer;
  deformer.prepare(b.problem);
  b.result = deformer.deform(1.0);
  return b;
}

double trilinear(const openvdb::FloatGrid& g, const Eigen::Vector3d& x) {
  return openvdb::tools::BoxSampler::sample(g.tree(), g.transform().worldToIndex(openvdb::Vec3d(x.x(), x.y(), x.z())));
}

// A sphere of radius 1 (icosphere, 5120 faces, chord sag < 1e-3) moved rigidly: every narrow-band
// voxel holds the signed distance |x − c| − 1 within 0.25 h (OpenVDB renormalises the band after the
// exact distances near the triangles: measured worst 0.16 h, at the band's inner edge), and a far
// inside point is negative.
TEST(VdbExport, LevelSetIsTheSignedDistanceOfTheDeformedMesh) {
  const Mesh sphere = test::make_icosphere(4);
  const Eigen::Vector3d shift(0.3, -0.2, 0.1);
  Positions moved = sphere.V;
  moved.rowwise() += shift.transpose();
  VdbExportInput in;
  in.rest = &sphere.V;
  in.deformed = &moved;
  in.faces = &sphere.F;
  const fs::path path = temp_file("sphere.vdb");
  const VdbExport out = write_shape_vdb(path, in);
  const double h = bounding_box_diagonal(sphere.V) / 100.0;
  EXPECT_NEAR(out.voxel_size, h, 1e-12);
  EXPECT_EQ(out.grids, std::vector<std::string>{"surface"});
  EXPECT_EQ(out.velocity_unavailable, "no velocity field given");
  const ReadBack r = read_back(path);
  ASSERT_EQ(r.grids.size(), 1u);
  const auto ls = r.grid<openvdb::FloatGrid>("surface");
  ASSERT_TRUE(ls);
  EXPECT_EQ(ls->getGridClass(), openvdb::GRID_LEVEL_SET);
  EXPECT_NEAR(ls->voxelSize()[0], h, 1e-12);
  EXPECT_NEAR(ls->background(), 3.0 * h, 1e-6);
  EXPECT_EQ(static_cast<long long>(ls->activeVoxelCount()), out.level_set_voxels);
  double worst = 0.0;
  long long band = 0;
  for (auto it = ls->cbeginValueOn(); it; ++it) {
    const openvdb::Vec3d w = ls->indexToWorld(it.getCoord());
    const double exact = (Eigen::Vector3d(w.x(), w.y(), w.z()) - shift).norm() - 1.0;
    if (std::abs(exact) > 2.5 * h) continue;  // the band proper (the outermost shell is a bound, not exact)
    worst = std::max(worst, std::abs(*it - exact));
    ++band;
  }
  EXPECT_GT(band, 1000);
  EXPECT_LT(worst, 0.25 * h);
  EXPECT_LT(trilinear(*ls, shift), -2.0 * h);                                 // centre: inside
  EXPECT_GT(trilinear(*ls, shift + Eigen::Vector3d(3.0, 0.0, 0.0)), 2.0 * h);  // far outside
  EXPECT_EQ(string_meta(*r.meta, "vfsd_velocity"), "unavailable: no velocity field given");
}

// The bent cylinder with VFSD: the level set's zero is within a voxel of the deformed vertices and
// has the right sign 2 h along the normals; the velocity grids hold v(x, 0) and v(x, 1) of the
// problem's field at the voxel centres (float rounding) on the support's box.
TEST(VdbExport, VfsdFileHasLevelSetAndVelocities) {
  const auto [problem, result] = bent_cylinder();
  const VdbExportInput in = shape_vdb_input(*problem, result.positions, 1.0, "vfsd", true);
  const fs::path path = temp_file("cylinder.vdb");
  const VdbExport out = write_shape_vdb(path, in);
  EXPECT_EQ(out.grids, (std::vector<std::string>{"surface", "velocity_t0", "velocity_t1"}));
  EXPECT_TRUE(out.velocity_unavailable.empty());
  const double h = out.voxel_size;
  EXPECT_NEAR(h, problem->bbox_diagonal / 100.0, 1e-12);

  const ReadBack r = read_back(path);
  ASSERT_EQ(r.grids.size(), 3u);
  EXPECT_EQ(string_meta(*r.meta, "vfsd_method"), "vfsd");
  EXPECT_EQ(string_meta(*r.meta, "vfsd_amount"), "1");
  EXPECT_EQ(string_meta(*r.meta, "vfsd_velocity"), "velocity_t0, velocity_t1");
  const auto ls = r.grid<openvdb::FloatGrid>("surface");
  ASSERT_TRUE(ls);
  EXPECT_EQ(ls->getGridClass(), openvdb::GRID_LEVEL_SET);

  // Against the brute-force signed distance of the deformed mesh (closest point over all faces, sign
  // from the winding number) at the vertices and 1 and 2 voxels along their normals on either side:
  // the sign wherever the point is more than h/2 from the surface (trilinear interpolation may flip it
  // closer), the value within h/2 in the band (a bent mesh has creases, where interpolating a distance
  // is first order). The zero crossing is within a voxel of every sampled vertex.
  const Positions N = vertex_normals(result.positions, problem->rest.F);
  double worst_zero = 0.0, worst_value = 0.0;
  int checked_sign = 0;
  for (int v = 0; v < result.positions.rows(); v += 7) {
    const Eigen::Vector3d x = result.positions.row(v).transpose(), n = N.row(v).transpose();
    worst_zero = std::max(worst_zero, std::abs(trilinear(*ls, x)));
    for (const double step : {-2.0, -1.0, 1.0, 2.0}) {
      const Eigen::Vector3d p = x + step * h * n;
      const double d = test::unsigned_distance(result.positions, problem->rest.F, p);
      const bool inside = test::winding_number(result.positions, problem->rest.F, p) > 0.5;
      const double phi = trilinear(*ls, p);
      if (d > 0.5 * h) {
        EXPECT_EQ(phi < 0.0, inside) << "vertex " << v << " step " << step << ": φ " << phi << ", distance " << d;
        ++checked_sign;
      }
      if (d < 2.0 * h) worst_value = std::max(worst_value, std::abs(phi - (inside ? -d : d)));
    }
  }
  EXPECT_GT(checked_sign, 400);
  EXPECT_LT(worst_zero, h);
  EXPECT_LT(worst_value, 0.5 * h);
  EXPECT_LT(trilinear(*ls, Eigen::Vector3d(0.0, 0.0, 0.3)), 0.0);  // on the axis in the fixed part: inside

  const DeformationField field = make_vfsd_field(*problem, 1.0);
  Eigen::AlignedBox3d support;
  for (int v : problem->regions.vertices(Region::Support)) {
    support.extend(Eigen::Vector3d(problem->rest.V.row(v).transpose()));
    support.extend(Eigen::Vector3d(result.positions.row(v).transpose()));
  }
  for (const auto& [name, t] : {std::pair{"velocity_t0", 0.0}, std::pair{"velocity_t1", 1.0}}) {
    const auto g = r.grid<openvdb::Vec3SGrid>(name);
    ASSERT_TRUE(g) << name;
    EXPECT_EQ(g->getGridClass(), openvdb::GRID_UNKNOWN);
    EXPECT_EQ(g->getVectorType(), openvdb::VEC_CONTRAVARIANT_RELATIVE);
    EXPECT_TRUE(g->isInWorldSpace());
    EXPECT_NEAR(g->voxelSize()[0], h, 1e-12);
    const openvdb::CoordBBox box = g->evalActiveVoxelBoundingBox();
    EXPECT_EQ(static_cast<long long>(g->activeVoxelCount()), out.velocity_voxels);
    EXPECT_EQ(g->activeVoxelCount(), box.volume());  // dense over its box
    for (int k = 0; k < 3; ++k) {  // covers the support's box, two voxels of padding
      EXPECT_LE(box.min()[k] * h, support.min()(k) - 2 * h + 1e-9) << name << " axis " << k;
      EXPECT_GE(box.max()[k] * h, support.max()(k) + 2 * h - 1e-9) << name << " axis " << k;
      EXPECT_LE(box.dim()[k] * h, support.sizes()(k) + 7 * h) << name << " axis " << k;
    }
    const auto acc = g->getConstAccessor();
    double largest = 0.0;
    const openvdb::Coord d = box.dim();
    for (int s = 0; s < 64; ++s) {  // voxels spread through the box
      const openvdb::Coord c = box.min() + openvdb::Coord(s * 7 % d.x(), s * 13 % d.y(), s * 29 % d.z());
      const openvdb::Vec3s stored = acc.getValue(c);
      const Eigen::Vector3d X = h * Eigen::Vector3d(c.x(), c.y(), c.z());
      const Eigen::Vector3d v = field.velocity(X, t);
      largest = std::max(largest, v.norm());
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(stored[k], v(k), 1e-6 * (1.0 + v.norm())) << name << " at " << X.transpose();
    }
    EXPECT_GT(largest, 0.1) << name << ": the samples should see the motion";
    ASSERT_TRUE(g->getMetadata<openvdb::FloatMetadata>("vfsd_time"));
    EXPECT_EQ(g->metaValue<float>("vfsd_time"), float(t));
  }
}

TEST(VdbExport, OtherMethodsWriteTheLevelSetOnlyAndSayWhy) {
  const auto [problem, result] = bent_cylinder();
  const VdbExportInput in = shape_vdb_input(*problem, result.positions, 0.5, "arap", false);
  const fs::path path = temp_file("arap.vdb");
  const VdbExport out = write_shape_vdb(path, in);
  EXPECT_EQ(out.grids, std::vector<std::string>{"surface"});
  EXPECT_EQ(out.velocity_unavailable, "method 'arap' is no VFSD method: it has no velocity field");
  const ReadBack r = read_back(path);
  ASSERT_EQ(r.grids.size(), 1u);
  EXPECT_EQ(r.grids[0]->getName(), "surface");
  EXPECT_EQ(string_meta(*r.meta, "vfsd_velocity"), "unavailable: " + out.velocity_unavailable);
  EXPECT_EQ(string_meta(*r.meta, "vfsd_amount"), "0.5");
}

TEST(VdbExport, ZeroAmountHasZeroVelocity) {
  const auto problem = test::cylinder_problem();
  const VdbExportInput in = shape_vdb_input(*problem, problem->rest.V, 0.0, "vfsd", true);
  const fs::path path = temp_file("zero.vdb");
  const VdbExport out = write_shape_vdb(path, in);
  ASSERT_EQ(out.grids.size(), 3u);
  const auto g = read_back(path).grid<openvdb::Vec3SGrid>("velocity_t1");
  ASSERT_TRUE(g);
  EXPECT_GT(g->activeVoxelCount(), 0u);
  for (auto it = g->cbeginValueOn(); it; ++it) ASSERT_EQ(it->length(), 0.0f);
}

TEST(VdbExport, BadInputIsRefusedAndWritesNothing) {
  const auto problem = test::cylinder_problem();
  const fs::path path = temp_file("bad.vdb");
  fs::remove(path);
  VdbExportInput in = shape_vdb_input(*problem, problem->rest.V, 1.0, "vfsd", true);
  VdbExportSettings tiny;
  tiny.voxel_size = 1e-4;  // ~1e12 voxels
  EXPECT_THROW(write_shape_vdb(path, in, tiny), InvalidInput);
  VdbExportSettings bad;
  bad.half_width = 0.5;
  EXPECT_THROW(write_shape_vdb(path, in, bad), InvalidInput);
  bad = {};
  bad.voxels_per_diagonal = std::nan("");
  EXPECT_THROW(write_shape_vdb(path, in, bad), InvalidInput);
  Faces open = problem->rest.F.topRows(problem->rest.F.rows() - 1);  // one face missing
  in.faces = &open;
  EXPECT_THROW(write_shape_vdb(path, in, {}), InvalidInput);
  EXPECT_FALSE(fs::exists(path));
  EXPECT_THROW(shape_vdb_input(*problem, problem->rest.V, std::nan(""), "vfsd", true), InvalidInput);
  const Positions few = problem->rest.V.topRows(3);
  EXPECT_THROW(shape_vdb_input(*problem, few, 1.0, "vfsd", true), InvalidInput);
  EXPECT_THROW(write_shape_vdb(temp_file("missing_dir") / "sub" / "x.vdb",
                               shape_vdb_input(*problem, problem->rest.V, 1.0, "vfsd", true)),
               IoError);
}

}  // namespace
}  // namespace vfsd
