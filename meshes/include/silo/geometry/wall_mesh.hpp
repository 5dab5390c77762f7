// Triangulated DEM walls generated from the one silo geometry (see silo_geometry.hpp for the
// coordinate convention: z up, z = 0 on the orifice plane, axis x = y = 0).
#pragma once

#include "silo/dem/surface_triangulation.hpp"
#include "silo/geometry/silo_geometry.hpp"

namespace silo::geometry {

struct WallMeshResolution {
  /// Vertices per ring (>= 3). Every ring of the barrel and of the hopper has this many, at the
  /// same angles theta_j = 360 deg j / N.
  unsigned int circumferential_segments = 64;
  /// Longest meridional edge [m]. 0: ring spacing chosen so that each triangle's meridional leg
  /// matches its circumferential chord (right isosceles triangles, aspect ratio near 1); on the cone
  /// the ring radii then grow geometrically, because the chord shrinks with the radius towards the
  /// orifice. > 0: uniform ring spacing, in each part, of at most this length.
  double max_meridional_edge_m = 0.0;
};

/// The INNER surface of the hopper and the barrel as one conforming triangulation.
///
/// Rings of N vertices on the exact circles r(z) (silo_geometry's inner_radius_at), from the orifice
/// ring (z = 0) through the transition ring (z = z_t, shared by the cone and the barrel) to the top
/// ring (z = top); the orifice and top rings are the open boundaries. Each band between two rings is
/// split into N planar quads (the rings are aligned, so each quad is a planar isosceles trapezoid)
/// and each quad into two triangles. The surface is thus exactly the inscribed polygonal prism plus
/// polygonal frustum, whatever the ring spacing.
///
/// Triangles are ordered counter-clockwise seen from the inside, so their right-hand normals point
/// into the silo, towards the axis (the side the material is on). `region` holds 0 (barrel) or
/// 1 (hopper) per triangle, as WallRegion, and `region_names` is {"barrel", "hopper"} (indexed the
/// same way).
///
/// Vertex layout: ring k (k = 0 at the orifice, counted upwards) holds vertices k N .. k N + N - 1,
/// vertex k N + j at angle theta_j.
///
/// Throws std::invalid_argument for an invalid geometry, N < 3 or a negative / non-finite
/// max_meridional_edge_m.
silo::dem::SurfaceTriangulation generate_wall_mesh(const SiloGeometry& geometry,
                                                   const WallMeshResolution& resolution = {});

/// Gives an external wall surface (read_wall_surface) the wall identity of a generated one: after
/// the call, `region` holds WallRegion values (0 barrel, 1 hopper) and `region_names` is
/// {"barrel", "hopper"}. A tagged surface keeps its tags, by name: the names must be "barrel" or
/// "hopper" (any case); an untagged one is tagged from the geometry, each triangle by
/// locate_on_wall of its centroid. Returns how many tagged triangles lie, by the geometry, in the
/// other region (0 for an untagged surface): a mesh that does not fit the described silo shows here.
/// Throws std::invalid_argument naming an unknown region.
std::size_t assign_wall_regions(silo::dem::SurfaceTriangulation& surface, const SiloGeometry& geometry);

/// The gate under the orifice: a flat square plate of side 1.5 x orifice diameter centred on the axis
/// at height z, as two triangles with normal +z (towards the material above it). Untagged (empty
/// `region`): it is not part of the wall.
silo::dem::SurfaceTriangulation generate_gate_mesh(const SiloGeometry& geometry, double z_m = 0.0);

}  // namespace silo::geometry
