// The only translation unit of the mesh module that includes CGAL (docs/design.md: heavy headers stay in few
// TUs). Files are read fully into memory first so that sizes can be checked before CGAL allocates.
#include "mesh/io.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <CGAL/IO/OBJ.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/IO/PLY.h>
#include <CGAL/IO/STL.h>
#include <CGAL/Simple_cartesian.h>

#include "core/atomic_file.h"
#include "core/errors.h"
#include "mesh/builtin.h"
#include "mesh/validate.h"

namespace vfsd {

namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;

enum class Format { Off, Obj, Ply, Stl };

/// Far beyond any real polygon; stops a corrupt corner count from allocating gigabytes.
constexpr std::size_t kMaxPolygonCorners = std::size_t{1} << 20;

struct PolygonTooLarge {
  std::size_t corners;
};

/// CGAL's readers size polygons from counts in the file (CGAL::internal::resize calls resize()):
/// this vector refuses absurd sizes instead of allocating them.
struct Polygon : std::vector<std::size_t> {
  using std::vector<std::size_t>::vector;
  void resize(std::size_t n) {
    if (n > kMaxPolygonCorners) throw PolygonTooLarge{n};
    std::vector<std::size_t>::resize(n);
  }
};

std::optional<Format> format_of(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".off") return Format::Off;
  if (ext == ".obj") return Format::Obj;
  if (ext == ".ply") return Format::Ply;
  if (ext == ".stl") return Format::Stl;
  return std::nullopt;
}

const char* format_name(Format f) {
  switch (f) {
    case Format::Off: return "OFF";
    case Format::Obj: return "OBJ";
    case Format::Ply: return "PLY";
    case Format::Stl: return "STL";
  }
  return "?";
}

Format require_format(const std::filesystem::path& path) {
  const auto f = format_of(path);
  VFSD_CHECK(f.has_value(), path.string(), ": unknown mesh extension '", path.extension().string(),
             "' (supported: .off .obj .ply .stl)");
  return *f;
}

std::string read_all(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    VFSD_THROW(IoError, path.string(), ": cannot open: is a directory");
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) VFSD_THROW(IoError, path.string(), ": cannot open: ", std::strerror(errno));
  std::string data;
  char buffer[1 << 16];
  std::size_t n = 0;
  while ((n = std::fread(buffer, 1, sizeof buffer, file)) > 0) data.append(buffer, n);
  const bool failed = std::ferror(file) != 0;
  const int err = errno;
  std::fclose(file);
  if (failed) VFSD_THROW(IoError, path.string(), ": read failed: ", std::strerror(err));
  return data;
}

/// One line of text: CGAL's exception messages span several lines.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  std::replace(s.begin(), s.end(), '\r', ' ');
  return s;
}

// ---- OFF guards and diagnostics -------------------------------------------------------------------

/// How CGAL's OFF header parser will be kept safe: it converts (#V + #F + 10)·2.1 and 2·#E to int
/// (File_header_OFF_impl.h), undefined behaviour for large counts, and reads odd headers ("OFF-BINARY",
/// "OFF BINARY\0...") in ways hard to predict (all found by fuzzing, issue 9; tests/fuzz/regressions/
/// mesh_reader/). So CGAL sees only binary files whose first line is exactly "[ST][C][N][4]OFF BINARY"
/// and whose three counts are bounded; everything else is ASCII, read by read_ascii_off, or refused.
enum class OffKind { Ascii, Binary, BadBinary };

