// Shell obstacle-course benchmarks (MacNeal-Harder / Belytschko et al. 1985) for the
// Reissner-Mindlin shell: Scordelis-Lo roof and pinched cylinder with end diaphragms
// (shared/REFERENCE.md "Shells"). Each prints its convergence table; results/fem/shell_benchmarks.md.
#include "silo/fem/reissner_mindlin_shell.hpp"

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_accessor.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/manifold_lib.h>
#include <deal.II/grid/tria.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_description.h>
#include <deal.II/grid/tria_iterator.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <map>
#include <vector>

namespace {

using silo::fem::ReissnerMindlinShell;
using silo::fem::ShellMaterial;
using silo::fem::ShellParameters;

constexpr double pi = 3.14159265358979323846;

// Boundary ids of the patch.
constexpr dealii::types::boundary_id phi_begin = 0;
constexpr dealii::types::boundary_id phi_end = 1;
constexpr dealii::types::boundary_id z_begin = 2;
constexpr dealii::types::boundary_id z_end = 3;

/// A cylindrical patch r = radius, phi0 <= phi <= phi1, 0 <= z <= length, n_phi x n_z cells,
/// (phi, z)-lexicographic so the normal points outwards; CylindricalManifold about z.
/// Boundary ids: phi_begin, phi_end, z_begin, z_end.
void make_cylinder_patch(double radius, double phi0, double phi1, double length, unsigned int n_phi,
                         unsigned int n_z, dealii::Triangulation<2, 3>& tria) {
  std::vector<dealii::Point<3>> vertices;
  for (unsigned int j = 0; j <= n_z; ++j)
    for (unsigned int i = 0; i <= n_phi; ++i) {
      const double phi = phi0 + (phi1 - phi0) * i / n_phi;
      vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), length * j / n_z);
    }
  std::vector<dealii::CellData<2>> cells;
  for (unsigned int j = 0; j < n_z; ++j)
    for (unsigned int i = 0; i < n_phi; ++i) {
      dealii::CellData<2> cell;
      cell.vertices[0] = j * (n_phi + 1) + i;
      cell.vertices[1] = j * (n_phi + 1) + i + 1;
      cell.vertices[2] = (j + 1) * (n_phi + 1) + i;
      cell.vertices[3] = (j + 1) * (n_phi + 1) + i + 1;
      cell.material_id = 0;
      cells.push_back(cell);
    }
  tria.create_triangulation(vertices, cells, dealii::SubCellData());
  tria.set_all_manifold_ids(0);
  tria.set_manifold(
      0, dealii::CylindricalManifold<2, 3>(dealii::Tensor<1, 3>({0.0, 0.0, 1.0}), dealii::Point<3>()));
  const double tol = 1e-9 * (radius + length);
  for (const auto& cell : tria.active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary()) continue;
      const dealii::Point<3> a = cell->face(f)->vertex(0), b = cell->face(f)->vertex(1);
      if (std::abs(a[2]) < tol && std::abs(b[2]) < tol)
        cell->face(f)->set_boundary_id(z_begin);
      else if (std::abs(a[2] - length) < tol && std::abs(b[2] - length) < tol)
        cell->face(f)->set_boundary_id(z_end);
      else if (std::abs(std::atan2(a[1], a[0]) - phi0) < 1e-9)
        cell->face(f)->set_boundary_id(phi_begin);
      else
        cell->face(f)->set_boundary_id(phi_end);
    }
}

/// Constrains to zero the given components of every DoF on the faces with boundary id `id`.
void constrain_boundary(ReissnerMindlinShell& shell, dealii::types::boundary_id id,
                        std::initializer_list<unsigned int> components) {
  const auto& fe = shell.fe();
  std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_face());
  for (const auto& cell : shell.dof_handler().active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != id) continue;
      cell->face(f)->get_dof_indices(dofs);
      for (unsigned int i = 0; i < dofs.size(); ++i) {
        const unsigned int c = fe.face_system_to_component_index(i).first;
        bool selected = false;
        for (const unsigned int s : components) selected = selected || s == c;
        if (selected && !shell.constraints().is_constrained(dofs[i])) shell.constraints().add_line(dofs[i]);
      }
    }
}

