// Gmsh MSH input and output for the DEM walls (read_gmsh, write_gmsh and read_wall_surface in
// surface_triangulation.hpp).
//
// An MSH file is a sequence of sections "$Name" ... "$EndName"; $MeshFormat ("version file-type
// data-size") comes first. Read here, in ASCII (file-type 0) only:
//
//   $PhysicalNames   n, then n lines "dim tag "name""
//   $Entities (4.1)  "numPoints numCurves numSurfaces numVolumes", then one line per entity; a
//                    surface line is "tag minX minY minZ maxX maxY maxZ numPhysicalTags physicalTag...
//                    numBoundingCurves curveTag..."
//   $Nodes (4.1)     "numEntityBlocks numNodes minNodeTag maxNodeTag", then per block
//                    "entityDim entityTag parametric numNodesInBlock", the block's node tags (one per
//                    line), then their coordinates "x y z" (followed by entityDim parametric
//                    coordinates when parametric is 1)
//   $Nodes (2.2)     n, then n lines "tag x y z"
//   $Elements (4.1)  "numEntityBlocks numElements minElementTag maxElementTag", then per block
//                    "entityDim entityTag elementType numElementsInBlock" and one line
//                    "elementTag nodeTag..." per element
//   $Elements (2.2)  n, then n lines "tag type numTags tag... nodeTag..." (first tag: the physical
//                    group, 0 for none; second: the elementary entity)
//
// Any other section is skipped up to its $End line. The file is read line by line and every error
// names the line: "PATH:LINE: what is wrong and what was expected".
#include "silo/dem/surface_triangulation.hpp"

#include "surface_builder.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <locale>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

namespace silo::dem {

namespace {

using detail::SurfaceBuilder;

// ---------------------------------------------------------------------------------------------
// Element types (Gmsh numbering)
// ---------------------------------------------------------------------------------------------

constexpr int triangle_type = 2;

/// Points and lines: skipped without complaint (a surface mesh from Gmsh usually carries them).
bool is_skipped_type(std::int64_t type) {
  switch (type) {
    case 15:  // 1-node point
    case 1:   // 2-node line
    case 8:   // 3-node line
    case 26:  // 4-node line
    case 27:  // 5-node line
    case 28:  // 6-node line
      return true;
    default:
      return false;
  }
}

std::string describe_type(std::int64_t type) {
  static const std::map<std::int64_t, const char*> names{
      {3, "4-node quadrangle"},  {4, "4-node tetrahedron"},   {5, "8-node hexahedron"},
      {6, "6-node prism"},       {7, "5-node pyramid"},       {9, "6-node triangle"},
      {10, "9-node quadrangle"}, {11, "10-node tetrahedron"}, {16, "8-node quadrangle"},
      {20, "9-node triangle"},   {21, "10-node triangle"}};
  const auto found = names.find(type);
  return "element type " + std::to_string(type) +
         (found == names.end() ? std::string() : " (" + std::string(found->second) + ")");
}

[[noreturn]] void fail_unsupported_type(std::int64_t type, std::size_t line, const std::string& path) {
  throw std::runtime_error(path + ":" + std::to_string(line) + ": " + describe_type(type) +
                           " is not supported: expected 3-node triangles (type 2) for the wall "
                           "surface (points and lines are skipped); mesh the surface with first-order "
                           "triangles (Mesh.ElementOrder = 1, no recombination)");
}

// ---------------------------------------------------------------------------------------------
// Line reader
// ---------------------------------------------------------------------------------------------

/// Reads a text file line by line, splits each line into whitespace-separated tokens and parses
/// numbers; every error names the file and the current line.
class LineReader {
public:
  LineReader(std::istream& in, const std::string& path) : in_(in), path_(path) {}

  /// Moves to the next non-blank line; false at the end of the file (the line number then stays at
  /// the last line).
  bool next() {
    while (std::getline(in_, line_)) {
      ++line_number_;
      split();
      if (!tokens_.empty()) return true;
    }
    if (in_.bad()) throw std::runtime_error(path_ + ": read error");
    tokens_.clear();
    return false;
  }

  const std::vector<std::string_view>& tokens() const { return tokens_; }
  std::string_view token(std::size_t i) const { return tokens_[i]; }
  std::size_t size() const { return tokens_.size(); }
  const std::string& line() const { return line_; }
  std::size_t line_number() const { return line_number_; }
  const std::string& path() const { return path_; }

