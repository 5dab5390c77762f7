// STL input and output for the DEM walls (read_stl, write_stl in surface_triangulation.hpp).
//
// Binary STL layout (little endian): an 80-byte header, a uint32 triangle count n, then n records of
// 50 bytes: float32 normal[3], float32 vertex[3][3], uint16 attribute byte count. A file is taken as
// binary exactly when its size is 84 + 50 n; many binary files start with "solid" too, so the first
// word cannot tell the two formats apart.
//
// ASCII STL: "solid name", then facets "facet normal nx ny nz / outer loop / vertex x y z (x3) /
// endloop / endfacet", then "endsolid name". Keywords are read case-insensitively, one per line.
// The stored normals are ignored: the vertex order (counter-clockwise seen from the side the normal
// points to) is what defines a triangle's orientation here, and it is kept as read.
#include "silo/dem/surface_triangulation.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace silo::dem {

namespace {

constexpr std::size_t binary_header_bytes = 80;
constexpr std::size_t binary_record_bytes = 50;

// ---------------------------------------------------------------------------------------------
// Vertex welding: merges vertices within a tolerance through a hash grid of cell size = tolerance,
// so that each new vertex is compared only with those in its own and the 26 neighbouring cells
// (expected O(1) per vertex instead of O(n)).
// ---------------------------------------------------------------------------------------------

struct CellKey {
  std::int64_t i, j, k;
  bool operator==(const CellKey& other) const { return i == other.i && j == other.j && k == other.k; }
};

struct CellKeyHash {
  std::size_t operator()(const CellKey& key) const {
    // Large odd multipliers (as in Teschner et al. 2003, "Optimized spatial hashing").
    const auto h = static_cast<std::uint64_t>(key.i) * 73856093u ^
                   static_cast<std::uint64_t>(key.j) * 19349663u ^
                   static_cast<std::uint64_t>(key.k) * 83492791u;
    return static_cast<std::size_t>(h);
  }
};

class VertexWelder {
public:
  VertexWelder(std::vector<Vec3>& vertices, double tolerance, const std::string& path)
      : vertices_(vertices), tolerance_(tolerance), path_(path) {}

  /// Index of a stored vertex within the tolerance of p (the first one stored), or of p, newly added.
  std::uint32_t index_of(const Vec3& p) {
    const CellKey cell = cell_of(p);
    // Exact merging (tolerance 0) compares within the cell only: equal points share a cell.
    const std::int64_t reach = tolerance_ > 0.0 ? 1 : 0;
    for (std::int64_t di = -reach; di <= reach; ++di) {
      for (std::int64_t dj = -reach; dj <= reach; ++dj) {
        for (std::int64_t dk = -reach; dk <= reach; ++dk) {
          const auto found = grid_.find({cell.i + di, cell.j + dj, cell.k + dk});
          if (found == grid_.end()) continue;
          for (const std::uint32_t candidate : found->second) {
            if ((vertices_[candidate] - p).norm() <= tolerance_) return candidate;
          }
        }
      }
    }
    if (vertices_.size() >= std::numeric_limits<std::uint32_t>::max()) {
      throw std::runtime_error(path_ + ": too many vertices for 32-bit indices");
    }
    const auto index = static_cast<std::uint32_t>(vertices_.size());
    vertices_.push_back(p);
    grid_[cell].push_back(index);
    return index;
  }

private:
  CellKey cell_of(const Vec3& p) const {
    std::array<std::int64_t, 3> index{};
    for (int d = 0; d < 3; ++d) {
      if (tolerance_ > 0.0) {
        const double scaled = std::floor(p[d] / tolerance_);
        // Keeps the conversion to int64 defined; a merge tolerance this small for such a coordinate
        // is a caller error.
        if (!(std::abs(scaled) < 4.0e18)) {
          throw std::runtime_error(path_ + ": coordinate too large for the vertex merge tolerance");
        }
        index[static_cast<std::size_t>(d)] = static_cast<std::int64_t>(scaled);
      } else {
        // Exact merging: the key is the coordinate's bit pattern (+ 0.0 turns -0.0 into +0.0).
        const double coordinate = p[d] + 0.0;
        std::memcpy(&index[static_cast<std::size_t>(d)], &coordinate, sizeof coordinate);
      }
    }
    return {index[0], index[1], index[2]};
  }

