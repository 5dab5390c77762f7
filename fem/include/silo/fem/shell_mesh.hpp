// The shell model's mesh: one conforming quadrilateral mesh of the MIDSURFACE of barrel and hopper,
// built from the same silo::geometry::SiloGeometry as the DEM walls.
//
// Midsurface (fem/DESIGN.md, "Midsurface"): the inner wall offset outwards by half the local wall
// thickness along its normal.
//   - barrel: the cylinder r = R_m = R + t_b / 2, from the crease up to the top z_t + H;
//   - hopper: the inner cone offset by t_h / 2 along its outward normal (sin a, -cos a) in (r, z):
//     r_m(z) = r_o + z / tan(a) + t_h / (2 sin a), from the orifice plane z = 0 up to the crease;
//   - crease ring: the intersection of the two offset surfaces, z_c = (R_m - r_m(0)) tan(a). It lies
//     (t/2)(1 - sin a)/cos a below the inner transition z_t when t_b = t_h: the two midsurfaces meet
//     where the two walls' mid-planes meet, as in a welded or moulded junction of two plates.
//   - the hopper's midsurface is cut by the orifice plane z = 0 (the wall ends in that plane, as the
//     DEM walls do), the barrel's by the top plane.
// Ids (constants below): material id = manifold id = region (barrel 0, hopper 1); the crease ring's
// lines carry manifold id 2 (kept by their children under refinement); boundary ids 1 (top rim) and
// 2 (orifice rim). The barrel and the crease use deal.II's CylindricalManifold about z, the hopper a
// ConicalManifold, so refinement and MappingQ put points on the exact surfaces.
#pragma once

#include "silo/geometry/silo_geometry.hpp"

#include <deal.II/base/point.h>
#include <deal.II/base/types.h>
#include <deal.II/grid/tria.h>

#include <vector>

namespace silo::fem {

/// The ids the shell mesh carries.
namespace shell_ids {
constexpr dealii::types::material_id barrel = 0;           ///< = WallRegion::barrel (also its manifold id)
constexpr dealii::types::material_id hopper = 1;           ///< = WallRegion::hopper (also its manifold id)
constexpr dealii::types::manifold_id crease_manifold = 2;  ///< the lines of the crease ring
constexpr dealii::types::boundary_id top_rim = 1;          ///< the barrel's top edge, z = top
constexpr dealii::types::boundary_id orifice_rim = 2;      ///< the hopper's bottom edge, z = 0
}  // namespace shell_ids

/// The midsurface's closed-form description (all lengths in metres).
struct ShellMidsurface {
  double barrel_radius_m;                 ///< R_m = R + t_b / 2
  double orifice_radius_m;                ///< r_m(0) = r_o + t_h / (2 sin a): hopper midsurface at z = 0
  double crease_z_m;                      ///< z_c: height of the crease ring, r_m(z_c) = R_m
  double top_z_m;                         ///< z_t + H: the barrel's top rim
  double hopper_angle_to_horizontal_rad;  ///< a
  double barrel_thickness_m;              ///< t_b
  double hopper_thickness_m;              ///< t_h

  double hopper_radius_at(double z_m) const;  ///< r_m(z) = r_m(0) + z / tan(a), unclamped
  double barrel_height_m() const { return top_z_m - crease_z_m; }  ///< H_m
  double hopper_slant_length_m() const;                            ///< s_m = z_c / sin(a)
  /// 2 pi R_m H_m + pi (R_m + r_m(0)) s_m: the exact midsurface area.
  double area_m2() const;
  double thickness_m(silo::geometry::WallRegion region) const;
};

/// Throws std::invalid_argument if the geometry is invalid (silo::geometry::validate) or if its
/// midsurface degenerates: the hopper's midsurface must meet the barrel's above the orifice plane
/// (R + t_b/2 > r_o + t_h/(2 sin a)) and below the top.
ShellMidsurface shell_midsurface(const silo::geometry::SiloGeometry& geometry);

/// How finely the midsurface is cut.
struct ShellMeshResolution {
  unsigned int circumferential_cells = 16;  ///< around the circumference, >= 4
  /// Cells along the barrel's meridian; 0: near-square cells (the crease ring's cell width).
  unsigned int barrel_meridional_cells = 0;
  /// Cells along the hopper's meridian; 0: near-square cells (the hopper's mean cell width).
  unsigned int hopper_meridional_cells = 0;
  unsigned int global_refinements = 0;  ///< applied after the coarse mesh is built
};

/// The meridional cell counts make_shell_midsurface uses for a resolution (the 0 = auto entries
/// resolved): {barrel, hopper}, before global refinement.
struct MeridionalCells {
  unsigned int barrel;
  unsigned int hopper;
};
MeridionalCells meridional_cells(const ShellMidsurface& midsurface, const ShellMeshResolution& resolution);

/// Builds the midsurface mesh into an EMPTY `triangulation` (throws std::invalid_argument if it is
/// not empty, or for circumferential_cells < 4). The coarse mesh has rings of vertices equally spaced
/// in height on each part (so equally spaced in arc length), the crease ring shared by both parts;
/// cell vertex order is (theta, z) lexicographic, so every cell's normal
/// (d x / d theta) x (d x / d z) points out of the silo. The manifolds are attached to the
/// triangulation (it keeps its own copies).
void make_shell_midsurface(const silo::geometry::SiloGeometry& geometry,
                           const ShellMeshResolution& resolution, dealii::Triangulation<2, 3>& triangulation);

/// The region a cell of the shell mesh belongs to (from its material id).
silo::geometry::WallRegion region_of(const dealii::Triangulation<2, 3>::cell_iterator& cell);

/// Indices of the vertices on the crease ring (the lines of manifold id crease_manifold), sorted:
/// where a ring support at the barrel-hopper junction acts.
std::vector<unsigned int> crease_vertex_indices(const dealii::Triangulation<2, 3>& triangulation);

// ---------------------------------------------------------------------------------------------
// The wall identity of a midsurface point, shared with the DEM walls (silo::geometry::WallLocation
// names a point of the INNER wall surface).
// ---------------------------------------------------------------------------------------------

/// The inner-wall location on the shell normal (the material fibre) through a midsurface point:
/// barrel: same z; hopper: z_inner = z + (t_h/2) cos a. The region is the midsurface's (z >= z_c:
/// barrel, so the crease ring belongs to the barrel as in silo::geometry::locate_on_wall); z is
/// clamped to the region's inner range, which only matters in the "knot" within about t of the
/// crease, where the fibres of both parts run into the junction. theta in [0, 360).
/// Away from the knot this equals silo::geometry::locate_on_wall of the same point (the nearest
/// inner-wall point of a surface point offset along the normal is the foot of that normal).
silo::geometry::WallLocation locate_on_wall(const silo::geometry::SiloGeometry& geometry,
                                            const dealii::Point<3>& midsurface_point);

/// The same for a point of a given cell: the region is the cell's (so a point on the crease ring
/// seen from a hopper cell is in the hopper).
silo::geometry::WallLocation locate_on_wall(const silo::geometry::SiloGeometry& geometry,
                                            const dealii::Triangulation<2, 3>::cell_iterator& cell,
                                            const dealii::Point<3>& point);

/// The inverse: the midsurface point on the fibre through an inner-wall location (z clamped to the
/// region's inner range first, as silo::geometry::wall_point does).
dealii::Point<3> midsurface_point(const silo::geometry::SiloGeometry& geometry,
                                  const silo::geometry::WallLocation& location);

}  // namespace silo::fem