  /// The current line without its surrounding whitespace (for messages).
  std::string text() const {
    if (tokens_.empty()) return {};
    const char* first = tokens_.front().data();
    const char* last = tokens_.back().data() + tokens_.back().size();
    return std::string(first, last);
  }

  [[noreturn]] void fail(const std::string& what) const { fail_at(line_number_, what); }

  [[noreturn]] void fail_at(std::size_t line, const std::string& what) const {
    throw std::runtime_error(path_ + ":" + std::to_string(line) + ": " + what);
  }

  /// Fails unless the line holds exactly `n` tokens, naming what the line should hold.
  void expect_size(std::size_t n, const std::string& what) const {
    if (tokens_.size() != n) {
      fail("expected " + what + " (" + std::to_string(n) + " values), found " +
           std::to_string(tokens_.size()) + ": '" + text() + "'");
    }
  }

  std::int64_t integer(std::size_t i, const std::string& what) const {
    std::string_view token = tokens_.at(i);
    if (token.size() > 1 && token.front() == '+') token.remove_prefix(1);  // from_chars rejects '+'
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc{} || end != token.data() + token.size()) {
      fail("'" + std::string(tokens_[i]) + "' is not an integer (expected " + what + ")");
    }
    return value;
  }

  /// A non-negative integer (a count or a flag).
  std::size_t count(std::size_t i, const std::string& what) const {
    const std::int64_t value = integer(i, what);
    if (value < 0) fail("'" + std::string(tokens_[i]) + "' is negative (expected " + what + ")");
    return static_cast<std::size_t>(value);
  }

  /// A positive integer (a node or element tag).
  std::int64_t tag(std::size_t i, const std::string& what) const {
    const std::int64_t value = integer(i, what);
    if (value <= 0)
      fail("'" + std::string(tokens_[i]) + "' is not a positive integer (expected " + what + ")");
    return value;
  }

  double real(std::size_t i, const std::string& what) const {
    std::string_view token = tokens_.at(i);
    if (token.size() > 1 && token.front() == '+') token.remove_prefix(1);
    double value = 0.0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
    if (error != std::errc{} || end != token.data() + token.size() || !std::isfinite(value)) {
      fail("'" + std::string(tokens_[i]) + "' is not a finite number (expected " + what + ")");
    }
    return value;
  }

private:
  void split() {
    tokens_.clear();
    const std::string_view line(line_);
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;  // '\r' too
      const std::size_t start = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > start) tokens_.push_back(line.substr(start, i - start));
    }
  }

  std::istream& in_;
  const std::string& path_;
  std::string line_;
  std::vector<std::string_view> tokens_;  // views into line_
  std::size_t line_number_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Parser: collects the file's nodes, triangles and groups; build() assembles the surface.
// ---------------------------------------------------------------------------------------------

struct RawNode {
  std::int64_t tag;
  Vec3 position;  // file units
  std::size_t line;
};

struct RawTriangle {
  std::int64_t tag;
  std::array<std::int64_t, 3> nodes;
  std::int64_t group;  // MSH 2.2: the physical tag (0: none); MSH 4.1: the surface entity tag
  std::size_t line;
  std::size_t block_line;  // MSH 4.1: the line of the block header naming the entity
};

struct PhysicalName {
  std::string name;
  std::size_t line;
};

class MshParser {
public:
  MshParser(std::istream& in, const std::string& path) : reader_(in, path) {}

  void parse() {
    if (!reader_.next()) reader_.fail("empty file: expected a Gmsh MSH file starting with $MeshFormat");
    if (reader_.size() != 1 || reader_.token(0) != "$MeshFormat") {
      reader_.fail("expected $MeshFormat, found '" + reader_.text() + "' (not a Gmsh MSH file?)");
    }
    parse_mesh_format();
    while (reader_.next()) {
      const std::string header(reader_.token(0));
      if (header.size() < 2 || header.front() != '$' || reader_.size() != 1) {
        reader_.fail("expected a section header such as $Nodes or $Elements, found '" + reader_.text() + "'");
      }
      const std::string section = header.substr(1);
      if (section == "MeshFormat") {
        reader_.fail("second $MeshFormat section");
      } else if (section == "PhysicalNames") {
        once(seen_physical_names_, section);
        parse_physical_names();
      } else if (section == "Entities" && version_ == Version::v41) {
        once(seen_entities_, section);
        parse_entities();
      } else if (section == "Nodes") {
        once(seen_nodes_, section);
        if (version_ == Version::v41) {
          parse_nodes_41();
        } else {
          parse_nodes_22();
        }
      } else if (section == "Elements") {
        once(seen_elements_, section);
        if (version_ == Version::v41) {
          parse_elements_41();
        } else {
          parse_elements_22();
        }
      } else {
        skip_section(section);
      }
    }
    if (!seen_nodes_) reader_.fail("end of file without a $Nodes section");
    if (!seen_elements_) reader_.fail("end of file without an $Elements section");
  }

