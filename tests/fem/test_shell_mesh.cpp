// The shell midsurface mesh: exact geometry, conformity across the crease, ids, wall identity.
#include "silo/fem/conical_manifold.hpp"
#include "silo/fem/shell_mesh.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

namespace {

using silo::fem::ShellMeshResolution;
using silo::fem::ShellMidsurface;
using silo::geometry::SiloGeometry;
using silo::geometry::WallRegion;
namespace ids = silo::fem::shell_ids;

constexpr double pi = 3.14159265358979323846;

double radial(const dealii::Point<3>& p) { return std::hypot(p[0], p[1]); }

double midsurface_area(const SiloGeometry& geometry, const ShellMeshResolution& resolution,
                       unsigned int mapping_degree) {
  dealii::Triangulation<2, 3> tria;
  silo::fem::make_shell_midsurface(geometry, resolution, tria);
  const dealii::MappingQ<2, 3> mapping(mapping_degree);
  const dealii::FE_Q<2, 3> fe(1);
  const dealii::QGauss<2> quadrature(mapping_degree + 3);
  dealii::FEValues<2, 3> fe_values(mapping, fe, quadrature, dealii::update_JxW_values);
  double area = 0.0;
  for (const auto& cell : tria.active_cell_iterators()) {
    fe_values.reinit(cell);
    for (const unsigned int q : fe_values.quadrature_point_indices()) area += fe_values.JxW(q);
  }
  return area;
}

TEST(ShellMidsurface, ClosedFormsOfTheReferenceSilo) {
  const SiloGeometry g;  // 150 mm barrel, 40 mm orifice, 55 deg, 3 mm walls
  const ShellMidsurface m = silo::fem::shell_midsurface(g);
  const double alpha = g.hopper_angle_to_horizontal_rad();
  EXPECT_DOUBLE_EQ(m.barrel_radius_m, 0.075 + 0.0015);
  EXPECT_DOUBLE_EQ(m.orifice_radius_m, 0.020 + 0.0015 / std::sin(alpha));
  // The crease ring lies on both offset surfaces...
  EXPECT_NEAR(m.hopper_radius_at(m.crease_z_m), m.barrel_radius_m, 1e-15);
  // ...at distance t/2 from both inner surfaces: from the barrel's line r = R...
  EXPECT_NEAR(m.barrel_radius_m - g.barrel_radius_m(), 0.0015, 1e-15);
  // ...and from the inner cone's meridian (r - r_o) sin a - z cos a = 0 (signed distance outwards).
  const double distance_to_cone =
      (m.barrel_radius_m - g.orifice_radius_m()) * std::sin(alpha) - m.crease_z_m * std::cos(alpha);
  EXPECT_NEAR(distance_to_cone, 0.0015, 1e-15);
  // With equal thicknesses it is (t/2)(1 - sin a)/cos a below the inner transition.
  EXPECT_NEAR(g.transition_z_m() - m.crease_z_m, 0.0015 * (1.0 - std::sin(alpha)) / std::cos(alpha), 1e-15);
  EXPECT_DOUBLE_EQ(m.top_z_m, g.top_z_m());
}

TEST(ShellMidsurface, RejectsADegenerateMidsurface) {
  SiloGeometry g;
  g.orifice_diameter_m = 0.148;  // the hopper's midsurface meets the barrel's below z = 0
  g.hopper_wall_thickness_m = 0.01;
  EXPECT_THROW(silo::fem::shell_midsurface(g), std::invalid_argument);
  g = SiloGeometry{};
  g.barrel_height_m = -1.0;
  EXPECT_THROW(silo::fem::shell_midsurface(g), std::invalid_argument);
}

TEST(ShellMesh, RejectsANonEmptyTriangulationAndTooFewCells) {
  const SiloGeometry g;
  dealii::Triangulation<2, 3> tria;
  ShellMeshResolution coarse;
  coarse.circumferential_cells = 3;
  EXPECT_THROW(silo::fem::make_shell_midsurface(g, coarse, tria), std::invalid_argument);
  silo::fem::make_shell_midsurface(g, ShellMeshResolution{}, tria);
  EXPECT_THROW(silo::fem::make_shell_midsurface(g, ShellMeshResolution{}, tria), std::invalid_argument);
}

TEST(ShellMesh, DefaultCellsAreNearSquare) {
  const SiloGeometry g;
  const ShellMidsurface m = silo::fem::shell_midsurface(g);
  const silo::fem::MeridionalCells n = silo::fem::meridional_cells(m, ShellMeshResolution{});
  const double width = 2.0 * pi * m.barrel_radius_m / 16.0;
  const double barrel_length = m.barrel_height_m() / n.barrel;
  EXPECT_GT(barrel_length / width, 0.8);
  EXPECT_LT(barrel_length / width, 1.25);
  const double hopper_width = pi * (m.barrel_radius_m + m.orifice_radius_m) / 16.0;
  const double hopper_length = m.hopper_slant_length_m() / n.hopper;
  EXPECT_GT(hopper_length / hopper_width, 0.8);
  EXPECT_LT(hopper_length / hopper_width, 1.25);

  dealii::Triangulation<2, 3> tria;
  silo::fem::make_shell_midsurface(g, ShellMeshResolution{}, tria);
  EXPECT_EQ(tria.n_active_cells(), 16u * (n.barrel + n.hopper));
}

// The area of the midsurface with a MappingQ on the manifolds converges to the closed form
// 2 pi R_m H_m + pi (R_m + r_m) s_m at the mapping's rate.
TEST(ShellMesh, AreaConvergesToTheClosedForm) {
  for (const double orifice : {0.040, 0.060}) {
    SiloGeometry g;
    g.orifice_diameter_m = orifice;
    const double exact = silo::fem::shell_midsurface(g).area_m2();
    ShellMeshResolution resolution;
    resolution.circumferential_cells = 8;  // coarse, so that the errors are far above round-off
    resolution.barrel_meridional_cells = 2;
    resolution.hopper_meridional_cells = 1;
    std::vector<double> errors;
    std::printf("orifice %.0f mm, MappingQ(3): refinements, relative area error, rate\n", orifice * 1e3);
    for (unsigned int r = 0; r <= 3; ++r) {
      resolution.global_refinements = r;
      const double error = std::abs(midsurface_area(g, resolution, 3) - exact) / exact;
      const double rate = errors.empty() ? 0.0 : std::log2(errors.back() / error);
      std::printf("  %u  %.3e  %.2f\n", r, error, rate);
      errors.push_back(error);
    }
    EXPECT_LT(errors.back(), 1e-6);
    // The meridians are straight, so only the circumferential arcs carry an error. A degree-p
    // mapping places points to h^(p+1); the area converges faster: observed 6.0 = 2p for p = 3 on
    // these meshes. The bound 5 fails a linear mapping (rate 2) or a flat refinement (rate 0).
    for (std::size_t i = 1; i < errors.size(); ++i) {
      if (errors[i] < 1e-13) break;  // round-off
      EXPECT_GT(std::log2(errors[i - 1] / errors[i]), 5.0) << "refinement " << i;
    }
  }
}

// Refinement through the manifolds keeps every vertex on its exact surface; a flat refinement would
// put the midpoint of a 45 deg chord 1 - cos(22.5 deg) = 7.6 % of the radius inside.
TEST(ShellMesh, VerticesLieOnTheExactSurfacesAfterRefinement) {
  const SiloGeometry g;
  const ShellMidsurface m = silo::fem::shell_midsurface(g);
  ShellMeshResolution resolution;
  resolution.circumferential_cells = 8;
  resolution.global_refinements = 2;
  dealii::Triangulation<2, 3> tria;
  silo::fem::make_shell_midsurface(g, resolution, tria);
  const double tol = 1e-12 * m.barrel_radius_m;
  unsigned int checked = 0;
  for (const auto& cell : tria.active_cell_iterators()) {
    for (const unsigned int v : cell->vertex_indices()) {
      const dealii::Point<3> p = cell->vertex(v);
      if (silo::fem::region_of(cell) == WallRegion::barrel) {
        EXPECT_NEAR(radial(p), m.barrel_radius_m, tol);
        EXPECT_GE(p[2], m.crease_z_m - tol);
        EXPECT_LE(p[2], m.top_z_m + tol);
      } else {
        EXPECT_NEAR(radial(p), m.hopper_radius_at(p[2]), tol);
        EXPECT_GE(p[2], -tol);
        EXPECT_LE(p[2], m.crease_z_m + tol);
      }
      ++checked;
    }
    // The cell centre from the manifold, too.
    const dealii::Point<3> c = cell->center(/*respect_manifold=*/true);
    const double r_exact =
        silo::fem::region_of(cell) == WallRegion::barrel ? m.barrel_radius_m : m.hopper_radius_at(c[2]);
    EXPECT_NEAR(radial(c), r_exact, tol);
  }
  EXPECT_EQ(checked, 4u * tria.n_active_cells());
}

TEST(ConicalManifold, ChartRoundTripAndGradient) {
  const silo::fem::ConicalManifold cone(0.02, 0.0, 0.7);
  const dealii::Point<2> chart(2.5, 0.03);
  const dealii::Point<3> x = cone.push_forward(chart);
  EXPECT_NEAR(radial(x), 0.02 + 0.7 * 0.03, 1e-15);
  EXPECT_NEAR(cone.pull_back(x).distance(chart), 0.0, 1e-14);
  // The gradient against central differences.
  const double h = 1e-6;
  const dealii::DerivativeForm<1, 2, 3> gradient = cone.push_forward_gradient(chart);
  for (unsigned int j = 0; j < 2; ++j) {
    dealii::Point<2> plus = chart;
    dealii::Point<2> minus = chart;
    plus[j] += h;
    minus[j] -= h;
    const dealii::Tensor<1, 3> difference = (cone.push_forward(plus) - cone.push_forward(minus)) / (2.0 * h);
    for (unsigned int i = 0; i < 3; ++i) EXPECT_NEAR(gradient[i][j], difference[i], 1e-8);
  }
  // A new point across the phi = +-pi cut stays on the cone, on the short arc.
  const dealii::Point<3> a = cone.push_forward(dealii::Point<2>(pi - 0.1, 0.01));
  const dealii::Point<3> b = cone.push_forward(dealii::Point<2>(-pi + 0.1, 0.03));
  const dealii::Point<3> mid = cone.get_intermediate_point(a, b, 0.5);
  EXPECT_NEAR(radial(mid), 0.02 + 0.7 * 0.02, 1e-14);
  EXPECT_NEAR(mid[0], -radial(mid), 1e-14);
  EXPECT_THROW(silo::fem::ConicalManifold(0.0, 0.0, 1.0), std::invalid_argument);
}

// One mesh: the crease ring's vertices are shared, so the only boundary is the two rims and no cell
// has a hanging node, also after refinement.
TEST(ShellMesh, ConformingAcrossTheCrease) {
  const SiloGeometry g;
  ShellMeshResolution resolution;
  resolution.circumferential_cells = 12;
  for (unsigned int r = 0; r <= 2; ++r) {
    resolution.global_refinements = r;
    dealii::Triangulation<2, 3> tria;
    silo::fem::make_shell_midsurface(g, resolution, tria);
    const unsigned int n_ring = 12u << r;  // cells around the circumference
    EXPECT_FALSE(tria.has_hanging_nodes());
    // No two vertices at the same place: merging duplicates over the active cells keeps them all.
    std::vector<dealii::Point<3>> vertices = tria.get_vertices();
    std::vector<dealii::CellData<2>> cells;
    for (const auto& cell : tria.active_cell_iterators()) {
      dealii::CellData<2> data;
      data.vertices.resize(4);
      for (const unsigned int v : cell->vertex_indices()) data.vertices[v] = cell->vertex_index(v);
      cells.push_back(data);
    }
    dealii::SubCellData no_subcells;
    std::vector<unsigned int> considered(vertices.size());
    for (unsigned int i = 0; i < considered.size(); ++i) considered[i] = i;
    dealii::GridTools::delete_duplicated_vertices(vertices, cells, no_subcells, considered, 1e-9);
    EXPECT_EQ(vertices.size(), tria.n_used_vertices());
    // Coarse: one ring of n_c vertices per height, the crease ring once.
    if (r == 0) {
      const silo::fem::MeridionalCells n =
          silo::fem::meridional_cells(silo::fem::shell_midsurface(g), resolution);
      EXPECT_EQ(tria.n_vertices(), 12u * (n.barrel + n.hopper + 1));
    }
    // Boundary faces: exactly the two rims.
    unsigned int boundary_faces = 0;
    unsigned int crease_faces_seen = 0;  // each crease face from both sides
    for (const auto& cell : tria.active_cell_iterators())
      for (const unsigned int f : cell->face_indices()) {
        if (cell->face(f)->at_boundary()) {
          ++boundary_faces;
        } else {
          EXPECT_EQ(cell->neighbor(f)->level(), cell->level());
          EXPECT_TRUE(cell->neighbor(f)->is_active());
        }
        if (cell->face(f)->manifold_id() == ids::crease_manifold) {
          ++crease_faces_seen;
          ASSERT_FALSE(cell->face(f)->at_boundary());
          EXPECT_NE(cell->neighbor(f)->material_id(), cell->material_id());
        }
      }
    EXPECT_EQ(boundary_faces, 2 * n_ring);
    EXPECT_EQ(crease_faces_seen, 2 * n_ring);
    // The crease ring: n_ring vertices at r = R_m, z = z_c.
    const ShellMidsurface m = silo::fem::shell_midsurface(g);
    const std::vector<unsigned int> crease = silo::fem::crease_vertex_indices(tria);
    EXPECT_EQ(crease.size(), n_ring);
    for (const unsigned int v : crease) {
      EXPECT_NEAR(tria.get_vertices()[v][2], m.crease_z_m, 1e-14);
      EXPECT_NEAR(radial(tria.get_vertices()[v]), m.barrel_radius_m, 1e-14);
    }
  }
}

// Material id = region, decided by height: barrel above the crease ring, hopper below; every cell's
// normal (theta, z) points out of the silo.
TEST(ShellMesh, RegionIdsMatchHeightsAndNormalsPointOutwards) {
  for (const double orifice : {0.040, 0.050, 0.060}) {
    SiloGeometry g;
    g.orifice_diameter_m = orifice;
    const ShellMidsurface m = silo::fem::shell_midsurface(g);
    ShellMeshResolution resolution;
    resolution.global_refinements = 1;
    dealii::Triangulation<2, 3> tria;
    silo::fem::make_shell_midsurface(g, resolution, tria);
    unsigned int n_barrel = 0;
    unsigned int n_hopper = 0;
    for (const auto& cell : tria.active_cell_iterators()) {
      const dealii::Point<3> c = cell->center(true);
      const bool above = c[2] > m.crease_z_m;
      EXPECT_EQ(cell->material_id(), above ? ids::barrel : ids::hopper);
      EXPECT_EQ(cell->manifold_id(), cell->material_id());
      (above ? n_barrel : n_hopper) += 1;
      const dealii::Tensor<1, 3> dtheta = cell->vertex(1) - cell->vertex(0);
      const dealii::Tensor<1, 3> dz = cell->vertex(2) - cell->vertex(0);
      const dealii::Tensor<1, 3> normal = dealii::cross_product_3d(dtheta, dz);
      EXPECT_GT(normal[0] * c[0] + normal[1] * c[1], 0.0);
    }
    const silo::fem::MeridionalCells n = silo::fem::meridional_cells(m, resolution);
    EXPECT_EQ(n_barrel, 16u * 4u * n.barrel);
    EXPECT_EQ(n_hopper, 16u * 4u * n.hopper);
  }
}

TEST(ShellMesh, RimBoundaryIds) {
  const SiloGeometry g;
  ShellMeshResolution resolution;
  resolution.global_refinements = 1;
  dealii::Triangulation<2, 3> tria;
  silo::fem::make_shell_midsurface(g, resolution, tria);
  const ShellMidsurface m = silo::fem::shell_midsurface(g);
  unsigned int top = 0;
  unsigned int orifice = 0;
  for (const auto& cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      const auto face = cell->face(f);
      if (!face->at_boundary()) continue;
      for (const unsigned int v : face->vertex_indices()) {
        if (face->boundary_id() == ids::top_rim) {
          EXPECT_NEAR(face->vertex(v)[2], g.top_z_m(), 1e-14);
          EXPECT_NEAR(radial(face->vertex(v)), m.barrel_radius_m, 1e-14);
        } else {
          ASSERT_EQ(face->boundary_id(), ids::orifice_rim);
          EXPECT_NEAR(face->vertex(v)[2], 0.0, 1e-14);
          EXPECT_NEAR(radial(face->vertex(v)), m.orifice_radius_m, 1e-14);
        }
      }
      (face->boundary_id() == ids::top_rim ? top : orifice) += 1;
    }
  EXPECT_EQ(top, 32u);
  EXPECT_EQ(orifice, 32u);
  EXPECT_EQ(tria.get_boundary_ids().size(), 2u);
}

// A cell centre's wall location (the inner-wall point on its fibre) maps back to the centre, names
// the cell's region, and is the location silo::geometry gives the DEM walls for the same point.
TEST(ShellMesh, LocateOnWallRoundTripAtCellCentres) {
  SiloGeometry g;
  g.hopper_wall_thickness_m = 0.005;  // unequal thicknesses: the hopper's offset differs
  const ShellMidsurface m = silo::fem::shell_midsurface(g);
  ShellMeshResolution resolution;
  resolution.global_refinements = 1;
  dealii::Triangulation<2, 3> tria;
  silo::fem::make_shell_midsurface(g, resolution, tria);
  for (const auto& cell : tria.active_cell_iterators()) {
    const dealii::Point<3> c = cell->center(true);
    const silo::geometry::WallLocation by_cell = silo::fem::locate_on_wall(g, cell, c);
    const silo::geometry::WallLocation by_point = silo::fem::locate_on_wall(g, c);
    EXPECT_EQ(by_cell.region, silo::fem::region_of(cell));
    EXPECT_EQ(by_point.region, by_cell.region);
    EXPECT_DOUBLE_EQ(by_point.z_m, by_cell.z_m);
    EXPECT_NEAR(silo::fem::midsurface_point(g, by_cell).distance(c), 0.0, 1e-14);
    // The inner-wall point lies on the fibre: midsurface - (t/2) n_out.
    const Eigen::Vector3d inner = silo::geometry::wall_point(g, by_cell);
    const Eigen::Vector3d n_in = silo::geometry::inward_normal(g, by_cell);
    const double half_t = 0.5 * m.thickness_m(by_cell.region);
    for (unsigned int i = 0; i < 3; ++i) EXPECT_NEAR(inner[i] - half_t * n_in[i], c[i], 1e-14);
    // The shared identity: silo::geometry's nearest-point location of the same point.
    const silo::geometry::WallLocation dem =
        silo::geometry::locate_on_wall(g, Eigen::Vector3d(c[0], c[1], c[2]));
    EXPECT_EQ(dem.region, by_cell.region);
    EXPECT_NEAR(dem.z_m, by_cell.z_m, 1e-14);
    EXPECT_NEAR(dem.theta_deg, by_cell.theta_deg, 1e-12);
  }
}

}  // namespace