OffKind classify_off(const std::string& data, std::size_t& body) {
  std::size_t pos = 0;
  for (;;) {  // whitespace and '#' comment lines
    while (pos < data.size() && std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    if (pos < data.size() && data[pos] == '#') {
      while (pos < data.size() && data[pos] != '\n') ++pos;
      continue;
    }
    break;
  }
  const std::size_t eol = data.find('\n', pos);
  const std::string line = data.substr(pos, eol == std::string::npos ? std::string::npos : eol - pos);
  if (line.find("BINARY") == std::string::npos) return OffKind::Ascii;
  std::istringstream ls(line);
  std::string keyword, binary, extra;
  ls >> keyword >> binary;
  static const std::regex kBinaryKeyword("(ST)?C?N?4?OFF");
  if (eol == std::string::npos || binary != "BINARY" || (ls >> extra) || !std::regex_match(keyword, kBinaryKeyword))
    return OffKind::BadBinary;
  body = eol + 1;
  return OffKind::Binary;
}

/// Bounds the three big-endian counts of a binary OFF body before CGAL's header parser reads them.
void guard_binary_off_counts(const std::string& data, std::size_t body, const std::string& what) {
  VFSD_CHECK(body + 12 <= data.size(), what, ": malformed OFF file: truncated: binary header has no counts");
  const auto be32 = [&](std::size_t at) {
    std::uint32_t v = 0;
    for (int b = 0; b < 4; ++b) v = (v << 8) | static_cast<unsigned char>(data[at + static_cast<std::size_t>(b)]);
    return static_cast<long long>(static_cast<std::int32_t>(v));
  };
  const long long nv = be32(body), nf = be32(body + 4), ne = be32(body + 8);
  VFSD_CHECK(nv >= 0 && nf >= 0 && ne >= 0, what, ": malformed OFF header: negative count (", nv, " vertices, ", nf,
             " faces, ", ne, " edges)");
  const double need = 12.0 * static_cast<double>(nv) + 4.0 * static_cast<double>(nf);
  VFSD_CHECK(need <= static_cast<double>(data.size()) + 1.0 && ne <= (1LL << 29), what, ": OFF header announces ", nv,
             " vertices, ", nf, " faces and ", ne, " edges, more than the ", data.size(), " bytes of the file can hold");
}

/// Rejects a header that announces more elements than the file could hold, before CGAL allocates
/// one entry per announced vertex and face.
void guard_off_header(const std::string& data, const std::string& what) {
  std::istringstream is(data);
  CGAL::File_header_OFF header(false);
  is >> header;
  VFSD_CHECK(!is.fail(), what, ": malformed OFF header");
  const double nv = static_cast<double>(header.size_of_vertices());
  const double nf = static_cast<double>(header.size_of_facets());
  // Smallest encodings: ASCII "0 0 0\n" (≥ 5 bytes) and "3 a b c" (≥ 2 bytes counted generously);
  // binary: 3 floats per vertex, at least one int per face.
  const double need = header.binary() ? 12.0 * nv + 4.0 * nf : 5.0 * nv + 2.0 * nf;
  VFSD_CHECK(need <= static_cast<double>(data.size()) + 1.0, what, ": OFF header announces ",
             header.size_of_vertices(), " vertices and ", header.size_of_facets(), " faces, more than the ",
             data.size(), " bytes of the file can hold");
}

std::vector<std::vector<std::string>> off_content_lines(const std::string& data) {
  std::vector<std::vector<std::string>> lines;
  std::istringstream is(data);
  std::string line;
  while (std::getline(is, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    std::vector<std::string> tokens;
    std::string tok;
    while (ls >> tok) tokens.push_back(tok);
    if (!tokens.empty()) lines.push_back(std::move(tokens));
  }
  return lines;
}

bool parse_double_token(const std::string& tok, double& value) {
  char* end = nullptr;
  value = std::strtod(tok.c_str(), &end);
  return end != tok.c_str() && *end == '\0';
}

bool parse_long_token(const std::string& tok, long long& value) {
  char* end = nullptr;
  errno = 0;
  value = std::strtoll(tok.c_str(), &end, 10);
  return end != tok.c_str() && *end == '\0' && errno == 0;
}

/// Explains why CGAL rejected an ASCII OFF file (CGAL only says "failed"). Returns "" if it cannot tell.
std::string diagnose_ascii_off(const std::string& data) {
  const auto lines = off_content_lines(data);
  if (lines.empty()) return "no content";
  std::size_t row = 0;
  std::vector<std::string> counts = lines[0];
  if (counts[0].find("OFF") != std::string::npos) {
    counts.erase(counts.begin());
    if (counts.empty()) {
      if (lines.size() < 2) return "truncated: missing the vertex/face count line";
      counts = lines[1];
      row = 2;
    } else {
      row = 1;
    }
  } else {
    row = 1;
  }
  long long nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_long_token(counts[0], nv) || !parse_long_token(counts[1], nf) || nv < 0 ||
      nf < 0)
    return "malformed header: expected vertex and face counts";
  for (long long v = 0; v < nv; ++v, ++row) {
    if (row >= lines.size())
      return detail::concat("truncated: header announces ", nv, " vertices and ", nf, " faces, file ends after ",
                            v, " vertices");
    if (lines[row].size() < 3) return detail::concat("vertex ", v, ": expected 3 coordinates");
    for (int c = 0; c < 3; ++c) {
      double x = 0.0;
      if (!parse_double_token(lines[row][c], x))
        return detail::concat("vertex ", v, ": cannot parse coordinate '", lines[row][c], "'");
      if (!std::isfinite(x))
        return detail::concat("vertex ", v, ": coordinate '", lines[row][c], "' is not a finite number");
    }
  }
  for (long long f = 0; f < nf; ++f, ++row) {
    if (row >= lines.size())
      return detail::concat("truncated: header announces ", nf, " faces, file ends after ", f, " faces");
    long long n = 0;
    if (!parse_long_token(lines[row][0], n) || n < 0)
      return detail::concat("face ", f, ": cannot parse corner count '", lines[row][0], "'");
    if (static_cast<long long>(lines[row].size()) < n + 1)
      return detail::concat("face ", f, ": announces ", n, " corners, lists ", lines[row].size() - 1);
    for (long long j = 1; j <= n; ++j) {
      long long id = 0;
      if (!parse_long_token(lines[row][static_cast<std::size_t>(j)], id))
        return detail::concat("face ", f, ": cannot parse vertex index '", lines[row][static_cast<std::size_t>(j)],
                              "'");
      if (id < 0 || id >= nv)
        return detail::concat("face ", f, ": vertex index ", id, " out of range [0, ", nv, ")");
    }
  }
  return "";
}

/// Reads an ASCII OFF file ([ST][C][N][4][n]OFF header, or none) line by line, as CGAL does, into a
/// soup; returns "" on success, else why it is malformed. Replaces CGAL's ASCII OFF reader, which reads
/// past the end of its per-line buffer when a COFF vertex or face line has fewer numbers than the colour
/// layout implies (heap-buffer-overflow in File_scanner_OFF::scan_color, found by fuzzing, issue 9;
/// tests/fuzz/regressions/mesh_reader/) and casts unchecked doubles to indices. Only positions and
/// face corners are kept: normals, colours and texture coordinates are skipped.
std::string read_ascii_off(const std::string& data, std::vector<Point>& points, std::vector<Polygon>& polygons) {
  const auto lines = off_content_lines(data);
  if (lines.empty()) return "no content";
  std::size_t row = 0;
  std::vector<std::string> header;  // the numbers of the header: [dimension] nv nf [ne]
  bool homogeneous = false, ndim = false;
  const std::string& first = lines[0][0];
  const auto off_at = first.find("OFF");
  if (off_at != std::string::npos) {
    std::string prefix = first.substr(0, off_at);
    if (off_at + 3 != first.size()) return "malformed header keyword '" + first + "'";
    if (prefix.rfind("ST", 0) == 0) prefix.erase(0, 2);
    for (char flag : {'C', 'N', '4', 'n'})
      if (!prefix.empty() && prefix[0] == flag) {
        if (flag == '4') homogeneous = true;
        if (flag == 'n') ndim = true;
        prefix.erase(0, 1);
      }
    if (!prefix.empty()) return "malformed header keyword '" + first + "'";
    header.assign(lines[0].begin() + 1, lines[0].end());
    row = 1;
  }
  const std::size_t need = ndim ? 3 : 2;
  while (header.size() < need && row < lines.size()) {
    header.insert(header.end(), lines[row].begin(), lines[row].end());
    ++row;
  }
  if (header.size() < need) return "truncated: missing the vertex/face count line";
  std::size_t h = 0;
  if (ndim) {
    long long dim = 0;
    if (!parse_long_token(header[h++], dim) || dim != 3)
      return "unsupported dimension '" + header[0] + "' (only 3D meshes are read)";
  }
  long long nv = 0, nf = 0;
  if (!parse_long_token(header[h], nv) || !parse_long_token(header[h + 1], nf) || nv < 0 || nf < 0)
    return "malformed header: expected vertex and face counts";
  if (static_cast<unsigned long long>(nv) > lines.size() || static_cast<unsigned long long>(nf) > lines.size())
    return detail::concat("header announces ", nv, " vertices and ", nf, " faces, more than the ", lines.size(),
                          " lines of the file can hold");
  const int coords = homogeneous ? 4 : 3;
  points.reserve(static_cast<std::size_t>(nv));
  for (long long v = 0; v < nv; ++v, ++row) {
    if (row >= lines.size())
      return detail::concat("truncated: header announces ", nv, " vertices and ", nf, " faces, file ends after ",
                            v, " vertices");
    const auto& tok = lines[row];
    if (static_cast<int>(tok.size()) < coords) return detail::concat("vertex ", v, ": expected ", coords, " coordinates");
    double x[4] = {0, 0, 0, 1};
    for (int c = 0; c < coords; ++c) {
      if (!parse_double_token(tok[static_cast<std::size_t>(c)], x[c]))
        return detail::concat("vertex ", v, ": cannot parse coordinate '", tok[static_cast<std::size_t>(c)], "'");
      if (!std::isfinite(x[c]))
        return detail::concat("vertex ", v, ": coordinate '", tok[static_cast<std::size_t>(c)], "' is not a finite number");
    }
    if (x[3] == 0.0) return detail::concat("vertex ", v, ": homogeneous coordinate w is 0");
    points.emplace_back(x[0] / x[3], x[1] / x[3], x[2] / x[3]);
  }
  polygons.reserve(static_cast<std::size_t>(nf));
  for (long long f = 0; f < nf; ++f, ++row) {
    if (row >= lines.size())
      return detail::concat("truncated: header announces ", nf, " faces, file ends after ", f, " faces");
    const auto& tok = lines[row];
    long long n = 0;
    if (!parse_long_token(tok[0], n) || n < 0)
      return detail::concat("face ", f, ": cannot parse corner count '", tok[0], "'");
    if (static_cast<unsigned long long>(n) > kMaxPolygonCorners || static_cast<long long>(tok.size()) < n + 1)
      return detail::concat("face ", f, ": announces ", n, " corners, lists ", tok.size() - 1);
    Polygon poly;
    poly.reserve(static_cast<std::size_t>(n));
    for (long long j = 1; j <= n; ++j) {
      long long id = 0;
      if (!parse_long_token(tok[static_cast<std::size_t>(j)], id))
        return detail::concat("face ", f, ": cannot parse vertex index '", tok[static_cast<std::size_t>(j)], "'");
      if (id < 0 || id >= nv) return detail::concat("face ", f, ": vertex index ", id, " out of range [0, ", nv, ")");
      poly.push_back(static_cast<std::size_t>(id));
    }
    polygons.push_back(std::move(poly));
  }
  return "";
}

bool looks_binary_off(const std::string& data) {
  std::istringstream is(data);
  CGAL::File_header_OFF header(false);
  is >> header;
  return !is.fail() && header.binary();
}

// ---- PLY guard ---------------------------------------------------------------------------------------

/// One property of a PLY element: a scalar (value_size bytes) or a list (count, then values).
struct PlyProperty {
  bool list = false;
  int count_size = 0;  // list only
  int value_size = 0;
  bool count_signed = false;
};

struct PlyElement {
  std::string name;
  unsigned long long count = 0;
  std::vector<PlyProperty> properties;
};

struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // offset of the first byte after end_header
};