/// Adds the consistent load of a uniform force per unit area `f` into nodal_loads().
void add_area_load(ReissnerMindlinShell& shell, const dealii::Tensor<1, 3>& f) {
  const auto& fe = shell.fe();
  const dealii::QGauss<2> quadrature(fe.degree + 1);
  dealii::FEValues<2, 3> fe_values(shell.mapping(), fe, quadrature,
                                   dealii::update_values | dealii::update_JxW_values);
  std::vector<dealii::types::global_dof_index> dofs(fe.n_dofs_per_cell());
  for (const auto& cell : shell.dof_handler().active_cell_iterators()) {
    fe_values.reinit(cell);
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < fe.n_dofs_per_cell(); ++i) {
      const unsigned int c = fe.system_to_component_index(i).first;
      if (c >= 3) continue;
      double value = 0.0;
      for (const unsigned int q : fe_values.quadrature_point_indices())
        value += f[c] * fe_values.shape_value(i, q) * fe_values.JxW(q);
      shell.nodal_loads()[dofs[i]] += value;
    }
  }
}

/// The solution's displacement at the mesh vertex nearest to `point`.
dealii::Tensor<1, 3> displacement_at_vertex(const ReissnerMindlinShell& shell,
                                            const dealii::Point<3>& point) {
  double best = 1e300;
  dealii::Tensor<1, 3> u;
  const auto& fe = shell.fe();
  for (const auto& cell : shell.dof_handler().active_cell_iterators())
    for (const unsigned int v : cell->vertex_indices()) {
      const double d = cell->vertex(v).distance(point);
      if (d >= best) continue;
      best = d;
      for (unsigned int k = 0; k < fe.n_dofs_per_vertex(); ++k) {
        const unsigned int c = fe.system_to_component_index(v * fe.n_dofs_per_vertex() + k).first;
        if (c < 3) u[c] = shell.solution()[cell->vertex_dof_index(v, k)];
      }
    }
  EXPECT_LT(best, 1e-9);
  return u;
}

/// Scordelis-Lo roof, quarter model: R 25, L 50, t 0.25, E 4.32e8, nu 0, 90 per unit area downward
/// (-y), 40 deg half-angle about the crown phi = 90 deg, axis z. Model: phi in [50, 90] deg,
/// z in [0, 25] (z = 0 the midspan symmetry plane, z = 25 the diaphragm). Returns the downward
/// displacement at the midpoint of the free edge (phi = 50 deg, z = 0).
double scordelis_lo(unsigned int degree, unsigned int n) {
  const double radius = 25.0, half_length = 25.0;
  const double phi0 = (90.0 - 40.0) * pi / 180.0;
  dealii::Triangulation<2, 3> tria;
  make_cylinder_patch(radius, phi0, 0.5 * pi, half_length, n, n, tria);
  ShellParameters parameters;
  parameters.degree = degree;
  ReissnerMindlinShell shell(tria, {{0, ShellMaterial{4.32e8, 0.0, 0.25}}}, parameters);
  shell.setup_dofs();
  constrain_boundary(shell, z_end, {0, 1, 5});    // rigid diaphragm: u_x = u_y = 0 (theta_z = 0)
  constrain_boundary(shell, z_begin, {2, 3, 4});  // symmetry z = 0: u_z = theta_x = theta_y = 0
  constrain_boundary(shell, phi_end, {0, 4, 5});  // symmetry x = 0: u_x = theta_y = theta_z = 0
  add_area_load(shell, dealii::Tensor<1, 3>({0.0, -90.0, 0.0}));
  shell.assemble_system();
  shell.solve();
  const dealii::Tensor<1, 3> u =
      displacement_at_vertex(shell, dealii::Point<3>(radius * std::cos(phi0), radius * std::sin(phi0), 0.0));
  const double w = -u[1];
  std::printf("Scordelis-Lo  p = %u  %2u x %2u  %6u DoFs  w = %.6f  w / 0.3024 = %.4f\n", degree, n, n,
              shell.dof_handler().n_dofs(), w, w / 0.3024);
  std::fflush(stdout);
  return w;
}

