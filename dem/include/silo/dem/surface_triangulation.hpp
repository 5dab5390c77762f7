// A triangulated surface as plain arrays: what a mesh generator, an STL file or a Gmsh MSH file hands
// to the DEM walls.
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
  /// The name of each region tag: region[t] indexes this (region_names[region[t]] is triangle t's
  /// region, e.g. {"barrel", "hopper"} for generate_wall_mesh). Empty when the surface is untagged.
  /// A name may have no triangle left (a named group that was empty in the file); names are unique
  /// for the readers here, and may be empty only for an ASCII STL solid without a name.
  std::vector<std::string> region_names;
};

/// Reads an ASCII or binary STL file. Coincident vertices (within `merge_tolerance_m`) are merged so
/// that neighbouring triangles share vertex and edge identities (needed for edge/vertex contacts).
/// `length_scale` converts the file's length unit to metres (0.001 for a file in mm). Triangles of zero
/// area are dropped.
///
/// Regions: a binary STL is untagged. In an ASCII STL each `solid NAME ... endsolid` block is a
/// region named NAME (the words after `solid`, joined by single spaces); region_names lists the names
/// in order of first appearance, and solids of the same name share a region. A file none of whose
/// solids has a name, or with a single (distinct) solid name, is untagged: one solid's name is an
/// exporter's label ("solid Mesh") more often than a region. An unnamed solid among named ones is
/// the region "".
///
/// Throws std::runtime_error naming the file (and the line, for ASCII) on malformed input.
SurfaceTriangulation read_stl(const std::string& path, double length_scale = 1.0,
                              double merge_tolerance_m = 1e-9);

/// Writes a binary STL file (lengths in metres). Binary STL has no regions: they are not written.
void write_stl(const SurfaceTriangulation& surface, const std::string& path,
               const std::string& header = "silo");

/// Reads a Gmsh MSH file, ASCII format 4.1 or 2.2 (binary MSH is rejected). Only the 3-node
/// triangles (element type 2) are kept; points and lines (types 15, 1, 8 and the higher-order lines)
/// are skipped; any other element type (quadrangles, 6-node triangles, tetrahedra, ...) is an error.
/// Vertices are the nodes the triangles use, in ascending node tag order; triangles come in ascending
/// element tag order with their node order (orientation) as given. Nodes are welded and degenerate
/// triangles dropped exactly as in read_stl, and `length_scale` converts the file's unit to metres.
///
/// Regions: a triangle's region is its physical surface group (MSH 4.1: the first physical tag of its
/// surface entity in $Entities; MSH 2.2: the element's first tag, 0 meaning none). region_names
/// holds the file's 2-D physical groups (named in $PhysicalNames, carried by a surface entity or by a
/// triangle) in ascending physical tag order, each with its $PhysicalNames name or "physical_<tag>"
/// when it has none. A file whose triangles belong to no physical group is untagged; a file where some
/// do and others do not is an error.
///
/// Throws std::runtime_error "PATH:LINE: message" on malformed or unsupported input.
SurfaceTriangulation read_gmsh(const std::string& path, double length_scale = 1.0,
                               double merge_tolerance_m = 1e-9);

/// Writes a Gmsh MSH 4.1 ASCII file (lengths in metres, coordinates with 17 significant digits, so
/// read_gmsh gives the vertices back bit for bit). One surface entity and one physical surface group
/// per region (entity and physical tag k + 1 for region k, named region_names[k] in $PhysicalNames
/// unless that name is empty); an untagged surface is one entity without a physical group. Node tag
/// v + 1 is vertex v and element tag t + 1 is triangle t, so reading the file back gives the same
/// vertices (if every vertex is used by a triangle), triangles, regions and non-empty names.
/// Throws std::invalid_argument for an inconsistent surface (triangle index out of range, non-finite
/// vertex, region tags not matching the triangles or region_names, a name with '"' or a line break),
/// std::runtime_error when the file cannot be written.
void write_gmsh(const SurfaceTriangulation& surface, const std::string& path);

/// Reads a wall surface by the file's extension (case-insensitive): ".stl" with read_stl, ".msh" with
/// read_gmsh. Throws std::runtime_error naming the file and the accepted extensions otherwise.
SurfaceTriangulation read_wall_surface(const std::string& path, double length_scale = 1.0,
                                       double merge_tolerance_m = 1e-9);

}  // namespace silo::dem
