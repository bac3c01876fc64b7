#include "mesh/builtin.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <string_view>
#include <map>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/errors.h"

namespace vfsd {

namespace {

constexpr double kMaxBuiltinVertices = 20'000'000.0;  // keeps a typo from exhausting memory

int resolved_cap_rings(const CylinderSettings& s) {
  if (s.cap_rings >= 0) return s.cap_rings;
  const double spacing = s.height / s.rings;
  return std::max(0, static_cast<int>(std::lround(s.radius / spacing)) - 1);
}

double cylinder_vertex_count(const CylinderSettings& s, int cap_rings) {
  return double(s.segments) * (double(s.rings) + 1.0) + 2.0 * (1.0 + double(s.segments) * cap_rings);
}

double box_vertex_count(const BoxSettings& s) {
  const double x = s.nx, y = s.ny, z = s.nz;
  return 2.0 * (x * y + y * z + z * x) + 2.0;
}

void check_cylinder(const CylinderSettings& s, const std::string& what) {
  VFSD_CHECK(std::isfinite(s.radius) && s.radius > 0, what, ": key 'radius': must be > 0, got ", s.radius);
  VFSD_CHECK(std::isfinite(s.height) && s.height > 0, what, ": key 'height': must be > 0, got ", s.height);
  VFSD_CHECK(s.segments >= 3, what, ": key 'segments': must be >= 3, got ", s.segments);
  VFSD_CHECK(s.rings >= 1, what, ": key 'rings': must be >= 1, got ", s.rings);
  VFSD_CHECK(s.cap_rings >= -1, what, ": key 'cap_rings': must be >= 0 (or -1 for automatic), got ",
             s.cap_rings);
  // The automatic cap ring count can itself be huge for a thin, long-radius cylinder.
  const double auto_rings = std::lround(s.radius / (s.height / s.rings)) - 1.0;
  VFSD_CHECK(s.cap_rings >= 0 || auto_rings < kMaxBuiltinVertices, what,
             ": key 'cap_rings': automatic value too large (radius/spacing = ", auto_rings + 1, ")");
  const int cap_rings = resolved_cap_rings(s);
  const double n = cylinder_vertex_count(s, cap_rings);
  const double side = double(s.segments) * (double(s.rings) + 1.0);
  // Name the key that contributes most, so the message points at the likely typo.
  VFSD_CHECK(n <= kMaxBuiltinVertices, what, ": key '", (n - side > side ? "cap_rings" : "segments"),
             "': cylinder would have ", n, " vertices (limit 20000000); lower segments, rings or cap_rings");
}

void check_box(const BoxSettings& s, const std::string& what) {
  VFSD_CHECK(std::isfinite(s.size_x) && s.size_x > 0, what, ": key 'size_x': must be > 0, got ", s.size_x);
  VFSD_CHECK(std::isfinite(s.size_y) && s.size_y > 0, what, ": key 'size_y': must be > 0, got ", s.size_y);
  VFSD_CHECK(std::isfinite(s.size_z) && s.size_z > 0, what, ": key 'size_z': must be > 0, got ", s.size_z);
  VFSD_CHECK(s.nx >= 1, what, ": key 'nx': must be >= 1, got ", s.nx);
  VFSD_CHECK(s.ny >= 1, what, ": key 'ny': must be >= 1, got ", s.ny);
  VFSD_CHECK(s.nz >= 1, what, ": key 'nz': must be >= 1, got ", s.nz);
  const double n = box_vertex_count(s);
  VFSD_CHECK(n <= kMaxBuiltinVertices, what, ": key 'nx': box would have ", n,
             " vertices (limit 20000000); lower nx, ny or nz");
}

}  // namespace

Mesh make_cylinder(const CylinderSettings& s) {
  check_cylinder(s, "cylinder");
  const int segs = s.segments;
  const int cap_rings = resolved_cap_rings(s);
  const int side_count = segs * (s.rings + 1);
  const int cap_count = 1 + segs * cap_rings;
  Mesh m;
  m.V.resize(side_count + 2 * cap_count, 3);
  const double step = 2.0 * std::numbers::pi / segs;
  for (int j = 0; j <= s.rings; ++j) {
    const double z = j * s.height / s.rings;
    for (int i = 0; i < segs; ++i)
      m.V.row(j * segs + i) << s.radius * std::cos(i * step), s.radius * std::sin(i * step), z;
  }
  // Cap layout: centre first, then rings from the inside out; index of ring m (1-based), corner i.
  const auto cap_base = [&](int cap) { return side_count + cap * cap_count; };
  for (int cap = 0; cap < 2; ++cap) {
    const double z = cap == 0 ? 0.0 : s.height;
    m.V.row(cap_base(cap)) << 0.0, 0.0, z;
    for (int r = 1; r <= cap_rings; ++r) {
      const double radius = s.radius * r / (cap_rings + 1);
      for (int i = 0; i < segs; ++i)
        m.V.row(cap_base(cap) + 1 + (r - 1) * segs + i) << radius * std::cos(i * step),
            radius * std::sin(i * step), z;
    }
  }

  std::vector<std::array<int, 3>> tris;
  tris.reserve(static_cast<std::size_t>(2 * segs * s.rings + 2 * segs * (2 * cap_rings + 1)));
  // Side quads (i,j) (i+1,j) (i+1,j+1) (i,j+1): CCW seen from outside since t × ez points outward.
  for (int j = 0; j < s.rings; ++j)
    for (int i = 0; i < segs; ++i) {
      const int a = j * segs + i, b = j * segs + (i + 1) % segs;
      const int c = b + segs, d = a + segs;
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  for (int cap = 0; cap < 2; ++cap) {
    const bool top = cap == 1;
    // ring(0) is the centre, ring(cap_rings + 1) is the side row at this cap.
    const auto ring = [&](int r, int i) {
      i %= segs;
      if (r == cap_rings + 1) return (top ? s.rings * segs : 0) + i;
      return cap_base(cap) + 1 + (r - 1) * segs + i;
    };
    const auto add = [&](int a, int b, int c) {
      // Seen from +z, (a, b, c) is counter-clockwise; the bottom cap faces -z, so flip it.
      if (top) tris.push_back({a, b, c});
      else tris.push_back({a, c, b});
    };
    const int centre = cap_base(cap);
    for (int i = 0; i < segs; ++i) add(centre, ring(1, i), ring(1, i + 1));
    for (int r = 1; r <= cap_rings; ++r)
      for (int i = 0; i < segs; ++i) {
        add(ring(r, i), ring(r + 1, i), ring(r + 1, i + 1));
        add(ring(r, i), ring(r + 1, i + 1), ring(r, i + 1));
      }
  }
  m.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t f = 0; f < tris.size(); ++f)
    m.F.row(static_cast<Eigen::Index>(f)) << tris[f][0], tris[f][1], tris[f][2];
  return m;
}

Mesh make_box(const BoxSettings& s) {
  check_box(s, "box");
  const std::array<int, 3> n{s.nx, s.ny, s.nz};
  const std::array<double, 3> size{s.size_x, s.size_y, s.size_z};
  // Lattice points on the surface get an index on first use, so edges and corners are shared.
  std::unordered_map<std::uint64_t, int> index_of;
  index_of.reserve(static_cast<std::size_t>(box_vertex_count(s)));
  std::vector<std::array<double, 3>> points;
  const auto vertex = [&](std::array<int, 3> p) {
    const std::uint64_t key = (std::uint64_t(p[0]) * (std::uint64_t(n[1]) + 1) + std::uint64_t(p[1])) *
                                  (std::uint64_t(n[2]) + 1) +
                              std::uint64_t(p[2]);
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(points.size()));
    if (inserted) {
      std::array<double, 3> x{};
      for (int a = 0; a < 3; ++a) x[a] = size[a] * p[a] / n[a];
      points.push_back(x);
    }
    return it->second;
  };
  std::vector<std::array<int, 3>> tris;
  for (int axis = 0; axis < 3; ++axis) {
    // (u, v, axis) right-handed: u × v = +axis, so (u, v)-CCW quads face +axis.
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      for (int j = 0; j < n[v]; ++j)
        for (int i = 0; i < n[u]; ++i) {
          const auto at = [&](int di, int dj) {
            std::array<int, 3> p{};
            p[axis] = side == 0 ? 0 : n[axis];
            p[u] = i + di;
            p[v] = j + dj;
            return vertex(p);
          };
          const int a = at(0, 0), b = at(1, 0), c = at(1, 1), d = at(0, 1);
          if (side == 1) {
            tris.push_back({a, b, c});
            tris.push_back({a, c, d});
          } else {
            tris.push_back({a, c, b});
            tris.push_back({a, d, c});
          }
        }
    }
  }
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) << points[i][0], points[i][1], points[i][2];
  m.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t f = 0; f < tris.size(); ++f)
    m.F.row(static_cast<Eigen::Index>(f)) << tris[f][0], tris[f][1], tris[f][2];
  return m;
}