/// Bytes of a PLY scalar type, 0 for an unknown name.
int ply_type_size(const std::string& t) {
  if (t == "char" || t == "int8" || t == "uchar" || t == "uint8") return 1;
  if (t == "short" || t == "int16" || t == "ushort" || t == "uint16") return 2;
  if (t == "int" || t == "int32" || t == "uint" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

/// Parses the rest of a `property` header line into the last element; returns why it is refused or "".
std::string parse_ply_property(const std::string& line, std::istringstream& ls, std::vector<PlyElement>& elements) {
  if (elements.empty()) return "property before any element";
  PlyProperty p;
  std::string type;
  ls >> type;
  if (type == "list") {
    std::string count_type, value_type;
    ls >> count_type >> value_type;
    p.list = true;
    p.count_size = ply_type_size(count_type);
    p.value_size = ply_type_size(value_type);
    p.count_signed = count_type == "char" || count_type == "int8" || count_type == "short" ||
                     count_type == "int16" || count_type == "int" || count_type == "int32";
    if (p.count_size == 0 || p.value_size == 0 || count_type == "float" || count_type == "float32" ||
        count_type == "double" || count_type == "float64")
      return "unsupported list types in '" + line + "'";
  } else {
    p.value_size = ply_type_size(type);
    if (p.value_size == 0) return "unknown property type in '" + line + "'";
    // CGAL reads vertex coordinates only as float or double (an integer x is a null dereference in
    // PLY_element::assign; found by fuzzing, issue 9).
    std::string name;
    ls >> name;
    if (elements.back().name == "vertex" && (name == "x" || name == "y" || name == "z") && type != "float" &&
        type != "float32" && type != "double" && type != "float64")
      return "vertex property '" + name + "' must be float or double, got '" + type + "'";
  }
  elements.back().properties.push_back(p);
  return "";
}

/// Parses the header up to end_header (format, elements, properties) and its format; returns why it is
/// refused or "".
std::string parse_ply_header(const std::string& data, PlyHeader& header) {
  std::istringstream is(data);
  std::string line;
  if (!std::getline(is, line) || line.rfind("ply", 0) != 0) return "missing 'ply' magic line";
  bool ended = false;
  while (std::getline(is, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word) || word == "comment" || word == "obj_info") continue;
    if (word == "end_header") {
      ended = true;
      break;
    }
    if (word == "format") {
      ls >> header.format;
    } else if (word == "element") {
      PlyElement e;
      std::string count;
      if (!(ls >> e.name >> count)) return "malformed element line '" + line + "'";
      char* end = nullptr;
      errno = 0;
      e.count = std::strtoull(count.c_str(), &end, 10);
      if (*end != '\0' || errno != 0 || count[0] == '-') return "malformed element count '" + count + "'";
      header.elements.push_back(e);
    } else if (word == "property") {
      const std::string why = parse_ply_property(line, ls, header.elements);
      if (!why.empty()) return why;
    } else {
      return "unknown header line '" + line + "'";
    }
  }
  if (!ended) return "header has no 'end_header'";
  if (header.format != "ascii" && header.format != "binary_little_endian" && header.format != "binary_big_endian")
    return "unknown format '" + header.format + "'";
  header.body = static_cast<std::size_t>(is.tellg() < 0 ? data.size() : std::size_t(is.tellg()));
  return "";
}

/// Walks the ASCII body token by token; returns why it does not fit or "".
std::string walk_ply_ascii_body(const std::string& data, const PlyHeader& header, double remaining_bytes) {
  std::istringstream body_stream(data.substr(std::min(header.body, data.size())));
  std::string tok;
  for (const PlyElement& e : header.elements)
    for (unsigned long long i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) {
        if (!(body_stream >> tok)) return detail::concat("truncated in element '", e.name, "' ", i);
        if (!p.list) continue;
        char* end = nullptr;
        const double n = std::strtod(tok.c_str(), &end);
        if (*end != '\0' || !(n >= 0) || n != std::floor(n) || n > remaining_bytes)
          return detail::concat("element '", e.name, "' ", i, ": bad list size '", tok, "'");
        for (double k = 0; k < n; ++k)
          if (!(body_stream >> tok)) return detail::concat("truncated in element '", e.name, "' ", i);
      }
  return "";
}

/// Walks the binary body byte by byte (list counts read in the file's byte order); returns why it does
/// not fit or "".
std::string walk_ply_binary_body(const std::string& data, const PlyHeader& header, bool little) {
  std::size_t pos = header.body;
  const auto read_count = [&](const PlyProperty& p, double& n) {
    if (pos + static_cast<std::size_t>(p.count_size) > data.size()) return false;
    unsigned long long v = 0;
    for (int b = 0; b < p.count_size; ++b) {
      const auto at = pos + static_cast<std::size_t>(little ? b : p.count_size - 1 - b);
      const auto byte = static_cast<unsigned char>(data[at]);
      v |= static_cast<unsigned long long>(byte) << (8 * b);
    }
    pos += static_cast<std::size_t>(p.count_size);
    const bool negative = p.count_signed && (v >> (8 * p.count_size - 1)) != 0;
    n = negative ? -1.0 : static_cast<double>(v);
    return true;
  };
  for (const PlyElement& e : header.elements)
    for (unsigned long long i = 0; i < e.count; ++i)
      for (const PlyProperty& p : e.properties) {
        double n = 1.0;
        if (p.list && !read_count(p, n)) return detail::concat("truncated in element '", e.name, "' ", i);
        if (n < 0) return detail::concat("element '", e.name, "' ", i, ": negative list size");
        const double bytes = n * p.value_size;
        if (static_cast<double>(pos) + bytes > static_cast<double>(data.size()))
          return detail::concat("truncated in element '", e.name, "' ", i);
        pos += static_cast<std::size_t>(bytes);
      }
  return "";
}

/// Walks the PLY body once (tokens for ASCII, bytes for binary) to check that every element and every
/// list fits in the file. CGAL's reader resizes lists to the count found in the file, so a corrupt
/// count would otherwise allocate (and loop over) billions of entries. Returns "" when the layout fits.
std::string check_ply_layout(const std::string& data) {
  PlyHeader header;
  const std::string why = parse_ply_header(data, header);
  if (!why.empty()) return why;
  const bool ascii = header.format == "ascii";
  const double remaining_bytes = static_cast<double>(data.size() - std::min(header.body, data.size()));
  // Every item needs at least one token (ASCII: ≥ 2 bytes) or its scalar bytes (binary): bound counts
  // before walking, so the walk itself is bounded by the file size.
  for (const PlyElement& e : header.elements) {
    double item_bytes = ascii ? 2.0 * std::max<std::size_t>(e.properties.size(), 1) : 0.0;
    if (!ascii)
      for (const PlyProperty& p : e.properties) item_bytes += p.list ? p.count_size : p.value_size;
    if (static_cast<double>(e.count) * std::max(item_bytes, 1.0) > remaining_bytes + 1.0)
      return detail::concat("header announces ", e.count, " '", e.name, "' elements, more than the file can hold");
  }
  if (ascii) return walk_ply_ascii_body(data, header, remaining_bytes);
  return walk_ply_binary_body(data, header, header.format == "binary_little_endian");
}

// ---- reading --------------------------------------------------------------------------------------

bool cgal_read(Format format, const std::string& data, std::vector<Point>& points,
               std::vector<Polygon>& polygons) {
  std::istringstream is(data, std::ios::in | std::ios::binary);
  const auto np = CGAL::parameters::verbose(false);
  switch (format) {
    case Format::Off: return CGAL::IO::read_OFF(is, points, polygons, np);
    case Format::Obj: return CGAL::IO::read_OBJ(is, points, polygons, np);
    case Format::Ply:
      CGAL::IO::set_mode(is, CGAL::IO::BINARY);
      return CGAL::IO::read_PLY(is, points, polygons, np);
    case Format::Stl: {
      // STL stores triangles with their own corners; CGAL's reader merges exactly equal points
      // (std::map on the coordinates), so shared vertices come back shared and the mesh connected.
      CGAL::IO::set_mode(is, CGAL::IO::BINARY);
      return CGAL::IO::read_STL(is, points, polygons, np.use_binary_mode(true));
    }
  }
  return false;
}

Mesh soup_to_mesh(const std::vector<Point>& points, const std::vector<Polygon>& polygons,
                  const std::string& what) {
  Mesh mesh;
  mesh.V.resize(static_cast<Eigen::Index>(points.size()), 3);
  for (std::size_t i = 0; i < points.size(); ++i)
    mesh.V.row(static_cast<Eigen::Index>(i)) << points[i].x(), points[i].y(), points[i].z();
  std::size_t triangles = 0;
  for (std::size_t f = 0; f < polygons.size(); ++f) {
    VFSD_CHECK(polygons[f].size() >= 3, what, ": face ", f, " has ", polygons[f].size(),
               " corners, need at least 3");
    for (std::size_t id : polygons[f])
      VFSD_CHECK(id < points.size(), what, ": face ", f, ": vertex index ", id, " out of range [0, ",
                 points.size(), ")");
    triangles += polygons[f].size() - 2;
  }
  VFSD_CHECK(triangles <= static_cast<std::size_t>(std::numeric_limits<int>::max()) &&
                 points.size() <= static_cast<std::size_t>(std::numeric_limits<int>::max()),
             what, ": mesh too large for 32-bit indices");
  mesh.F.resize(static_cast<Eigen::Index>(triangles), 3);
  Eigen::Index row = 0;
  for (const auto& poly : polygons)
    for (std::size_t j = 1; j + 1 < poly.size(); ++j)  // fan around the first corner
      mesh.F.row(row++) << static_cast<int>(poly[0]), static_cast<int>(poly[j]), static_cast<int>(poly[j + 1]);
  return mesh;
}

// ---- writing --------------------------------------------------------------------------------------

void check_writable(const std::filesystem::path& path, const Mesh& mesh) {
  const std::string what = path.string();
  for (int v = 0; v < mesh.num_vertices(); ++v)
    VFSD_CHECK(mesh.V.row(v).allFinite(), what, ": cannot write: vertex ", v, " has a non-finite coordinate");
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c)
      VFSD_CHECK(mesh.F(f, c) >= 0 && mesh.F(f, c) < mesh.num_vertices(), what, ": cannot write: face ", f,
                 " has vertex index ", mesh.F(f, c), " outside [0, ", mesh.num_vertices(), ")");
}

}  // namespace