  SurfaceTriangulation build(double length_scale, double merge_tolerance_m) {
    const std::string& path = reader_.path();
    SurfaceBuilder builder(length_scale, merge_tolerance_m, path);

    // Nodes in ascending tag order, welded.
    std::stable_sort(nodes_.begin(), nodes_.end(),
                     [](const RawNode& a, const RawNode& b) { return a.tag < b.tag; });
    std::vector<std::uint32_t> welded(nodes_.size());
    for (std::size_t n = 0; n < nodes_.size(); ++n) {
      if (n > 0 && nodes_[n].tag == nodes_[n - 1].tag) {
        const std::size_t first = std::min(nodes_[n].line, nodes_[n - 1].line);
        const std::size_t second = std::max(nodes_[n].line, nodes_[n - 1].line);
        reader_.fail_at(second, "node tag " + std::to_string(nodes_[n].tag) +
                                    " is defined twice (first at line " + std::to_string(first) + ")");
      }
      welded[n] = builder.add_vertex(nodes_[n].position);
    }
    auto vertex_of = [&](const RawTriangle& t, std::int64_t node) {
      const auto found = std::lower_bound(nodes_.begin(), nodes_.end(), node,
                                          [](const RawNode& a, std::int64_t tag) { return a.tag < tag; });
      if (found == nodes_.end() || found->tag != node) {
        reader_.fail_at(t.line, "element " + std::to_string(t.tag) + " refers to node " +
                                    std::to_string(node) + ", which $Nodes does not define");
      }
      return welded[static_cast<std::size_t>(found - nodes_.begin())];
    };

    // Triangles in ascending element tag order.
    std::stable_sort(triangles_.begin(), triangles_.end(),
                     [](const RawTriangle& a, const RawTriangle& b) { return a.tag < b.tag; });
    std::vector<std::int64_t> physical(triangles_.size(), 0);
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      const RawTriangle& triangle = triangles_[t];
      if (t > 0 && triangle.tag == triangles_[t - 1].tag) {
        reader_.fail_at(std::max(triangle.line, triangles_[t - 1].line),
                        "element tag " + std::to_string(triangle.tag) + " is used twice (also at line " +
                            std::to_string(std::min(triangle.line, triangles_[t - 1].line)) + ")");
      }
      physical[t] = physical_group_of(triangle);
    }

    // Tagged when any triangle has a physical group; then all must have one.
    const std::size_t none = triangles_.size();
    std::size_t first_tagged = none;
    std::size_t first_untagged = none;
    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      std::size_t& first = physical[t] != 0 ? first_tagged : first_untagged;
      if (first == none || triangles_[t].line < triangles_[first].line) first = t;
    }
    const bool tagged = first_tagged != none;
    if (tagged && first_untagged != none) {
      const RawTriangle& untagged = triangles_[first_untagged];
      reader_.fail_at(untagged.line, "triangle (element " + std::to_string(untagged.tag) +
                                         ") belongs to no physical group, but other triangles do (e.g. "
                                         "line " +
                                         std::to_string(triangles_[first_tagged].line) +
                                         "); expected every wall triangle in a physical surface, or none");
    }

    // The regions: every 2-D physical group of the file, in ascending tag order.
    std::vector<std::string> region_names;
    std::map<std::int64_t, int> region_of_group;
    if (tagged) {
      std::set<std::int64_t> groups(physical.begin(), physical.end());
      for (const auto& [tag, name] : surface_names_) groups.insert(tag);
      for (const auto& [entity, group] : entity_group_) {
        if (group != 0) groups.insert(group);
      }
      std::map<std::string, std::int64_t> group_of_name;
      for (const std::int64_t group : groups) {
        const auto named = surface_names_.find(group);
        const bool has_name = named != surface_names_.end() && !named->second.name.empty();
        std::string name = has_name ? named->second.name : "physical_" + std::to_string(group);
        const auto [other, inserted] = group_of_name.emplace(name, group);
        if (!inserted) {
          const std::size_t line = has_name ? named->second.line : reader_.line_number();
          reader_.fail_at(line, "physical surface groups " + std::to_string(other->second) + " and " +
                                    std::to_string(group) + " are both named '" + name +
                                    "'; expected one name per group");
        }
        region_of_group.emplace(group, static_cast<int>(region_names.size()));
        region_names.push_back(std::move(name));
      }
    }

    for (std::size_t t = 0; t < triangles_.size(); ++t) {
      const RawTriangle& triangle = triangles_[t];
      const std::array<std::uint32_t, 3> corners{vertex_of(triangle, triangle.nodes[0]),
                                                 vertex_of(triangle, triangle.nodes[1]),
                                                 vertex_of(triangle, triangle.nodes[2])};
      builder.add_triangle(corners, tagged ? region_of_group.at(physical[t]) : -1);
    }
    return builder.finish(std::move(region_names));
  }