namespace {

Mesh mesh_from_lists(const std::vector<std::array<double, 3>>& points, const std::vector<std::array<int, 3>>& tris) {
  Mesh m;
  m.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    m.V.row(static_cast<Eigen::Index>(i)) << points[i][0], points[i][1], points[i][2];
  m.F.resize(static_cast<Eigen::Index>(tris.size()), 3);
  for (std::size_t f = 0; f < tris.size(); ++f)
    m.F.row(static_cast<Eigen::Index>(f)) << tris[f][0], tris[f][1], tris[f][2];
  return m;
}

struct CapsuleLayout {
  int hemisphere_rows = 1;  // latitude steps pole → equator
  int cylinder_steps = 0;   // row steps along the cylindrical part
};

CapsuleLayout capsule_layout(const CapsuleSettings& s) {
  const double h = 2.0 * std::numbers::pi * s.radius / s.segments;
  CapsuleLayout l;
  l.hemisphere_rows = std::max(1, static_cast<int>(std::lround(0.5 * std::numbers::pi * s.radius / h)));
  l.cylinder_steps = s.length > 0 ? std::max(1, static_cast<int>(std::lround(s.length / h))) : 0;
  return l;
}

void check_capsule(const CapsuleSettings& s, const std::string& what) {
  VFSD_CHECK(std::isfinite(s.radius) && s.radius > 0, what, ": key 'radius': must be > 0, got ", s.radius);
  VFSD_CHECK(std::isfinite(s.length) && s.length >= 0, what, ": key 'length': must be >= 0, got ", s.length);
  VFSD_CHECK(s.segments >= 3, what, ": key 'segments': must be >= 3, got ", s.segments);
  VFSD_CHECK(s.segments <= 100000 && s.length / (2.0 * std::numbers::pi * s.radius / s.segments) < 1e6, what,
             ": key 'segments': capsule too large (limit 20000000 vertices)");
  const CapsuleLayout l = capsule_layout(s);
  const double rows = 2.0 * l.hemisphere_rows - 1.0 + l.cylinder_steps;
  VFSD_CHECK(rows * s.segments + 2.0 <= kMaxBuiltinVertices, what, ": key 'segments': capsule would have ",
             rows * s.segments + 2.0, " vertices (limit 20000000)");
}

struct CombCells {
  int nx, ny_spine, ny_teeth, nz, width, gap, margin;
  bool filled(int x, int y, int z) const {
    if (x < 0 || x >= nx || z < 0 || z >= nz || y >= ny_spine || y < -ny_teeth) return false;
    if (y >= 0) return true;
    if (x < margin || x >= nx - margin) return false;
    return (x - margin) % (width + gap) < width;
  }
};

CombCells comb_cells(const CombSettings& s) {
  const auto cells = [&](double v) { return static_cast<int>(std::lround(v * s.resolution)); };
  return {std::max(1, cells(s.length)),     std::max(1, cells(s.spine_height)), std::max(0, cells(s.tooth_length)),
          std::max(1, cells(s.thickness)),  std::max(1, cells(s.tooth_width)),  std::max(1, cells(s.tooth_gap)),
          std::max(0, cells(s.margin))};
}

void check_comb(const CombSettings& s, const std::string& what) {
  const std::pair<const char*, double> positive[] = {{"length", s.length},           {"spine_height", s.spine_height},
                                                     {"thickness", s.thickness},     {"tooth_width", s.tooth_width},
                                                     {"tooth_gap", s.tooth_gap}};
  for (const auto& [key, v] : positive)
    VFSD_CHECK(std::isfinite(v) && v > 0, what, ": key '", key, "': must be > 0, got ", v);
  VFSD_CHECK(std::isfinite(s.tooth_length) && s.tooth_length >= 0, what, ": key 'tooth_length': must be >= 0, got ",
             s.tooth_length);
  VFSD_CHECK(std::isfinite(s.margin) && s.margin >= 0, what, ": key 'margin': must be >= 0, got ", s.margin);
  VFSD_CHECK(s.resolution >= 1, what, ": key 'resolution': must be >= 1, got ", s.resolution);
  const double r = s.resolution;
  const double cells = (s.length * r + 1) * ((s.spine_height + s.tooth_length) * r + 1) * (s.thickness * r + 1);
  VFSD_CHECK(cells <= 1e9, what, ": key 'resolution': comb would have about ", cells,
             " lattice cells (limit 1e9); lower resolution");
  VFSD_CHECK(2.0 * std::max(0, static_cast<int>(std::lround(s.margin * r))) < std::lround(s.length * r), what,
             ": key 'margin': no room for teeth (2·margin ≥ length)");
}

}  // namespace