bool is_supported_mesh_extension(const std::filesystem::path& path) { return format_of(path).has_value(); }

Mesh read_mesh(const std::filesystem::path& path) {
  const std::string what = path.string();
  const Format format = require_format(path);
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    VFSD_THROW(IoError, what, ": cannot open: No such file or directory");
  const std::string data = read_all(path);
  VFSD_CHECK(std::any_of(data.begin(), data.end(), [](unsigned char c) { return !std::isspace(c); }), what,
             ": empty file");

  std::vector<Point> points;
  std::vector<Polygon> polygons;
  bool ok = false;
  try {
    std::size_t off_body = 0;
    const OffKind off_kind = format == Format::Off ? classify_off(data, off_body) : OffKind::Ascii;
    VFSD_CHECK(off_kind != OffKind::BadBinary, what,
               ": malformed OFF header: a binary header must be the line '[ST][C][N][4]OFF BINARY'");
    if (format == Format::Off && off_kind == OffKind::Binary) {
      guard_binary_off_counts(data, off_body, what);
      guard_off_header(data, what);
    }
    if (format == Format::Ply) {
      const std::string why = check_ply_layout(data);
      VFSD_CHECK(why.empty(), what, ": malformed PLY file: ", why);
    }
    if (format == Format::Off && off_kind == OffKind::Ascii) {
      const std::string why = read_ascii_off(data, points, polygons);
      VFSD_CHECK(why.empty(), what, ": malformed OFF file: ", why);
      ok = true;
    } else {
      ok = cgal_read(format, data, points, polygons);
    }
  } catch (const InvalidInput&) {
    throw;
  } catch (const PolygonTooLarge& e) {
    std::string why;
    if (format == Format::Off && !looks_binary_off(data)) why = diagnose_ascii_off(data);
    if (why.empty()) why = detail::concat("a face announces ", e.corners, " corners");
    VFSD_THROW(InvalidInput, what, ": malformed ", format_name(format), " file: ", why);
  } catch (const std::bad_alloc&) {
    VFSD_THROW(InvalidInput, what, ": malformed ", format_name(format),
               " file: announced sizes exceed available memory");
  } catch (const std::exception& e) {
    VFSD_THROW(InvalidInput, what, ": malformed ", format_name(format), " file: ", one_line(e.what()));
  }
  if (!ok) {
    std::string why;
    if (format == Format::Off && !looks_binary_off(data)) why = diagnose_ascii_off(data);
    if (why.empty() && points.empty() && polygons.empty() && format == Format::Obj)
      why = "no vertices or faces could be read";
    if (why.empty()) why = "the reader could not parse it (truncated or corrupt?)";
    VFSD_THROW(InvalidInput, what, ": malformed ", format_name(format), " file: ", why);
  }
  VFSD_CHECK(!points.empty() && !polygons.empty(), what, ": empty mesh (", points.size(), " vertices, ",
             polygons.size(), " faces)");
  Mesh mesh = soup_to_mesh(points, polygons, what);
  validate_mesh(mesh, what);
  return mesh;
}