  std::vector<Vec3>& vertices_;
  double tolerance_;
  const std::string& path_;
  std::unordered_map<CellKey, std::vector<std::uint32_t>, CellKeyHash> grid_;
};

/// Collects the triangles of a file, welding their vertices, and drops degenerate ones.
class SurfaceBuilder {
public:
  SurfaceBuilder(double length_scale, double merge_tolerance_m, const std::string& path)
      : length_scale_(length_scale), welder_(surface_.vertices, merge_tolerance_m, path) {}

  void add_triangle(const std::array<Vec3, 3>& corners_in_file_units) {
    std::array<std::uint32_t, 3> triangle{};
    for (std::size_t c = 0; c < 3; ++c) {
      triangle[c] = welder_.index_of(length_scale_ * corners_in_file_units[c]);
    }
    surface_.triangles.push_back(triangle);
  }

  /// Drops triangles of zero area (two corners welded into one, or three collinear corners) and the
  /// vertices only they used; keeps the order and orientation of the others.
  SurfaceTriangulation finish() {
    auto& vertices = surface_.vertices;
    auto& triangles = surface_.triangles;
    auto degenerate = [&](const std::array<std::uint32_t, 3>& t) {
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
      const Vec3 e1 = vertices[t[1]] - vertices[t[0]];
      const Vec3 e2 = vertices[t[2]] - vertices[t[0]];
      const Vec3 e3 = vertices[t[2]] - vertices[t[1]];
      const double longest_squared = std::max({e1.squaredNorm(), e2.squaredNorm(), e3.squaredNorm()});
      // |e1 x e2| = 2 area; zero up to rounding relative to the triangle's own size.
      return e1.cross(e2).norm() <= 1e-12 * longest_squared;
    };
    triangles.erase(std::remove_if(triangles.begin(), triangles.end(), degenerate), triangles.end());

    // Renumber the vertices still in use, in their original order.
    constexpr std::uint32_t unused = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> new_index(vertices.size(), unused);
    for (const auto& t : triangles) {
      for (const std::uint32_t v : t) new_index[v] = 0;
    }
    std::vector<Vec3> kept;
    kept.reserve(vertices.size());
    for (std::size_t v = 0; v < vertices.size(); ++v) {
      if (new_index[v] == unused) continue;
      new_index[v] = static_cast<std::uint32_t>(kept.size());
      kept.push_back(vertices[v]);
    }
    for (auto& t : triangles) {
      for (std::uint32_t& v : t) v = new_index[v];
    }
    vertices = std::move(kept);
    return std::move(surface_);
  }

private:
  double length_scale_;
  SurfaceTriangulation surface_;
  VertexWelder welder_;
};

// ---------------------------------------------------------------------------------------------
// Binary
// ---------------------------------------------------------------------------------------------

std::uint32_t read_uint32_le(const unsigned char* bytes) {
  return std::uint32_t{bytes[0]} | std::uint32_t{bytes[1]} << 8u | std::uint32_t{bytes[2]} << 16u |
         std::uint32_t{bytes[3]} << 24u;
}

float read_float32_le(const unsigned char* bytes) {
  const std::uint32_t bits = read_uint32_le(bytes);
  float value = 0.0f;
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559, "STL needs IEEE float32");
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

void parse_binary(const std::vector<unsigned char>& bytes, std::uint32_t triangle_count,
                  const std::string& path, SurfaceBuilder& builder) {
  const unsigned char* record = bytes.data() + binary_header_bytes + 4;
  for (std::uint32_t t = 0; t < triangle_count; ++t, record += binary_record_bytes) {
    std::array<Vec3, 3> corners;
    for (std::size_t c = 0; c < 3; ++c) {
      for (std::size_t d = 0; d < 3; ++d) {
        // Skip the 12-byte normal; each corner is 3 float32.
        const float value = read_float32_le(record + 12 + 12 * c + 4 * d);
        if (!std::isfinite(value)) {
          std::ostringstream message;
          message << path << ": triangle " << t << " of the binary STL has a non-finite coordinate";
          throw std::runtime_error(message.str());
        }
        corners[c][static_cast<Eigen::Index>(d)] = static_cast<double>(value);
      }
    }
    builder.add_triangle(corners);
  }
}

void write_uint32_le(std::uint32_t value, unsigned char* bytes) {
  for (unsigned int b = 0; b < 4; ++b) bytes[b] = static_cast<unsigned char>(value >> (8u * b));
}

void write_float32_le(float value, unsigned char* bytes) {
  std::uint32_t bits = 0;
  std::memcpy(&bits, &value, sizeof bits);
  write_uint32_le(bits, bytes);
}

// ---------------------------------------------------------------------------------------------
// ASCII
// ---------------------------------------------------------------------------------------------

class AsciiParser {
public:
  AsciiParser(std::istream& in, const std::string& path, SurfaceBuilder& builder)
      : in_(in), path_(path), builder_(builder) {}

