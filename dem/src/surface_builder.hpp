// Internal to the DEM core's mesh readers (stl_io.cpp, gmsh_io.cpp): vertex welding and the assembly of
// a SurfaceTriangulation with degenerate triangles dropped. Not installed, not part of the API.
#pragma once

#include "silo/dem/surface_triangulation.hpp"
#include "silo/dem/types.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace silo::dem::detail {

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

/// Collects the triangles of a file, welding their vertices, and drops degenerate ones, keeping each
/// triangle's region tag in step.
class SurfaceBuilder {
public:
  SurfaceBuilder(double length_scale, double merge_tolerance_m, const std::string& path)
      : length_scale_(length_scale), welder_(surface_.vertices, merge_tolerance_m, path) {}

  /// The welded index of a point given in file units (scaled to metres here).
  std::uint32_t add_vertex(const Vec3& point_in_file_units) {
    return welder_.index_of(length_scale_ * point_in_file_units);
  }

  /// A triangle of indices returned by add_vertex, with its region tag (ignored unless finish is
  /// given region names).
  void add_triangle(const std::array<std::uint32_t, 3>& welded_corners, int region = -1) {
    surface_.triangles.push_back(welded_corners);
    regions_.push_back(region);
  }

  void add_triangle(const std::array<Vec3, 3>& corners_in_file_units, int region = -1) {
    std::array<std::uint32_t, 3> triangle{};
    for (std::size_t c = 0; c < 3; ++c) triangle[c] = add_vertex(corners_in_file_units[c]);
    add_triangle(triangle, region);
  }

  /// Drops triangles of zero area (two corners welded into one, or three collinear corners) and the
  /// vertices no triangle uses; keeps the order and orientation of the others. With region names,
  /// the surface is tagged: each kept triangle keeps its region (which must index region_names);
  /// without, it is untagged.
  SurfaceTriangulation finish(std::vector<std::string> region_names = {}) {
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
    std::size_t kept_triangles = 0;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
      if (degenerate(triangles[t])) continue;
      triangles[kept_triangles] = triangles[t];
      regions_[kept_triangles] = regions_[t];
      ++kept_triangles;
    }
    triangles.resize(kept_triangles);
    regions_.resize(kept_triangles);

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

    if (!region_names.empty()) {
      for (const int r : regions_) {
        if (r < 0 || static_cast<std::size_t>(r) >= region_names.size()) {
          throw std::logic_error("SurfaceBuilder: region tag without a name");
        }
      }
      surface_.region = std::move(regions_);
      surface_.region_names = std::move(region_names);
    }
    return std::move(surface_);
  }

private:
  double length_scale_;
  SurfaceTriangulation surface_;
  std::vector<int> regions_;
  VertexWelder welder_;
};

}  // namespace silo::dem::detail
