#include "mesh/io.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "core/errors.h"
#include "mesh/builtin.h"
#include "mesh/validate.h"
#include "temp_dir.h"

namespace vfsd {
namespace {

using ::testing::HasSubstr;
using test::TempDir;

/// A mesh with coordinates that need all 17 digits (non-dyadic, mixed magnitudes).
Mesh awkward_mesh() {
  Mesh m = make_cylinder({1.0 / 3.0, 2.0 / 7.0, 7, 3, 1});
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> jitter(-1e-3, 1e-3);
  for (int v = 0; v < m.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c) m.V(v, c) = m.V(v, c) * 1234.5678 + jitter(rng) + 1e-7 * v;
  return m;
}

void expect_same_mesh(const Mesh& a, const Mesh& b, double rel_tol) {
  ASSERT_EQ(a.num_vertices(), b.num_vertices());
  ASSERT_EQ(a.num_faces(), b.num_faces());
  EXPECT_EQ(a.F, b.F);
  for (int v = 0; v < a.num_vertices(); ++v)
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(a.V(v, c), b.V(v, c), rel_tol * std::max(1.0, std::abs(a.V(v, c)))) << "vertex " << v;
}

TEST(IoTest, SupportedExtensions) {
  EXPECT_TRUE(is_supported_mesh_extension("a.off"));
  EXPECT_TRUE(is_supported_mesh_extension("a.OBJ"));
  EXPECT_TRUE(is_supported_mesh_extension("dir/a.Ply"));
  EXPECT_TRUE(is_supported_mesh_extension("a.stl"));
  EXPECT_FALSE(is_supported_mesh_extension("a.vtk"));
  EXPECT_FALSE(is_supported_mesh_extension("off"));
}

class RoundTrip : public ::testing::TestWithParam<const char*> {};

TEST_P(RoundTrip, KeepsOrderAndPrecision) {
  TempDir dir;
  const Mesh m = awkward_mesh();
  const auto path = dir.path() / (std::string("mesh.") + GetParam());
  write_mesh(path, m);
  const Mesh back = read_mesh(path);
  // 17 significant digits round-trip doubles exactly; allow 1e-15 relative for the parser.
  expect_same_mesh(m, back, 1e-15);
  // No temporary files left behind by the atomic write.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, ::testing::Values("off", "obj", "ply", "OFF", "Obj"));

TEST(IoTest, StlRoundTripIsFloatPrecisionAndConnected) {
  TempDir dir;
  const Mesh m = make_cylinder({1.0, 2.0, 12, 4, 1});
  const auto path = dir.path() / "cyl.stl";
  write_mesh(path, m);
  const Mesh back = read_mesh(path);
  // STL stores separate float corners per triangle; equal points are merged back into shared vertices.
  ASSERT_EQ(back.num_faces(), m.num_faces());
  ASSERT_EQ(back.num_vertices(), m.num_vertices());
  const MeshReport r = analyze_mesh(back);
  EXPECT_TRUE(r.closed());
  EXPECT_EQ(r.components, 1);
  // Vertex order may differ: compare each face's corners position-wise (float: 1e-6 relative).
  for (int f = 0; f < m.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      EXPECT_LT((back.V.row(back.F(f, c)) - m.V.row(m.F(f, c))).norm(), 1e-6 * 2.0) << "face " << f;
  EXPECT_NEAR(signed_volume(back.V, back.F), signed_volume(m.V, m.F), 1e-5);
}

TEST(IoTest, AsciiStlIsReadAndMerged) {
  TempDir dir;
  const auto path = dir.write("two.STL",
                              "solid t\n"
                              "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
                              " endloop\nendfacet\n"
                              "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n"
                              " endloop\nendfacet\n"
                              "endsolid t\n");
  const Mesh m = read_mesh(path);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(analyze_mesh(m).components, 1);
}

TEST(IoTest, QuadsAndPolygonsAreTriangulated) {
  TempDir dir;
  // A unit cube as 6 quads (OFF) and a pentagon (OBJ).
  const auto cube = dir.write("cube.off",
                              "OFF\n# comment\n8 6 0\n"
                              "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
                              "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n");
  const Mesh m = read_mesh(cube);
  EXPECT_EQ(m.num_vertices(), 8);
  EXPECT_EQ(m.num_faces(), 12);
  EXPECT_NEAR(signed_volume(m.V, m.F), 1.0, 1e-15);
  EXPECT_TRUE(analyze_mesh(m).closed());

  const auto pent = dir.write("pent.obj",
                              "# pentagon\nv 0 0 0\nv 1 0 0\nv 1.5 1 0\nv 0.5 1.5 0\nv -0.5 1 0\nf 1 2 3 4 5\n");
  const Mesh p = read_mesh(pent);
  EXPECT_EQ(p.num_faces(), 3);
  Faces expected(3, 3);
  expected << 0, 1, 2, 0, 2, 3, 0, 3, 4;
  EXPECT_EQ(p.F, expected);
}

TEST(IoTest, ObjWithSlashesAndNegativeIndices) {
  TempDir dir;
  const auto path = dir.write("t.obj",
                              "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf -3 -2 -1\n");
  const Mesh m = read_mesh(path);
  EXPECT_EQ(m.num_faces(), 2);
  EXPECT_EQ(m.F.row(1), Eigen::RowVector3i(0, 1, 2));
}

TEST(IoTest, AsciiPlyWithQuad) {
  TempDir dir;
  const auto path = dir.write("q.ply",
                              "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                              "end_header\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const Mesh m = read_mesh(path);
  EXPECT_EQ(m.num_vertices(), 4);
  EXPECT_EQ(m.num_faces(), 2);
}

TEST(IoTest, ColoredPly) {
  TempDir dir;
  const Mesh m = make_box({1, 1, 1, 1, 1, 1});
  std::vector<std::array<unsigned char, 3>> colors(static_cast<std::size_t>(m.num_vertices()), {255, 0, 10});
  const auto path = dir.path() / "c.ply";
  write_colored_ply(path, m, colors);
  const Mesh back = read_mesh(path);
  expect_same_mesh(m, back, 0.0);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_THAT(text.str(), HasSubstr("property uchar red"));
  EXPECT_THAT(text.str(), HasSubstr(" 255 0 10\n"));
  colors.pop_back();
  EXPECT_THROW(write_colored_ply(path, m, colors), InvalidInput);
}

TEST(IoTest, WriteRejectsBadInput) {
  TempDir dir;
  Mesh m = make_box({1, 1, 1, 1, 1, 1});
  try {
    write_mesh(dir.path() / "x.xyz", m);
    ADD_FAILURE();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("x.xyz"));
    EXPECT_THAT(e.what(), HasSubstr("unknown mesh extension"));
  }
  m.V(3, 1) = std::nan("");
  EXPECT_THROW(write_mesh(dir.path() / "x.off", m), InvalidInput);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x.off"));
  EXPECT_THROW(write_mesh(dir.path() / "no_such_folder" / "x.off", make_box({})), IoError);
}

TEST(IoTest, WriteKeepsOldFileOnFailure) {
  TempDir dir;
  const auto path = dir.path() / "keep.off";
  const Mesh good = make_box({1, 1, 1, 1, 1, 1});
  write_mesh(path, good);
  Mesh bad = good;
  bad.V(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(write_mesh(path, bad), InvalidInput);
  expect_same_mesh(good, read_mesh(path), 0.0);
}

// ---- bad inputs -------------------------------------------------------------------------------------

template <class E>
void expect_read_error(const std::filesystem::path& path, const std::string& fragment) {
  try {
    read_mesh(path);
    ADD_FAILURE() << "no exception for " << path << ", expected: " << fragment;
  } catch (const E& e) {
    const std::string what = e.what();
    EXPECT_THAT(what, HasSubstr(path.string()));
    EXPECT_THAT(what, HasSubstr(fragment));
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message must be one line: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type for " << path << ": " << e.what();
  }
}

TEST(IoBadInput, MissingFile) {
  TempDir dir;
  expect_read_error<IoError>(dir.path() / "missing.off", "cannot open: No such file");
}

TEST(IoBadInput, UnknownExtension) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("mesh.xyz", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"),
                                  "unknown mesh extension '.xyz'");
}

TEST(IoBadInput, EmptyFiles) {
  TempDir dir;
  for (const char* name : {"e.off", "e.obj", "e.ply", "e.stl"}) expect_read_error<InvalidInput>(dir.write(name, ""), "empty");
  expect_read_error<InvalidInput>(dir.write("blank.off", "  \n\n"), "empty file");
  // Valid headers with nothing in them.
  expect_read_error<InvalidInput>(dir.write("zero.off", "OFF\n0 0 0\n"), "empty");
  expect_read_error<InvalidInput>(dir.write("comments.obj", "# nothing\n"), "no vertices or faces");
}

TEST(IoBadInput, TruncatedOff) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("trunc.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n"), "truncated");
  expect_read_error<InvalidInput>(
      dir.write("trunc2.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n"), "truncated");
}

TEST(IoBadInput, OffIndexOutOfRange) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                                  "vertex index 7 out of range");
}