  void parse() {
    enum class State { before_solid, in_solid, after_facet, in_loop, after_loop, after_endloop };
    State state = State::before_solid;
    std::array<Vec3, 3> corners;
    std::size_t corner_count = 0;
    bool any_solid = false;
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      tokens_ = split(line);
      if (tokens_.empty()) continue;
      const std::string keyword = lower(tokens_[0]);
      switch (state) {
        case State::before_solid:
          if (keyword != "solid") fail("expected 'solid', found '" + tokens_[0] + "'");
          any_solid = true;
          state = State::in_solid;
          break;
        case State::in_solid:
          if (keyword == "endsolid") {
            state = State::before_solid;
          } else if (keyword == "facet") {
            if (tokens_.size() != 5 || lower(tokens_[1]) != "normal") {
              fail("expected 'facet normal nx ny nz'");
            }
            (void)read_vector(2);  // the normal must be well formed, but the vertex order rules
            state = State::after_facet;
          } else {
            fail("expected 'facet' or 'endsolid', found '" + tokens_[0] + "'");
          }
          break;
        case State::after_facet:
          if (keyword != "outer" || tokens_.size() != 2 || lower(tokens_[1]) != "loop") {
            fail("expected 'outer loop'");
          }
          corner_count = 0;
          state = State::in_loop;
          break;
        case State::in_loop:
          if (keyword != "vertex" || tokens_.size() != 4) fail("expected 'vertex x y z'");
          corners[corner_count++] = read_vector(1);
          if (corner_count == 3) state = State::after_loop;
          break;
        case State::after_loop:
          if (keyword != "endloop") fail("expected 'endloop' after three vertices");
          state = State::after_endloop;
          break;
        case State::after_endloop:
          if (keyword != "endfacet") fail("expected 'endfacet'");
          builder_.add_triangle(corners);
          state = State::in_solid;
          break;
      }
    }
    if (in_.bad()) throw std::runtime_error(path_ + ": read error");
    if (!any_solid) {
      throw std::runtime_error(path_ +
                               ": neither a binary STL (size is not 84 + 50 n bytes) nor an "
                               "ASCII STL (no 'solid' line)");
    }
    // A missing final "endsolid" is tolerated (some exporters omit it); a cut facet is not.
    if (state != State::before_solid && state != State::in_solid) {
      fail("unexpected end of file inside a facet");
    }
  }

private:
  [[noreturn]] void fail(const std::string& what) const {
    std::ostringstream message;
    message << path_ << ':' << line_number_ << ": " << what;
    throw std::runtime_error(message.str());
  }

  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> tokens;
    std::istringstream words(line);  // whitespace includes the '\r' of CRLF files
    for (std::string word; words >> word;) tokens.push_back(word);
    return tokens;
  }

  static std::string lower(std::string word) {
    std::transform(word.begin(), word.end(), word.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return word;
  }

  /// Three finite numbers from tokens_[first ..]; locale-independent (std::from_chars).
  Vec3 read_vector(std::size_t first) const {
    Vec3 v;
    for (std::size_t d = 0; d < 3; ++d) {
      std::string_view token = tokens_[first + d];
      if (!token.empty() && token.front() == '+') token.remove_prefix(1);  // from_chars rejects '+'
      double value = 0.0;
      const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (error != std::errc{} || end != token.data() + token.size() || !std::isfinite(value)) {
        fail("'" + tokens_[first + d] + "' is not a finite number");
      }
      v[static_cast<Eigen::Index>(d)] = value;
    }
    return v;
  }

  std::istream& in_;
  const std::string& path_;
  SurfaceBuilder& builder_;
  std::size_t line_number_ = 0;
  std::vector<std::string> tokens_;
};

}  // namespace