Mesh make_capsule(const CapsuleSettings& s) {
  check_capsule(s, "capsule");
  const CapsuleLayout l = capsule_layout(s);
  const int segs = s.segments;
  const double step = 2.0 * std::numbers::pi / segs;
  // Rows bottom → top as (z, ring radius).
  std::vector<std::pair<double, double>> rows;
  for (int k = 1; k <= l.hemisphere_rows; ++k) {
    const double phi = 0.5 * std::numbers::pi * k / l.hemisphere_rows;
    rows.emplace_back(s.radius - s.radius * std::cos(phi), s.radius * std::sin(phi));
  }
  for (int j = 1; j <= l.cylinder_steps; ++j) rows.emplace_back(s.radius + s.length * j / l.cylinder_steps, s.radius);
  for (int k = l.hemisphere_rows - 1; k >= 1; --k) {
    const double phi = 0.5 * std::numbers::pi * k / l.hemisphere_rows;
    rows.emplace_back(s.radius + s.length + s.radius * std::cos(phi), s.radius * std::sin(phi));
  }
  std::vector<std::array<double, 3>> points;
  points.push_back({0.0, 0.0, 0.0});
  for (const auto& [z, rho] : rows)
    for (int i = 0; i < segs; ++i) points.push_back({rho * std::cos(i * step), rho * std::sin(i * step), z});
  const int top = static_cast<int>(points.size());
  points.push_back({0.0, 0.0, s.length + 2.0 * s.radius});
  const auto at = [&](int row, int i) { return 1 + row * segs + (i % segs); };
  const int nrows = static_cast<int>(rows.size());
  std::vector<std::array<int, 3>> tris;
  for (int i = 0; i < segs; ++i) tris.push_back({0, at(0, i + 1), at(0, i)});
  for (int j = 0; j + 1 < nrows; ++j)
    for (int i = 0; i < segs; ++i) {
      const int a = at(j, i), b = at(j, i + 1), c = at(j + 1, i + 1), d = at(j + 1, i);
      tris.push_back({a, b, c});
      tris.push_back({a, c, d});
    }
  for (int i = 0; i < segs; ++i) tris.push_back({top, at(nrows - 1, i), at(nrows - 1, i + 1)});
  return mesh_from_lists(points, tris);
}