private:
  enum class Version { v22, v41 };

  void once(bool& seen, const std::string& section) const {
    if (seen) reader_.fail("second $" + section + " section; expected one");
    seen = true;
  }

  /// Moves to the next line of `section`, which must hold `what`: fails at the end of the file or at
  /// a "$..." line (a section cut short).
  void record(const std::string& section, const std::string& what) {
    if (!reader_.next()) {
      reader_.fail("unexpected end of file in $" + section + " (missing $End" + section + "?): expected " +
                   what);
    }
    if (reader_.token(0).front() == '$') {
      reader_.fail("expected " + what + ", found '" + reader_.text() + "': $" + section +
                   " holds fewer entries than its header announces");
    }
  }

  void end_section(const std::string& section) {
    const std::string end = "$End" + section;
    if (!reader_.next()) reader_.fail("unexpected end of file: missing " + end);
    if (reader_.size() != 1 || reader_.token(0) != end) {
      reader_.fail("expected " + end + ", found '" + reader_.text() + "'");
    }
  }

  void skip_section(const std::string& section) {
    const std::size_t opened = reader_.line_number();
    const std::string end = "$End" + section;
    while (reader_.next()) {
      if (reader_.token(0) == end) return;
    }
    reader_.fail("unexpected end of file: missing " + end + " (section $" + section + " opened at line " +
                 std::to_string(opened) + ")");
  }

  void parse_mesh_format() {
    record("MeshFormat", "'version file-type data-size'");
    reader_.expect_size(3, "'version file-type data-size'");
    const std::string version(reader_.token(0));
    const double number = reader_.real(0, "the MSH version");
    if (number >= 2.0 && number < 3.0) {
      version_ = Version::v22;
    } else if (version == "4.1") {
      version_ = Version::v41;
    } else {
      reader_.fail("MSH version " + version +
                   " is not supported; expected 4.1 or 2.2 (save with Mesh.MshFileVersion = 4.1 or 2.2)");
    }
    const std::int64_t file_type = reader_.integer(1, "the file type, 0 for ASCII");
    if (file_type == 1) reader_.fail("binary MSH is not supported; save as ASCII (Mesh.Binary = 0)");
    if (file_type != 0) {
      reader_.fail("file type " + std::string(reader_.token(1)) + " is not 0 (ASCII) or 1 (binary)");
    }
    (void)reader_.integer(2, "the data size");
    end_section("MeshFormat");
  }

  void parse_physical_names() {
    const std::string section = "PhysicalNames";
    record(section, "the number of physical names");
    reader_.expect_size(1, "the number of physical names");
    const std::size_t n = reader_.count(0, "the number of physical names");
    const std::string what = "'dimension physicalTag \"name\"'";
    for (std::size_t i = 0; i < n; ++i) {
      record(section, what);
      if (reader_.size() < 3 || reader_.token(2).front() != '"') reader_.fail("expected " + what);
      const std::int64_t dimension = reader_.integer(0, "the dimension");
      const std::int64_t tag = reader_.integer(1, "the physical tag");
      const std::string& line = reader_.line();
      const std::size_t open = line.find('"');
      const std::size_t close = line.rfind('"');
      if (close == open || line.find_first_not_of(" \t\r", close + 1) != std::string::npos) {
        reader_.fail("expected " + what + ": the name must be in double quotes, at the end of the line");
      }
      if (dimension != 2) continue;  // only surfaces are regions
      const auto [it, inserted] = surface_names_.emplace(
          tag, PhysicalName{line.substr(open + 1, close - open - 1), reader_.line_number()});
      if (!inserted) {
        reader_.fail("physical surface " + std::to_string(tag) + " is named twice (first at line " +
                     std::to_string(it->second.line) + ")");
      }
    }
    end_section(section);
  }

  void parse_entities() {
    const std::string section = "Entities";
    const std::string header = "'numPoints numCurves numSurfaces numVolumes'";
    record(section, header);
    reader_.expect_size(4, header);
    std::array<std::size_t, 4> counts{};
    for (std::size_t d = 0; d < 4; ++d) counts[d] = reader_.count(d, header);
    for (std::size_t d = 0; d < 4; ++d) {
      for (std::size_t e = 0; e < counts[d]; ++e) {
        if (d != 2) {
          record(section, d == 0 ? "a point entity" : d == 1 ? "a curve entity" : "a volume entity");
          continue;
        }
        const std::string what =
            "'surfaceTag minX minY minZ maxX maxY maxZ numPhysicalTags physicalTag... numBoundingCurves "
            "curveTag...'";
        record(section, what);
        if (reader_.size() < 9) reader_.fail("expected " + what + ", found '" + reader_.text() + "'");
        const std::int64_t tag = reader_.integer(0, "the surface tag");
        const std::size_t physical_count = reader_.count(7, "the number of physical tags");
        if (reader_.size() < 9 + physical_count)
          reader_.fail("expected " + what + ", found '" + reader_.text() + "'");
        const std::size_t curve_count = reader_.count(8 + physical_count, "the number of bounding curves");
        if (reader_.size() != 9 + physical_count + curve_count) {
          reader_.fail("expected " + what + ", found '" + reader_.text() + "'");
        }
        // An entity in several physical groups counts as in the first.
        const std::int64_t group = physical_count > 0 ? reader_.integer(8, "a physical tag") : 0;
        if (!entity_group_.emplace(tag, group).second) {
          reader_.fail("surface entity " + std::to_string(tag) + " is defined twice");
        }
      }
    }
    end_section(section);
  }

  void add_node(std::int64_t tag, std::size_t line, std::size_t first_coordinate) {
    const Vec3 p(reader_.real(first_coordinate, "the x coordinate"), reader_.real(first_coordinate + 1, "y"),
                 reader_.real(first_coordinate + 2, "z"));
    nodes_.push_back({tag, p, line});
  }

  void parse_nodes_41() {
    const std::string section = "Nodes";
    const std::string header = "'numEntityBlocks numNodes minNodeTag maxNodeTag'";
    record(section, header);
    reader_.expect_size(4, header);
    const std::size_t block_count = reader_.count(0, "the number of entity blocks");
    const std::size_t node_count = reader_.count(1, "the number of nodes");
    nodes_.reserve(std::min<std::size_t>(node_count, 1u << 20));
    std::size_t read = 0;
    std::vector<std::pair<std::int64_t, std::size_t>> block_tags;  // tag, line
    for (std::size_t b = 0; b < block_count; ++b) {
      const std::string block = "'entityDim entityTag parametric numNodesInBlock'";
      record(section, block);
      reader_.expect_size(4, block);
      const std::size_t dimension = reader_.count(0, "the entity dimension");
      if (dimension > 3) reader_.fail("entity dimension " + std::to_string(dimension) + " is not 0 to 3");
      const std::size_t parametric = reader_.count(2, "the parametric flag, 0 or 1");
      if (parametric > 1) reader_.fail("parametric flag " + std::to_string(parametric) + " is not 0 or 1");
      const std::size_t n = reader_.count(3, "the number of nodes in the block");
      block_tags.clear();
      for (std::size_t i = 0; i < n; ++i) {
        record(section, "a node tag");
        reader_.expect_size(1, "one node tag");
        block_tags.emplace_back(reader_.tag(0, "a node tag"), reader_.line_number());
      }
      const std::size_t values = 3 + (parametric == 1 ? dimension : 0);
      const std::string coordinates = parametric == 1 ? "'x y z' and the parametric coordinates" : "'x y z'";
      for (std::size_t i = 0; i < n; ++i) {
        record(section, "the coordinates of node " + std::to_string(block_tags[i].first));
        reader_.expect_size(values, coordinates + " of node " + std::to_string(block_tags[i].first));
        add_node(block_tags[i].first, block_tags[i].second, 0);
      }
      read += n;
    }
    if (read != node_count) {
      reader_.fail("the $Nodes header announces " + std::to_string(node_count) +
                   " nodes, but its blocks hold " + std::to_string(read));
    }
    end_section(section);
  }

  void parse_nodes_22() {
    const std::string section = "Nodes";
    record(section, "the number of nodes");
    reader_.expect_size(1, "the number of nodes");
    const std::size_t n = reader_.count(0, "the number of nodes");
    nodes_.reserve(std::min<std::size_t>(n, 1u << 20));
    for (std::size_t i = 0; i < n; ++i) {
      record(section, "'nodeTag x y z'");
      reader_.expect_size(4, "'nodeTag x y z'");
      add_node(reader_.tag(0, "a node tag"), reader_.line_number(), 1);
    }
    end_section(section);
  }

  void add_triangle(std::size_t first_node, std::int64_t group, std::size_t block_line) {
    RawTriangle t{reader_.tag(0, "an element tag"), {}, group, reader_.line_number(), block_line};
    for (std::size_t c = 0; c < 3; ++c) t.nodes[c] = reader_.tag(first_node + c, "a node tag");
    triangles_.push_back(t);
  }

  void parse_elements_41() {
    const std::string section = "Elements";
    const std::string header = "'numEntityBlocks numElements minElementTag maxElementTag'";
    record(section, header);
    reader_.expect_size(4, header);
    const std::size_t block_count = reader_.count(0, "the number of entity blocks");
    const std::size_t element_count = reader_.count(1, "the number of elements");
    std::size_t read = 0;
    for (std::size_t b = 0; b < block_count; ++b) {
      const std::string block = "'entityDim entityTag elementType numElementsInBlock'";
      record(section, block);
      reader_.expect_size(4, block);
      const std::size_t dimension = reader_.count(0, "the entity dimension");
      const std::int64_t entity = reader_.integer(1, "the entity tag");
      const std::int64_t type = reader_.integer(2, "the element type");
      const std::size_t n = reader_.count(3, "the number of elements in the block");
      const std::size_t block_line = reader_.line_number();
      if (type == triangle_type) {
        if (dimension != 2) {
          reader_.fail("a block of triangles on an entity of dimension " + std::to_string(dimension) +
                       "; expected dimension 2");
        }
        for (std::size_t i = 0; i < n; ++i) {
          record(section, "'elementTag node1 node2 node3'");
          reader_.expect_size(4, "'elementTag node1 node2 node3'");
          add_triangle(1, entity, block_line);
        }
      } else if (is_skipped_type(type)) {
        for (std::size_t i = 0; i < n; ++i) record(section, "'elementTag nodeTag...'");
      } else {
        fail_unsupported_type(type, block_line, reader_.path());
      }
      read += n;
    }
    if (read != element_count) {
      reader_.fail("the $Elements header announces " + std::to_string(element_count) +
                   " elements, but its blocks hold " + std::to_string(read));
    }
    end_section(section);
  }

  void parse_elements_22() {
    const std::string section = "Elements";
    record(section, "the number of elements");
    reader_.expect_size(1, "the number of elements");
    const std::size_t n = reader_.count(0, "the number of elements");
    const std::string what = "'elementTag elementType numTags tag... nodeTag...'";
    for (std::size_t i = 0; i < n; ++i) {
      record(section, what);
      if (reader_.size() < 3) reader_.fail("expected " + what + ", found '" + reader_.text() + "'");
      const std::int64_t type = reader_.integer(1, "the element type");
      const std::size_t tag_count = reader_.count(2, "the number of tags");
      if (type == triangle_type) {
        reader_.expect_size(3 + tag_count + 3,
                            what + " for a triangle with " + std::to_string(tag_count) + " tags");
        // The first tag is the physical group (0: none).
        const std::int64_t physical = tag_count > 0 ? reader_.integer(3, "the physical tag") : 0;
        add_triangle(3 + tag_count, physical, reader_.line_number());
      } else if (!is_skipped_type(type)) {
        fail_unsupported_type(type, reader_.line_number(), reader_.path());
      }
    }
    end_section(section);
  }

  /// The physical group of a triangle, 0 for none.
  std::int64_t physical_group_of(const RawTriangle& t) const {
    if (version_ == Version::v22) return t.group;
    if (!seen_entities_) return 0;  // no entity information: no physical groups
    const auto found = entity_group_.find(t.group);
    if (found == entity_group_.end()) {
      reader_.fail_at(t.block_line, "surface entity " + std::to_string(t.group) + " is not in $Entities");
    }
    return found->second;
  }

  LineReader reader_;
  Version version_ = Version::v41;
  bool seen_physical_names_ = false;
  bool seen_entities_ = false;
  bool seen_nodes_ = false;
  bool seen_elements_ = false;
  std::map<std::int64_t, PhysicalName> surface_names_;  // 2-D physical tag -> name
  std::map<std::int64_t, std::int64_t> entity_group_;   // 4.1 surface entity -> first physical tag (0: none)
  std::vector<RawNode> nodes_;
  std::vector<RawTriangle> triangles_;
};