TEST(IoBadInput, OffNanCoordinate) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"),
                                  "vertex 1");
  expect_read_error<InvalidInput>(dir.write("nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n"), "malformed OBJ");
}

TEST(IoBadInput, OffHugeHeaderCounts) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("huge.off", "OFF\n999999999 999999999 0\n"), "announces 999999999");
  expect_read_error<InvalidInput>(dir.write("huge2.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n"),
                                  "face 0");
}

TEST(IoBadInput, PlyHugeCounts) {
  TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  expect_read_error<InvalidInput>(dir.write("list.ply", header + "4000000000 0 1 2\n"), "bad list size");
  expect_read_error<InvalidInput>(
      dir.write("elem.ply", "ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nend_header\n"),
      "99999999999");
  // Binary PLY whose face list announces 2^32 - 1 corners.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n";
  bin.append(36, '\0');
  bin.append(4, '\xff');
  bin.append(12, '\0');
  expect_read_error<InvalidInput>(dir.write("bin.ply", bin), "truncated");
}

TEST(IoBadInput, BinaryGarbage) {
  TempDir dir;
  std::mt19937 rng(7);
  std::string bytes(4096, '\0');
  for (auto& b : bytes) b = static_cast<char>(rng() & 0xff);
  for (const char* name : {"g.off", "g.obj", "g.ply", "g.stl"})
    expect_read_error<InvalidInput>(dir.write(name, bytes), "");
  // Binary STL whose header announces far more triangles than present.
  std::string stl(80, ' ');
  const std::uint32_t n = 0xfffffff0u;
  stl.append(reinterpret_cast<const char*>(&n), 4);
  stl.append(100, '\1');
  expect_read_error<InvalidInput>(dir.write("big.stl", stl), "malformed STL");
}