Mesh make_comb(const CombSettings& s) {
  check_comb(s, "comb");
  const CombCells c = comb_cells(s);
  const double h = 1.0 / s.resolution;
  const std::array<int, 3> lo{0, -c.ny_teeth, 0};
  const std::array<int, 3> n{c.nx + 1, c.ny_spine + c.ny_teeth + 1, c.nz + 1};
  std::unordered_map<std::uint64_t, int> index_of;
  std::vector<std::array<double, 3>> points;
  const auto vertex = [&](std::array<int, 3> p) {
    const std::uint64_t key = (std::uint64_t(p[0] - lo[0]) * std::uint64_t(n[1]) + std::uint64_t(p[1] - lo[1])) *
                                  std::uint64_t(n[2]) + std::uint64_t(p[2] - lo[2]);
    const auto [it, inserted] = index_of.emplace(key, static_cast<int>(points.size()));
    if (inserted) points.push_back({p[0] * h, p[1] * h, p[2] * h});
    return it->second;
  };
  std::vector<std::array<int, 3>> tris;
  for (int x = 0; x < c.nx; ++x)
    for (int y = -c.ny_teeth; y < c.ny_spine; ++y)
      for (int z = 0; z < c.nz; ++z) {
        if (!c.filled(x, y, z)) continue;
        const std::array<int, 3> cell{x, y, z};
        for (int axis = 0; axis < 3; ++axis)
          for (int dir = 0; dir < 2; ++dir) {
            std::array<int, 3> nb = cell;
            nb[axis] += dir == 0 ? -1 : 1;
            if (c.filled(nb[0], nb[1], nb[2])) continue;
            // Face quad at cell[axis] (+1 for dir 1); (u, v, axis) right-handed, CCW seen from +axis.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            std::array<int, 3> p0 = cell;
            p0[axis] += dir;
            std::array<int, 3> p1 = p0, p2 = p0, p3 = p0;
            p1[u] += 1;
            p2[u] += 1;
            p2[v] += 1;
            p3[v] += 1;
            const int a = vertex(p0), b = vertex(p1), cc = vertex(p2), d = vertex(p3);
            if (dir == 1) {
              tris.push_back({a, b, cc});
              tris.push_back({a, cc, d});
            } else {
              tris.push_back({a, cc, b});
              tris.push_back({a, d, cc});
            }
          }
      }
  return mesh_from_lists(points, tris);
}