Mesh load_mesh(const std::string& spec) { return is_builtin_spec(spec) ? make_builtin_mesh(spec) : read_mesh(spec); }

void write_mesh(const std::filesystem::path& path, const Mesh& mesh) {
  const Format format = require_format(path);
  check_writable(path, mesh);
  std::vector<Point> points;
  points.reserve(static_cast<std::size_t>(mesh.num_vertices()));
  for (int v = 0; v < mesh.num_vertices(); ++v) points.emplace_back(mesh.V(v, 0), mesh.V(v, 1), mesh.V(v, 2));
  std::vector<std::array<std::size_t, 3>> triangles(static_cast<std::size_t>(mesh.num_faces()));
  for (int f = 0; f < mesh.num_faces(); ++f)
    for (int c = 0; c < 3; ++c) triangles[static_cast<std::size_t>(f)][c] = static_cast<std::size_t>(mesh.F(f, c));

  const std::string what = path.string();
  write_file_atomically(
      path,
      [&](std::ostream& os) {
        const auto np = CGAL::parameters::stream_precision(17);
        bool ok = false;
        switch (format) {
          case Format::Off: ok = CGAL::IO::write_OFF(os, points, triangles, np); break;
          case Format::Obj: ok = CGAL::IO::write_OBJ(os, points, triangles, np); break;
          case Format::Ply:
            CGAL::IO::set_mode(os, CGAL::IO::ASCII);  // ASCII with 17 digits: exact and diffable
            ok = CGAL::IO::write_PLY(os, points, triangles, np);
            break;
          case Format::Stl:
            CGAL::IO::set_mode(os, CGAL::IO::BINARY);  // the common STL flavour; float precision
            ok = CGAL::IO::write_STL(os, points, triangles, np);
            break;
        }
        if (!ok) VFSD_THROW(IoError, what, ": write failed");
      },
      format == Format::Stl);
}