SurfaceTriangulation read_stl(const std::string& path, double length_scale, double merge_tolerance_m) {
  if (!(std::isfinite(length_scale) && length_scale > 0.0)) {
    throw std::invalid_argument("read_stl(" + path + "): length_scale must be positive and finite");
  }
  if (!(std::isfinite(merge_tolerance_m) && merge_tolerance_m >= 0.0)) {
    throw std::invalid_argument("read_stl(" + path + "): merge_tolerance_m must be finite and not negative");
  }
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) throw std::runtime_error(path + ": cannot open STL file");
  const std::streamoff file_size = file.tellg();
  if (file_size < 0) throw std::runtime_error(path + ": cannot determine the file size");
  std::vector<unsigned char> bytes(static_cast<std::size_t>(file_size));
  file.seekg(0);
  file.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(file_size));
  if (!file) throw std::runtime_error(path + ": read error");

  SurfaceBuilder builder(length_scale, merge_tolerance_m, path);
  const std::size_t size = bytes.size();
  if (size >= binary_header_bytes + 4) {
    const std::uint32_t n = read_uint32_le(bytes.data() + binary_header_bytes);
    if (size == binary_header_bytes + 4 + binary_record_bytes * std::size_t{n}) {
      parse_binary(bytes, n, path, builder);
      return builder.finish();
    }
  }
  std::istringstream text(std::string(bytes.begin(), bytes.end()));
  AsciiParser(text, path, builder).parse();
  return builder.finish();
}

void write_stl(const SurfaceTriangulation& surface, const std::string& path, const std::string& header) {
  const std::size_t n = surface.triangles.size();
  if (n > std::numeric_limits<std::uint32_t>::max()) {
    throw std::invalid_argument("write_stl(" + path + "): too many triangles for a binary STL");
  }
  for (const auto& t : surface.triangles) {
    for (const std::uint32_t v : t) {
      if (v >= surface.vertices.size()) {
        throw std::invalid_argument("write_stl(" + path + "): a triangle refers to vertex " +
                                    std::to_string(v) + " of " + std::to_string(surface.vertices.size()));
      }
    }
  }

  std::vector<unsigned char> bytes(binary_header_bytes + 4 + binary_record_bytes * n, 0);
  // Other readers take a file whose header starts with "solid" for ASCII; keep ours from doing so.
  std::string text = header.rfind("solid", 0) == 0 ? "binary " + header : header;
  std::copy_n(text.begin(), std::min(text.size(), binary_header_bytes), bytes.begin());
  write_uint32_le(static_cast<std::uint32_t>(n), bytes.data() + binary_header_bytes);

  unsigned char* record = bytes.data() + binary_header_bytes + 4;
  for (const auto& t : surface.triangles) {
    const Vec3& a = surface.vertices[t[0]];
    const Vec3& b = surface.vertices[t[1]];
    const Vec3& c = surface.vertices[t[2]];
    // The facet normal by the right-hand rule; zero for a degenerate triangle.
    Vec3 normal = (b - a).cross(c - a);
    const double length = normal.norm();
    normal = length > 0.0 ? Vec3(normal / length) : Vec3::Zero();
    const std::array<const Vec3*, 4> vectors{&normal, &a, &b, &c};
    for (std::size_t v = 0; v < 4; ++v) {
      for (Eigen::Index d = 0; d < 3; ++d) {
        write_float32_le(static_cast<float>((*vectors[v])[d]),
                         record + 12 * v + 4 * static_cast<std::size_t>(d));
      }
    }
    // The two attribute bytes stay zero, as the format asks.
    record += binary_record_bytes;
  }

  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  file.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  file.close();
  if (!file) throw std::runtime_error(path + ": write error");
}

}  // namespace silo::dem