bool is_builtin_spec(const std::string& spec) { return spec.rfind("builtin:", 0) == 0; }

namespace {

double parse_double(std::string_view text, const std::string& spec, std::string_view key) {
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  VFSD_CHECK(ec == std::errc() && end == text.data() + text.size() && std::isfinite(value), spec,
             ": key '", key, "': expected a finite number, got '", text, "'");
  return value;
}

int parse_int(std::string_view text, const std::string& spec, std::string_view key) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  VFSD_CHECK(ec == std::errc() && end == text.data() + text.size(), spec, ": key '", key,
             "': expected an integer, got '", text, "'");
  return value;
}

}  // namespace

namespace {

/// Parses and checks `spec`; builds the mesh only when `build` (check_builtin_spec() builds none).
Mesh builtin_mesh(const std::string& spec, bool build) {
  VFSD_CHECK(is_builtin_spec(spec), spec, ": not a builtin mesh spec (must start with 'builtin:')");
  const std::string_view body = std::string_view(spec).substr(8);
  const auto q = body.find('?');
  const std::string_view name = body.substr(0, q);
  const std::string_view query = q == std::string_view::npos ? std::string_view() : body.substr(q + 1);

  // Setters by key; each key may appear once.
  std::map<std::string, std::function<void(std::string_view)>> setters;
  CylinderSettings cyl;
  BoxSettings box;
  CapsuleSettings cap;
  CombSettings comb;
  if (name == "cylinder") {
    setters["radius"] = [&](std::string_view t) { cyl.radius = parse_double(t, spec, "radius"); };
    setters["height"] = [&](std::string_view t) { cyl.height = parse_double(t, spec, "height"); };
    setters["segments"] = [&](std::string_view t) { cyl.segments = parse_int(t, spec, "segments"); };
    setters["rings"] = [&](std::string_view t) { cyl.rings = parse_int(t, spec, "rings"); };
    setters["cap_rings"] = [&](std::string_view t) { cyl.cap_rings = parse_int(t, spec, "cap_rings"); };
  } else if (name == "box") {
    setters["size_x"] = [&](std::string_view t) { box.size_x = parse_double(t, spec, "size_x"); };
    setters["size_y"] = [&](std::string_view t) { box.size_y = parse_double(t, spec, "size_y"); };
    setters["size_z"] = [&](std::string_view t) { box.size_z = parse_double(t, spec, "size_z"); };
    setters["nx"] = [&](std::string_view t) { box.nx = parse_int(t, spec, "nx"); };
    setters["ny"] = [&](std::string_view t) { box.ny = parse_int(t, spec, "ny"); };
    setters["nz"] = [&](std::string_view t) { box.nz = parse_int(t, spec, "nz"); };
  } else if (name == "capsule") {
    setters["radius"] = [&](std::string_view t) { cap.radius = parse_double(t, spec, "radius"); };
    setters["length"] = [&](std::string_view t) { cap.length = parse_double(t, spec, "length"); };
    setters["segments"] = [&](std::string_view t) { cap.segments = parse_int(t, spec, "segments"); };
  } else if (name == "comb") {
    setters["length"] = [&](std::string_view t) { comb.length = parse_double(t, spec, "length"); };
    setters["spine_height"] = [&](std::string_view t) { comb.spine_height = parse_double(t, spec, "spine_height"); };
    setters["thickness"] = [&](std::string_view t) { comb.thickness = parse_double(t, spec, "thickness"); };
    setters["tooth_length"] = [&](std::string_view t) { comb.tooth_length = parse_double(t, spec, "tooth_length"); };
    setters["tooth_width"] = [&](std::string_view t) { comb.tooth_width = parse_double(t, spec, "tooth_width"); };
    setters["tooth_gap"] = [&](std::string_view t) { comb.tooth_gap = parse_double(t, spec, "tooth_gap"); };
    setters["margin"] = [&](std::string_view t) { comb.margin = parse_double(t, spec, "margin"); };
    setters["resolution"] = [&](std::string_view t) { comb.resolution = parse_int(t, spec, "resolution"); };
  } else {
    VFSD_THROW(InvalidInput, spec, ": unknown builtin mesh '", name, "' (known: cylinder, box, capsule, comb)");
  }

  std::vector<std::string> seen;
  std::size_t pos = 0;
  while (pos < query.size()) {
    auto amp = query.find('&', pos);
    if (amp == std::string_view::npos) amp = query.size();
    const std::string_view item = query.substr(pos, amp - pos);
    pos = amp + 1;
    if (item.empty()) continue;  // tolerate "a=1&&b=2" and a trailing '&'
    const auto eq = item.find('=');
    const std::string key(item.substr(0, eq));
    VFSD_CHECK(eq != std::string_view::npos, spec, ": key '", key, "': missing '=value'");
    const auto it = setters.find(key);
    if (it == setters.end()) {
      std::string known;
      for (const auto& [k, _] : setters) known += (known.empty() ? "" : ", ") + k;
      VFSD_THROW(InvalidInput, spec, ": key '", key, "': unknown key for builtin:", name, " (known: ", known, ")");
    }
    VFSD_CHECK(std::find(seen.begin(), seen.end(), key) == seen.end(), spec, ": key '", key,
               "': given twice");
    seen.push_back(key);
    it->second(item.substr(eq + 1));
  }

  if (name == "cylinder") {
    check_cylinder(cyl, spec);
    return build ? make_cylinder(cyl) : Mesh{};
  }
  if (name == "capsule") {
    check_capsule(cap, spec);
    return build ? make_capsule(cap) : Mesh{};
  }
  if (name == "comb") {
    check_comb(comb, spec);
    return build ? make_comb(comb) : Mesh{};
  }
  check_box(box, spec);
  return build ? make_box(box) : Mesh{};
}

}  // namespace

Mesh make_builtin_mesh(const std::string& spec) { return builtin_mesh(spec, true); }

void check_builtin_spec(const std::string& spec) { builtin_mesh(spec, false); }

}  // namespace vfsd
