#include "silo/fem/shell_mesh.hpp"

#include "silo/fem/conical_manifold.hpp"

#include <deal.II/base/numbers.h>
#include <deal.II/base/tensor.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/grid/tria_iterator.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>

namespace silo::fem {

using silo::geometry::SiloGeometry;
using silo::geometry::WallLocation;
using silo::geometry::WallRegion;

namespace {

constexpr double pi = dealii::numbers::PI;

double theta_deg_of(double x, double y) {
  if (x == 0.0 && y == 0.0) return 0.0;
  double theta = std::atan2(y, x) * 180.0 / pi;
  if (theta < 0.0) theta += 360.0;
  if (theta >= 360.0) theta -= 360.0;
  return theta;
}

unsigned int at_least_one(double cells) {
  return std::max(1u, static_cast<unsigned int>(std::lround(cells)));
}

WallLocation location_in_region(const SiloGeometry& geometry, WallRegion region,
                                const dealii::Point<3>& point) {
  const double theta = theta_deg_of(point[0], point[1]);
  if (region == WallRegion::barrel) {
    const double z = std::clamp(point[2], geometry.transition_z_m(), geometry.top_z_m());
    return {WallRegion::barrel, z, theta};
  }
  // The hopper's fibre: inner point = midsurface point - (t_h/2) n_out, n_out = (sin a, -cos a).
  const double half_t = 0.5 * geometry.hopper_wall_thickness_m;
  const double z_inner = point[2] + half_t * std::cos(geometry.hopper_angle_to_horizontal_rad());
  return {WallRegion::hopper, std::clamp(z_inner, 0.0, geometry.transition_z_m()), theta};
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// ShellMidsurface
// ---------------------------------------------------------------------------------------------

double ShellMidsurface::hopper_radius_at(double z_m) const {
  return orifice_radius_m + z_m / std::tan(hopper_angle_to_horizontal_rad);
}

double ShellMidsurface::hopper_slant_length_m() const {
  return crease_z_m / std::sin(hopper_angle_to_horizontal_rad);
}

double ShellMidsurface::area_m2() const {
  return 2.0 * pi * barrel_radius_m * barrel_height_m() +
         pi * (barrel_radius_m + orifice_radius_m) * hopper_slant_length_m();
}

double ShellMidsurface::thickness_m(WallRegion region) const {
  return region == WallRegion::barrel ? barrel_thickness_m : hopper_thickness_m;
}

ShellMidsurface shell_midsurface(const SiloGeometry& geometry) {
  silo::geometry::validate(geometry);
  ShellMidsurface m{};
  const double alpha = geometry.hopper_angle_to_horizontal_rad();
  m.hopper_angle_to_horizontal_rad = alpha;
  m.barrel_thickness_m = geometry.barrel_wall_thickness_m;
  m.hopper_thickness_m = geometry.hopper_wall_thickness_m;
  m.barrel_radius_m = geometry.barrel_radius_m() + 0.5 * geometry.barrel_wall_thickness_m;
  // The inner cone's meridian through (r_o, 0) offset by h = t_h/2 along (sin a, -cos a) passes
  // through (r_o + h sin a, -h cos a) with slope dr/dz = 1/tan a, so at z = 0:
  // r_o + h sin a + h cos a / tan a = r_o + h / sin a.
  m.orifice_radius_m = geometry.orifice_radius_m() + 0.5 * geometry.hopper_wall_thickness_m / std::sin(alpha);
  m.crease_z_m = (m.barrel_radius_m - m.orifice_radius_m) * std::tan(alpha);
  m.top_z_m = geometry.top_z_m();
  if (!(m.crease_z_m > 0.0))
    throw std::invalid_argument(
        "shell_midsurface: the hopper's midsurface does not meet the barrel's above the orifice "
        "plane (R + t_b/2 <= r_o + t_h/(2 sin a)); crease z = " +
        std::to_string(m.crease_z_m));
  if (!(m.crease_z_m < m.top_z_m))
    throw std::invalid_argument("shell_midsurface: the crease ring (z = " + std::to_string(m.crease_z_m) +
                                ") is not below the top rim");
  return m;
}

MeridionalCells meridional_cells(const ShellMidsurface& m, const ShellMeshResolution& resolution) {
  const double n_c = resolution.circumferential_cells;
  // Near-square cells: the barrel's cells as long as the crease ring's cells are wide; the hopper's
  // as long as its cells are wide at its mean radius.
  const double width_barrel = 2.0 * pi * m.barrel_radius_m / n_c;
  const double width_hopper = pi * (m.barrel_radius_m + m.orifice_radius_m) / n_c;
  MeridionalCells cells{};
  cells.barrel = resolution.barrel_meridional_cells != 0 ? resolution.barrel_meridional_cells
                                                         : at_least_one(m.barrel_height_m() / width_barrel);
  cells.hopper = resolution.hopper_meridional_cells != 0
                     ? resolution.hopper_meridional_cells
                     : at_least_one(m.hopper_slant_length_m() / width_hopper);
  return cells;
}

// ---------------------------------------------------------------------------------------------
// The mesh
// ---------------------------------------------------------------------------------------------

void make_shell_midsurface(const SiloGeometry& geometry, const ShellMeshResolution& resolution,
                           dealii::Triangulation<2, 3>& triangulation) {
  if (triangulation.n_cells() != 0)
    throw std::invalid_argument("make_shell_midsurface: the triangulation must be empty");
  if (resolution.circumferential_cells < 4)
    throw std::invalid_argument("make_shell_midsurface: circumferential_cells must be >= 4, got " +
                                std::to_string(resolution.circumferential_cells));
  const ShellMidsurface m = shell_midsurface(geometry);
  const MeridionalCells n_mer = meridional_cells(m, resolution);
  const unsigned int n_c = resolution.circumferential_cells;
  const unsigned int n_rings = n_mer.hopper + n_mer.barrel + 1;  // the crease ring counted once

  // Rings bottom to top: hopper rings k = 0 .. n_h (z from 0 to z_c), then barrel rings up to the
  // top. Ring n_h is the crease, shared: that is what makes the mesh conforming across it.
  std::vector<dealii::Point<3>> vertices;
  vertices.reserve(static_cast<std::size_t>(n_rings) * n_c);
  for (unsigned int k = 0; k < n_rings; ++k) {
    double z = 0.0;
    double r = 0.0;
    if (k < n_mer.hopper) {
      z = m.crease_z_m * k / n_mer.hopper;
      r = m.hopper_radius_at(z);
    } else if (k == n_mer.hopper) {
      z = m.crease_z_m;
      r = m.barrel_radius_m;  // = hopper_radius_at(z_c) up to round-off: take the barrel's exactly
    } else {
      z = m.crease_z_m + m.barrel_height_m() * (k - n_mer.hopper) / n_mer.barrel;
      if (k + 1 == n_rings) z = m.top_z_m;
      r = m.barrel_radius_m;
    }
    for (unsigned int j = 0; j < n_c; ++j) {
      const double phi = 2.0 * pi * j / n_c;
      vertices.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
    }
  }

  std::vector<dealii::CellData<2>> cells;
  cells.reserve(static_cast<std::size_t>(n_rings - 1) * n_c);
  for (unsigned int k = 0; k + 1 < n_rings; ++k) {
    for (unsigned int j = 0; j < n_c; ++j) {
      const unsigned int j1 = (j + 1) % n_c;
      dealii::CellData<2> cell;
      cell.vertices = {k * n_c + j, k * n_c + j1, (k + 1) * n_c + j, (k + 1) * n_c + j1};
      cell.material_id = k < n_mer.hopper ? shell_ids::hopper : shell_ids::barrel;
      cell.manifold_id = cell.material_id;
      cells.push_back(cell);
    }
  }
  triangulation.create_triangulation(vertices, cells, dealii::SubCellData());

  // Faces: the manifold of their cell; the crease ring's lines their own id; the rims their ids.
  for (const auto& cell : triangulation.active_cell_iterators()) {
    for (const unsigned int f : cell->face_indices()) {
      const auto face = cell->face(f);
      if (face->at_boundary()) {
        face->set_manifold_id(cell->material_id());
        face->set_boundary_id(cell->material_id() == shell_ids::barrel ? shell_ids::top_rim
                                                                       : shell_ids::orifice_rim);
      } else if (cell->neighbor(f)->material_id() != cell->material_id()) {
        face->set_manifold_id(shell_ids::crease_manifold);
      } else if (face->manifold_id() != shell_ids::crease_manifold) {
        face->set_manifold_id(cell->material_id());
      }
    }
  }

  const dealii::Tensor<1, 3> axis({0.0, 0.0, 1.0});
  const dealii::Point<3> origin;
  triangulation.set_manifold(shell_ids::barrel, dealii::CylindricalManifold<2, 3>(axis, origin));
  triangulation.set_manifold(shell_ids::crease_manifold, dealii::CylindricalManifold<2, 3>(axis, origin));
  triangulation.set_manifold(
      shell_ids::hopper,
      ConicalManifold(m.orifice_radius_m, 0.0, 1.0 / std::tan(m.hopper_angle_to_horizontal_rad)));

  triangulation.refine_global(resolution.global_refinements);
}

WallRegion region_of(const dealii::Triangulation<2, 3>::cell_iterator& cell) {
  return cell->material_id() == shell_ids::hopper ? WallRegion::hopper : WallRegion::barrel;
}

std::vector<unsigned int> crease_vertex_indices(const dealii::Triangulation<2, 3>& triangulation) {
  std::set<unsigned int> indices;
  for (const auto& cell : triangulation.active_cell_iterators())
    for (const unsigned int f : cell->face_indices())
      if (cell->face(f)->manifold_id() == shell_ids::crease_manifold)
        for (const unsigned int v : cell->face(f)->vertex_indices())
          indices.insert(cell->face(f)->vertex_index(v));
  return {indices.begin(), indices.end()};
}

// ---------------------------------------------------------------------------------------------
// Wall identity
// ---------------------------------------------------------------------------------------------

WallLocation locate_on_wall(const SiloGeometry& geometry, const dealii::Point<3>& point) {
  const ShellMidsurface m = shell_midsurface(geometry);
  const WallRegion region = point[2] >= m.crease_z_m ? WallRegion::barrel : WallRegion::hopper;
  return location_in_region(geometry, region, point);
}

WallLocation locate_on_wall(const SiloGeometry& geometry,
                            const dealii::Triangulation<2, 3>::cell_iterator& cell,
                            const dealii::Point<3>& point) {
  return location_in_region(geometry, region_of(cell), point);
}

dealii::Point<3> midsurface_point(const SiloGeometry& geometry, const WallLocation& location) {
  const ShellMidsurface m = shell_midsurface(geometry);
  const double theta = location.theta_deg * pi / 180.0;
  double z = 0.0;
  double r = 0.0;
  if (location.region == WallRegion::barrel) {
    z = std::clamp(location.z_m, geometry.transition_z_m(), geometry.top_z_m());
    r = m.barrel_radius_m;
  } else {
    const double z_inner = std::clamp(location.z_m, 0.0, geometry.transition_z_m());
    z = z_inner - 0.5 * geometry.hopper_wall_thickness_m * std::cos(m.hopper_angle_to_horizontal_rad);
    r = m.hopper_radius_at(z);
  }
  return {r * std::cos(theta), r * std::sin(theta), z};
}

}  // namespace silo::fem
