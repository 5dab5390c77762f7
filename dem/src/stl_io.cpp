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
// A file may hold several solids; each solid's name is a region (see read_stl). Binary STL has no
// regions.
#include "silo/dem/surface_triangulation.hpp"

#include "surface_builder.hpp"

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
#include <vector>

namespace silo::dem {

namespace {

constexpr std::size_t binary_header_bytes = 80;
constexpr std::size_t binary_record_bytes = 50;

using detail::SurfaceBuilder;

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
          begin_solid();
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
          builder_.add_triangle(corners, current_region_);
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

  /// The solids' names as regions, in order of first appearance; empty when no solid has a name or
  /// all facets lie in one solid (the surface is then untagged: a lone solid's name is an
  /// exporter's label, "solid Mesh", more often than a region).
  std::vector<std::string> region_names() const {
    return any_named_solid_ && names_.size() > 1 ? names_ : std::vector<std::string>{};
  }

private:
  /// A "solid NAME" line: NAME (the words after the keyword, joined by single spaces) becomes the
  /// region of the facets up to the next solid.
  void begin_solid() {
    std::string name;
    for (std::size_t i = 1; i < tokens_.size(); ++i) {
      if (i > 1) name += ' ';
      name += tokens_[i];
    }
    if (!name.empty()) any_named_solid_ = true;
    const auto found = std::find(names_.begin(), names_.end(), name);
    current_region_ = static_cast<int>(found - names_.begin());
    if (found == names_.end()) names_.push_back(name);
  }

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
  std::vector<std::string> names_;  // of the solids, first appearance first ("" for an unnamed one)
  int current_region_ = -1;
  bool any_named_solid_ = false;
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
  AsciiParser parser(text, path, builder);
  parser.parse();
  return builder.finish(parser.region_names());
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