void check_read_arguments(const char* function, const std::string& path, double length_scale,
                          double merge_tolerance_m) {
  if (!(std::isfinite(length_scale) && length_scale > 0.0)) {
    throw std::invalid_argument(std::string(function) + "(" + path +
                                "): length_scale must be positive and finite");
  }
  if (!(std::isfinite(merge_tolerance_m) && merge_tolerance_m >= 0.0)) {
    throw std::invalid_argument(std::string(function) + "(" + path +
                                "): merge_tolerance_m must be finite and not negative");
  }
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

}  // namespace

SurfaceTriangulation read_gmsh(const std::string& path, double length_scale, double merge_tolerance_m) {
  check_read_arguments("read_gmsh", path, length_scale, merge_tolerance_m);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw std::runtime_error(path + ": cannot open Gmsh MSH file");
  MshParser parser(file, path);
  parser.parse();
  return parser.build(length_scale, merge_tolerance_m);
}

void write_gmsh(const SurfaceTriangulation& surface, const std::string& path) {
  const auto invalid = [&](const std::string& what) {
    return std::invalid_argument("write_gmsh(" + path + "): " + what);
  };
  const std::size_t vertex_count = surface.vertices.size();
  const std::size_t triangle_count = surface.triangles.size();
  for (const auto& t : surface.triangles) {
    for (const std::uint32_t v : t) {
      if (v >= vertex_count) {
        throw invalid("a triangle refers to vertex " + std::to_string(v) + " of " +
                      std::to_string(vertex_count));
      }
    }
  }
  for (const Vec3& v : surface.vertices) {
    if (!v.allFinite()) throw invalid("a vertex has a non-finite coordinate");
  }

  // Entities: one per region (entity and physical tag k + 1), or one untagged.
  const bool tagged = !surface.region.empty() || !surface.region_names.empty();
  if (tagged && surface.region.size() != triangle_count) {
    throw invalid(std::to_string(surface.region.size()) + " region tags for " +
                  std::to_string(triangle_count) + " triangles; expected one per triangle");
  }
  std::size_t entity_count = tagged ? surface.region_names.size() : 1;
  for (const int r : surface.region) {
    if (r < 0) throw invalid("negative region tag " + std::to_string(r));
    const auto index = static_cast<std::size_t>(r);
    if (!surface.region_names.empty() && index >= surface.region_names.size()) {
      throw invalid("region tag " + std::to_string(r) + " has no name (" +
                    std::to_string(surface.region_names.size()) + " region names)");
    }
    entity_count = std::max(entity_count, index + 1);
  }
  for (const std::string& name : surface.region_names) {
    if (name.find_first_of("\"\r\n") != std::string::npos) {
      throw invalid("region name '" + name + "' holds a double quote or a line break");
    }
  }
  auto entity_of_triangle = [&](std::size_t t) {
    return tagged ? static_cast<std::size_t>(surface.region[t]) : std::size_t{0};
  };

  // Each node goes in the block of the entity of the first triangle that uses it (unused: the first).
  constexpr std::size_t unassigned = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> node_entity(vertex_count, unassigned);
  std::vector<std::vector<std::size_t>> entity_triangles(entity_count);
  for (std::size_t t = 0; t < triangle_count; ++t) {
    const std::size_t entity = entity_of_triangle(t);
    entity_triangles[entity].push_back(t);
    for (const std::uint32_t v : surface.triangles[t]) {
      if (node_entity[v] == unassigned) node_entity[v] = entity;
    }
  }
  std::vector<std::vector<std::size_t>> entity_nodes(entity_count);
  for (std::size_t v = 0; v < vertex_count; ++v) {
    entity_nodes[node_entity[v] == unassigned ? 0 : node_entity[v]].push_back(v);
  }

  std::ostringstream out;
  out.imbue(std::locale::classic());
  out.precision(17);  // %.17g: enough digits to read every double back exactly
  out << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

  std::size_t named = 0;
  for (const std::string& name : surface.region_names) named += name.empty() ? 0 : 1;
  if (named > 0) {
    out << "$PhysicalNames\n" << named << '\n';
    for (std::size_t k = 0; k < surface.region_names.size(); ++k) {
      if (!surface.region_names[k].empty())
        out << "2 " << k + 1 << " \"" << surface.region_names[k] << "\"\n";
    }
    out << "$EndPhysicalNames\n";
  }

  out << "$Entities\n0 0 " << entity_count << " 0\n";
  for (std::size_t e = 0; e < entity_count; ++e) {
    Vec3 low = Vec3::Zero();
    Vec3 high = Vec3::Zero();
    bool first = true;
    for (const std::size_t t : entity_triangles[e]) {
      for (const std::uint32_t v : surface.triangles[t]) {
        low = first ? surface.vertices[v] : Vec3(low.cwiseMin(surface.vertices[v]));
        high = first ? surface.vertices[v] : Vec3(high.cwiseMax(surface.vertices[v]));
        first = false;
      }
    }
    out << e + 1 << ' ' << low.x() << ' ' << low.y() << ' ' << low.z() << ' ' << high.x() << ' ' << high.y()
        << ' ' << high.z();
    if (tagged) {
      out << " 1 " << e + 1;
    } else {
      out << " 0";
    }
    out << " 0\n";  // no bounding curves
  }
  out << "$EndEntities\n";

  std::size_t node_blocks = 0;
  for (const auto& nodes : entity_nodes) node_blocks += nodes.empty() ? 0 : 1;
  out << "$Nodes\n"
      << node_blocks << ' ' << vertex_count << ' ' << (vertex_count > 0 ? 1 : 0) << ' ' << vertex_count
      << '\n';
  for (std::size_t e = 0; e < entity_count; ++e) {
    if (entity_nodes[e].empty()) continue;
    out << "2 " << e + 1 << " 0 " << entity_nodes[e].size() << '\n';
    for (const std::size_t v : entity_nodes[e]) out << v + 1 << '\n';
    for (const std::size_t v : entity_nodes[e]) {
      const Vec3& p = surface.vertices[v];
      out << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
    }
  }
  out << "$EndNodes\n";

  std::size_t element_blocks = 0;
  for (const auto& triangles : entity_triangles) element_blocks += triangles.empty() ? 0 : 1;
  out << "$Elements\n"
      << element_blocks << ' ' << triangle_count << ' ' << (triangle_count > 0 ? 1 : 0) << ' '
      << triangle_count << '\n';
  for (std::size_t e = 0; e < entity_count; ++e) {
    if (entity_triangles[e].empty()) continue;
    out << "2 " << e + 1 << ' ' << triangle_type << ' ' << entity_triangles[e].size() << '\n';
    for (const std::size_t t : entity_triangles[e]) {
      const auto& tri = surface.triangles[t];
      out << t + 1 << ' ' << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << '\n';
    }
  }
  out << "$EndElements\n";

  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) throw std::runtime_error(path + ": cannot open for writing");
  const std::string text = out.str();
  file.write(text.data(), static_cast<std::streamsize>(text.size()));
  file.close();
  if (!file) throw std::runtime_error(path + ": write error");
}

SurfaceTriangulation read_wall_surface(const std::string& path, double length_scale,
                                       double merge_tolerance_m) {
  const std::string extension = lower(std::filesystem::path(path).extension().string());
  if (extension == ".stl") return read_stl(path, length_scale, merge_tolerance_m);
  if (extension == ".msh") return read_gmsh(path, length_scale, merge_tolerance_m);
  const std::string found = extension.empty() ? "no extension" : "the extension '" + extension + "'";
  throw std::runtime_error(path + ": unknown wall mesh file type (" + found +
                           "); expected the extension .stl (STL, ASCII or binary) or .msh (Gmsh MSH 4.1 or "
                           "2.2, ASCII)");
}

}  // namespace silo::dem
