// A triangulated surface as plain arrays: what a mesh generator or an STL file hands to the DEM walls.
#pragma once

#include "silo/dem/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace silo::dem {

struct SurfaceTriangulation {
  std::vector<Vec3> vertices;                           ///< m
  std::vector<std::array<std::uint32_t, 3>> triangles;  ///< indices into vertices, counter-clockwise
                                                        ///< seen from the side the normal points to
  /// Optional region tag per triangle (e.g. barrel = 0, hopper = 1); empty means untagged.
  std::vector<int> region;
};

/// Reads an ASCII or binary STL file. Coincident vertices (within `merge_tolerance_m`) are merged so
/// that neighbouring triangles share vertex and edge identities (needed for edge/vertex contacts).
/// `length_scale` converts the file's length unit to metres (0.001 for a file in mm).
/// Throws std::runtime_error naming the file (and the line, for ASCII) on malformed input.
SurfaceTriangulation read_stl(const std::string& path, double length_scale = 1.0,
                              double merge_tolerance_m = 1e-9);

/// Writes a binary STL file (lengths in metres).
void write_stl(const SurfaceTriangulation& surface, const std::string& path,
               const std::string& header = "silo");

}  // namespace silo::dem