void write_colored_ply(const std::filesystem::path& path, const Mesh& mesh,
                       const std::vector<std::array<unsigned char, 3>>& vertex_colors) {
  const std::string what = path.string();
  VFSD_CHECK(format_of(path) == Format::Ply, what, ": colored meshes are written as .ply, got '",
             path.extension().string(), "'");
  VFSD_CHECK(vertex_colors.size() == static_cast<std::size_t>(mesh.num_vertices()), what, ": ",
             vertex_colors.size(), " vertex colours for ", mesh.num_vertices(), " vertices");
  check_writable(path, mesh);
  write_file_atomically(path, [&](std::ostream& os) {
    os.precision(17);
    os << "ply\nformat ascii 1.0\nelement vertex " << mesh.num_vertices()
       << "\nproperty double x\nproperty double y\nproperty double z\n"
          "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face "
       << mesh.num_faces() << "\nproperty list uchar int vertex_indices\nend_header\n";
    for (int v = 0; v < mesh.num_vertices(); ++v) {
      const auto& c = vertex_colors[static_cast<std::size_t>(v)];
      os << mesh.V(v, 0) << ' ' << mesh.V(v, 1) << ' ' << mesh.V(v, 2) << ' ' << int(c[0]) << ' ' << int(c[1])
         << ' ' << int(c[2]) << '\n';
    }
    for (int f = 0; f < mesh.num_faces(); ++f)
      os << "3 " << mesh.F(f, 0) << ' ' << mesh.F(f, 1) << ' ' << mesh.F(f, 2) << '\n';
  });
}

}  // namespace vfsd