/// Pinched cylinder with end diaphragms, octant model: R 300, L 600, t 3, E 3e6, nu 0.3, two
/// opposite radial point loads P = 1 at midspan (x = +-R). Model: phi in [0, 90] deg, z in [0, 300]
/// (z = 0 the midspan plane, z = 300 the diaphragm); load P / 4 along -x at (R, 0, 0). Returns the
/// inward radial displacement under the load.
double pinched_cylinder(unsigned int degree, unsigned int n) {
  const double radius = 300.0, half_length = 300.0;
  dealii::Triangulation<2, 3> tria;
  make_cylinder_patch(radius, 0.0, 0.5 * pi, half_length, n, n, tria);
  ShellParameters parameters;
  parameters.degree = degree;
  ReissnerMindlinShell shell(tria, {{0, ShellMaterial{3e6, 0.3, 3.0}}}, parameters);
  shell.setup_dofs();
  constrain_boundary(shell, z_end, {0, 1, 5});      // rigid diaphragm: u_x = u_y = 0 (theta_z = 0)
  constrain_boundary(shell, z_begin, {2, 3, 4});    // symmetry z = 0
  constrain_boundary(shell, phi_begin, {1, 3, 5});  // symmetry y = 0: u_y = theta_x = theta_z = 0
  constrain_boundary(shell, phi_end, {0, 4, 5});    // symmetry x = 0: u_x = theta_y = theta_z = 0
  // P / 4 along -x on the u_x DoF of the vertex at (R, 0, 0).
  const dealii::Point<3> load_point(radius, 0.0, 0.0);
  const auto& fe = shell.fe();
  bool found = false;
  for (const auto& cell : shell.dof_handler().active_cell_iterators())
    for (const unsigned int v : cell->vertex_indices())
      if (!found && cell->vertex(v).distance(load_point) < 1e-9) {
        for (unsigned int k = 0; k < fe.n_dofs_per_vertex(); ++k)
          if (fe.system_to_component_index(v * fe.n_dofs_per_vertex() + k).first == 0)
            shell.nodal_loads()[cell->vertex_dof_index(v, k)] = -0.25;
        found = true;
      }
  EXPECT_TRUE(found);
  shell.assemble_system();
  shell.solve();
  const double w = -displacement_at_vertex(shell, load_point)[0];
  std::printf("Pinched cyl.  p = %u  %2u x %2u  %6u DoFs  w = %.6e  w / 1.82488e-5 = %.4f\n", degree, n, n,
              shell.dof_handler().n_dofs(), w, w / 1.82488e-5);
  std::fflush(stdout);
  return w;
}

TEST(ShellBenchmarks, ScordelisLoRoof) {
  double finest = 0.0;
  for (const unsigned int degree : {2u, 3u, 4u})
    for (const unsigned int n : {4u, 8u, 16u}) {
      const double w = scordelis_lo(degree, n);
      if (degree == 4 && n == 16) finest = w;
    }
  EXPECT_NEAR(finest, 0.3024, 0.02 * 0.3024);
}

TEST(ShellBenchmarks, PinchedCylinderWithEndDiaphragms) {
  double finest = 0.0;
  for (const unsigned int degree : {2u, 3u, 4u})
    for (const unsigned int n : {4u, 8u, 16u}) {
      const double w = pinched_cylinder(degree, n);
      if (degree == 4 && n == 16) finest = w;
    }
  EXPECT_NEAR(finest, 1.82488e-5, 0.05 * 1.82488e-5);
}

}  // namespace
