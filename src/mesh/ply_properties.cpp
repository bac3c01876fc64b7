#include "mesh/ply_properties.h"

#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <ostream>
#include <set>

#include "core/atomic_file.h"
#include "core/errors.h"

namespace vfsd {

static_assert(std::endian::native == std::endian::little, "the PLY writer emits the host's bytes as little-endian");

const char* ply_type_name(PlyType type) {
  switch (type) {
    case PlyType::UChar: return "uchar";
    case PlyType::Int: return "int";
    case PlyType::Float: return "float";
    case PlyType::Double: return "double";
  }
  VFSD_THROW(InvalidInput, "PlyType ", static_cast<int>(type), " is not a PLY type");
}

namespace {

bool valid_name(const std::string& n) {
  if (n.empty() || !(std::isalpha(static_cast<unsigned char>(n[0])) || n[0] == '_')) return false;
  for (char c : n)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

void check_properties(const std::string& what, const char* element, long long count,
                      const std::vector<PlyProperty>& props) {
  std::set<std::string> seen = {"x", "y", "z", "vertex_indices"};
  for (const auto& p : props) {
    VFSD_CHECK(valid_name(p.name), what, ": ", element, " property name '", p.name,
               "' is not [A-Za-z_][A-Za-z0-9_]*");
    VFSD_CHECK(seen.insert(p.name).second, what, ": ", element, " property '", p.name, "' given twice (or reserved)");
    VFSD_CHECK(static_cast<long long>(p.values.size()) == count, what, ": ", element, " property '", p.name, "' has ",
               p.values.size(), " values for ", count, " ", element, "s");
    double lo = -std::numeric_limits<double>::max(), hi = std::numeric_limits<double>::max();
    bool integer = false;
    switch (p.type) {
      case PlyType::UChar: lo = 0, hi = 255, integer = true; break;
      case PlyType::Int: lo = std::numeric_limits<std::int32_t>::min(), hi = std::numeric_limits<std::int32_t>::max(), integer = true; break;
      case PlyType::Float: lo = -std::numeric_limits<float>::max(), hi = std::numeric_limits<float>::max(); break;
      case PlyType::Double: break;
    }
    for (std::size_t i = 0; i < p.values.size(); ++i) {
      const double v = p.values[i];
      VFSD_CHECK(std::isfinite(v), what, ": ", element, " property '", p.name, "': non-finite value ", v, " at ",
                 element, " ", i, "; nothing written");
      VFSD_CHECK(v >= lo && v <= hi && (!integer || v == std::floor(v)), what, ": ", element, " property '", p.name,
                 "': value ", v, " at ", element, " ", i, " does not fit its type ", ply_type_name(p.type));
    }
  }
}

template <class T>
void put(std::ostream& os, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  os.write(bytes, sizeof(T));
}

void put_value(std::ostream& os, PlyType type, double v) {
  switch (type) {
    case PlyType::UChar: put(os, static_cast<std::uint8_t>(v)); break;
    case PlyType::Int: put(os, static_cast<std::int32_t>(v)); break;
    case PlyType::Float: put(os, static_cast<float>(v)); break;
    case PlyType::Double: put(os, v); break;
  }
}

}  // namespace

void write_ply_with_properties(const std::filesystem::path& path, const Mesh& mesh,
                               const std::vector<PlyProperty>& vertex_properties,
                               const std::vector<PlyProperty>& face_properties) {
  const std::string what = path.string();
  const int nv = mesh.num_vertices(), nf = mesh.num_faces();
  for (int v = 0; v < nv; ++v)
    VFSD_CHECK(mesh.V.row(v).allFinite(), what, ": cannot write: vertex ", v, " has a non-finite coordinate");
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c)
      VFSD_CHECK(mesh.F(f, c) >= 0 && mesh.F(f, c) < nv, what, ": cannot write: face ", f, " has vertex index ",
                 mesh.F(f, c), " outside [0, ", nv, ")");
  check_properties(what, "vertex", nv, vertex_properties);
  check_properties(what, "face", nf, face_properties);
  write_file_atomically(
      path,
      [&](std::ostream& os) {
        os << "ply\nformat binary_little_endian 1.0\ncomment vfsd testbed (docs/design.md \"PLY quantities\")\n"
           << "element vertex " << nv << "\nproperty double x\nproperty double y\nproperty double z\n";
        for (const auto& p : vertex_properties) os << "property " << ply_type_name(p.type) << ' ' << p.name << '\n';
        os << "element face " << nf << "\nproperty list uchar int vertex_indices\n";
        for (const auto& p : face_properties) os << "property " << ply_type_name(p.type) << ' ' << p.name << '\n';
        os << "end_header\n";
        for (int v = 0; v < nv; ++v) {
          for (int c = 0; c < 3; ++c) put(os, mesh.V(v, c));
          for (const auto& p : vertex_properties) put_value(os, p.type, p.values[static_cast<std::size_t>(v)]);
        }
        for (int f = 0; f < nf; ++f) {
          put(os, std::uint8_t{3});
          for (int c = 0; c < 3; ++c) put(os, static_cast<std::int32_t>(mesh.F(f, c)));
          for (const auto& p : face_properties) put_value(os, p.type, p.values[static_cast<std::size_t>(f)]);
        }
      },
      /*binary=*/true);
}

}  // namespace vfsd