TEST(IoBadInput, FaceWithTwoCorners) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("two.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n"),
                                  "face 1 has 2 corners");
  expect_read_error<InvalidInput>(dir.write("two.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n"), "face 0 has 2 corners");
}

TEST(IoBadInput, RepeatedVertexInFace) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("rep.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n"), "repeats");
}

TEST(IoBadInput, ObjIndexOutOfRange) {
  TempDir dir;
  expect_read_error<InvalidInput>(dir.write("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"), "out of range");
  expect_read_error<InvalidInput>(dir.write("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), "out of range");
}

TEST(IoBadInput, Directory) {
  TempDir dir;
  std::filesystem::create_directories(dir.path() / "sub.off");
  expect_read_error<IoError>(dir.path() / "sub.off", "cannot open");
}

// load_mesh: the one loader of the tool and the scenario builder (builtin: specs and files).
TEST(LoadMesh, BuiltinSpecAndFile) {
  const std::string spec = "builtin:box?nx=2&ny=2&nz=2";
  const Mesh builtin = load_mesh(spec);
  EXPECT_EQ(builtin.num_vertices(), make_builtin_mesh(spec).num_vertices());
  EXPECT_EQ(builtin.num_vertices(), 26);
  TempDir dir;
  const auto path = dir.path() / "box.off";
  write_mesh(path, builtin);
  expect_same_mesh(load_mesh(path.string()), builtin, 1e-15);
}

TEST(LoadMesh, BadSpecIsInvalidInputNamingIt) {
  for (const std::string spec : {"builtin:nosuch", "builtin:box?nx=0", "mesh.vtk"}) {
    try {
      load_mesh(spec);
      ADD_FAILURE() << spec << " loaded";
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.what(), HasSubstr(spec));
    }
  }
  EXPECT_THROW(load_mesh("/nonexistent/mesh.off"), IoError);
}

}  // namespace
}  // namespace vfsd
