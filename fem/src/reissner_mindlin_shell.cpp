#include "silo/fem/reissner_mindlin_shell.hpp"

#include <deal.II/base/quadrature.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_accessor.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/grid/tria_accessor.h>
#include <deal.II/grid/tria_iterator.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_direct.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace silo::fem {

namespace shell_kinematics {
namespace {

using dealii::Tensor;

Tensor<1, 3> column(const dealii::DerivativeForm<1, 2, 3>& j, unsigned int a) {
  Tensor<1, 3> c;
  for (unsigned int i = 0; i < 3; ++i) c[i] = j[i][a];
  return c;
}

/// d a_a / d xi_b.
Tensor<1, 3> column_derivative(const dealii::DerivativeForm<2, 2, 3>& h, unsigned int a, unsigned int b) {
  Tensor<1, 3> c;
  for (unsigned int i = 0; i < 3; ++i) c[i] = h[i][a][b];
  return c;
}

/// [a]x: [a]x b = a x b.
Tensor<2, 3> skew(const Tensor<1, 3>& a) {
  Tensor<2, 3> s;
  s[0][1] = -a[2];
  s[0][2] = a[1];
  s[1][0] = a[2];
  s[1][2] = -a[0];
  s[2][0] = -a[1];
  s[2][1] = a[0];
  return s;
}

Tensor<2, 3> sym(const Tensor<2, 3>& a) { return 0.5 * (a + dealii::transpose(a)); }

}  // namespace

SurfacePoint surface_point(const dealii::DerivativeForm<1, 2, 3>& jacobian,
                           const dealii::DerivativeForm<2, 2, 3>& jacobian_grad) {
  const Tensor<1, 3> a1 = column(jacobian, 0);
  const Tensor<1, 3> a2 = column(jacobian, 1);
  const Tensor<1, 3> c = dealii::cross_product_3d(a1, a2);
  const double c_norm = c.norm();
  if (!(c_norm > 0.0)) throw std::invalid_argument("surface_point: degenerate Jacobian");
  SurfacePoint s;
  s.normal = c / c_norm;
  s.projector = dealii::unit_symmetric_tensor<3>() - dealii::outer_product(s.normal, s.normal);
  // Contravariant base a^a = g^{ab} a_b.
  const double g11 = a1 * a1;
  const double g12 = a1 * a2;
  const double g22 = a2 * a2;
  const double det = g11 * g22 - g12 * g12;
  const Tensor<1, 3> a_up1 = (g22 * a1 - g12 * a2) / det;
  const Tensor<1, 3> a_up2 = (g11 * a2 - g12 * a1) / det;
  // n_,b = P (a_1,b x a_2 + a_1 x a_2,b) / |c|; L = n_,b (x) a^b.
  Tensor<2, 3> l;
  for (unsigned int b = 0; b < 2; ++b) {
    const Tensor<1, 3> c_b = dealii::cross_product_3d(column_derivative(jacobian_grad, 0, b), a2) +
                             dealii::cross_product_3d(a1, column_derivative(jacobian_grad, 1, b));
    const Tensor<1, 3> n_b = s.projector * c_b / c_norm;
    l += dealii::outer_product(n_b, b == 0 ? a_up1 : a_up2);
  }
  s.weingarten = l;
  s.t1 = a1 / a1.norm();
  s.t2 = dealii::cross_product_3d(s.normal, s.t1);
  return s;
}

Tensor<2, 3> membrane_strain(const SurfacePoint& s, const Tensor<2, 3>& grad_u) {
  return sym(s.projector * grad_u * s.projector);
}

Tensor<2, 3> bending_strain(const SurfacePoint& s, const Tensor<2, 3>& grad_u, const Tensor<1, 3>& theta,
                            const Tensor<2, 3>& grad_theta) {
  const Tensor<2, 3> grad_d = skew(theta) * s.weingarten - skew(s.normal) * grad_theta;
  return sym(s.projector * (grad_d + dealii::transpose(grad_u) * s.weingarten) * s.projector);
}

Tensor<1, 3> shear_strain(const SurfacePoint& s, const Tensor<2, 3>& grad_u, const Tensor<1, 3>& theta) {
  return s.projector * (dealii::transpose(grad_u) * s.normal) + dealii::cross_product_3d(theta, s.normal);
}

double drilling_strain(const SurfacePoint& s, const Tensor<2, 3>& grad_u, const Tensor<1, 3>& theta) {
  const double w_n = 0.5 * (s.t2 * (grad_u * s.t1) - s.t1 * (grad_u * s.t2));
  return theta * s.normal - w_n;
}

Tensor<2, 3> plane_stress(const SurfacePoint& s, double youngs_modulus, double poisson_ratio,
                          const Tensor<2, 3>& strain) {
  const double factor = youngs_modulus / (1.0 - poisson_ratio * poisson_ratio);
  return factor * ((1.0 - poisson_ratio) * strain + poisson_ratio * dealii::trace(strain) * s.projector);
}

}  // namespace shell_kinematics

namespace sk = shell_kinematics;

ReissnerMindlinShell::ReissnerMindlinShell(const dealii::Triangulation<2, 3>& triangulation,
                                           std::map<dealii::types::material_id, ShellMaterial> materials,
                                           const ShellParameters& parameters)
    : triangulation_(&triangulation),
      materials_(std::move(materials)),
      parameters_(parameters),
      fe_(dealii::FE_Q<2, 3>(parameters.degree), 3, dealii::FE_Q<2, 3>(parameters.degree), 3),
      mapping_(parameters.degree),
      dof_handler_(triangulation) {
  if (parameters.degree < 1) throw std::invalid_argument("ReissnerMindlinShell: degree must be >= 1");
  for (const auto& [id, m] : materials_) {
    if (!(m.youngs_modulus_Pa > 0.0) || !(m.thickness_m > 0.0) || !(m.poisson_ratio > -1.0) ||
        !(m.poisson_ratio < 0.5))
      throw std::invalid_argument("ReissnerMindlinShell: invalid material for id " +
                                  std::to_string(static_cast<unsigned int>(id)));
  }
}

const ShellMaterial& ReissnerMindlinShell::material_of(dealii::types::material_id id) const {
  const auto it = materials_.find(id);
  if (it == materials_.end())
    throw std::invalid_argument("ReissnerMindlinShell: no material for id " +
                                std::to_string(static_cast<unsigned int>(id)));
  return it->second;
}

void ReissnerMindlinShell::setup_dofs() {
  dof_handler_.distribute_dofs(fe_);
  constraints_.clear();
  nodal_loads_.reinit(dof_handler_.n_dofs());
  solution_.reinit(dof_handler_.n_dofs());
  rhs_.reinit(dof_handler_.n_dofs());
}

double ReissnerMindlinShell::constrain_vertex(const dealii::Point<3>& point,
                                              const dealii::ComponentMask& components) {
  double best = std::numeric_limits<double>::infinity();
  dealii::DoFHandler<2, 3>::active_cell_iterator best_cell;
  unsigned int best_vertex = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    for (const unsigned int v : cell->vertex_indices()) {
      const double d = cell->vertex(v).distance(point);
      if (d < best) {
        best = d;
        best_cell = cell;
        best_vertex = v;
      }
    }
  }
  if (!(best < std::numeric_limits<double>::infinity()))
    throw std::logic_error("constrain_vertex: no cells (call setup_dofs first)");
  const unsigned int per_vertex = fe_.n_dofs_per_vertex();
  for (unsigned int k = 0; k < per_vertex; ++k) {
    const unsigned int component = fe_.system_to_component_index(best_vertex * per_vertex + k).first;
    if (!components[component]) continue;
    const dealii::types::global_dof_index dof = best_cell->vertex_dof_index(best_vertex, k);
    if (!constraints_.is_constrained(dof)) constraints_.add_line(dof);
  }
  return best;
}

void ReissnerMindlinShell::assemble_system(double pressure_Pa) {
  constraints_.close();
  dealii::DynamicSparsityPattern dsp(dof_handler_.n_dofs());
  dealii::DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
  sparsity_.copy_from(dsp);
  stiffness_.reinit(sparsity_);
  rhs_.reinit(dof_handler_.n_dofs());

  const dealii::QGauss<2> quadrature(parameters_.degree + 1);
  dealii::FEValues<2, 3> fe_values(mapping_, fe_, quadrature,
                                   dealii::update_values | dealii::update_gradients |
                                       dealii::update_jacobians | dealii::update_jacobian_grads |
                                       dealii::update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  dealii::FullMatrix<double> cell_matrix(n, n);
  dealii::Vector<double> cell_rhs(n);
  std::vector<dealii::types::global_dof_index> dof_indices(n);
  std::vector<dealii::Tensor<2, 3>> e(n), ce(n), k(n), ck(n);
  std::vector<dealii::Tensor<1, 3>> g(n);
  std::vector<double> d(n);
  std::vector<unsigned int> component(n);
  for (unsigned int i = 0; i < n; ++i) component[i] = fe_.system_to_component_index(i).first;

  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    const ShellMaterial& m = material_of(cell->material_id());
    const double t = m.thickness_m;
    const double shear_modulus = m.youngs_modulus_Pa / (2.0 * (1.0 + m.poisson_ratio));
    const double shear_stiffness = parameters_.shear_correction * shear_modulus * t;
    const double drilling_stiffness = parameters_.drilling_factor * shear_modulus * t;
    const double bending_factor = t * t * t / 12.0;
    fe_values.reinit(cell);
    cell_matrix = 0.0;
    cell_rhs = 0.0;
    for (const unsigned int q : fe_values.quadrature_point_indices()) {
      const sk::SurfacePoint s = sk::surface_point(fe_values.jacobian(q), fe_values.jacobian_grad(q));
      for (unsigned int i = 0; i < n; ++i) {
        const unsigned int c = component[i];
        const double phi = fe_values.shape_value(i, q);
        const dealii::Tensor<1, 3> grad_phi = fe_values.shape_grad(i, q);
        dealii::Tensor<1, 3> unit;
        unit[c % 3] = 1.0;
        dealii::Tensor<2, 3> grad_u, grad_theta;
        dealii::Tensor<1, 3> theta;
        if (c < 3) {
          grad_u = dealii::outer_product(unit, grad_phi);
        } else {
          theta = phi * unit;
          grad_theta = dealii::outer_product(unit, grad_phi);
        }
        e[i] = sk::membrane_strain(s, grad_u);
        k[i] = sk::bending_strain(s, grad_u, theta, grad_theta);
        g[i] = sk::shear_strain(s, grad_u, theta);
        d[i] = sk::drilling_strain(s, grad_u, theta);
        ce[i] = sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio, e[i]);
        ck[i] = sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio, k[i]);
      }
      const double jxw = fe_values.JxW(q);
      for (unsigned int i = 0; i < n; ++i) {
        for (unsigned int j = i; j < n; ++j) {
          const double value = t * dealii::scalar_product(ce[i], e[j]) +
                               bending_factor * dealii::scalar_product(ck[i], k[j]) +
                               shear_stiffness * (g[i] * g[j]) + drilling_stiffness * d[i] * d[j];
          cell_matrix(i, j) += value * jxw;
        }
        if (component[i] < 3 && pressure_Pa != 0.0)
          cell_rhs(i) += pressure_Pa * s.normal[component[i]] * fe_values.shape_value(i, q) * jxw;
      }
    }
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = 0; j < i; ++j) cell_matrix(i, j) = cell_matrix(j, i);
    cell->get_dof_indices(dof_indices);
    constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dof_indices, stiffness_, rhs_);
  }

  // Nodal loads: a load on a constrained DoF goes to its reaction (distributed like a cell vector).
  if (nodal_loads_.size() != dof_handler_.n_dofs())
    throw std::logic_error("assemble_system: nodal_loads() has the wrong size");
  for (dealii::types::global_dof_index i = 0; i < nodal_loads_.size(); ++i) {
    if (nodal_loads_[i] == 0.0) continue;
    dealii::Vector<double> one(1);
    one[0] = nodal_loads_[i];
    const std::vector<dealii::types::global_dof_index> index{i};
    constraints_.distribute_local_to_global(one, index, rhs_);
  }
}

void ReissnerMindlinShell::solve() {
  dealii::SparseDirectUMFPACK direct;
  direct.initialize(stiffness_);
  direct.vmult(solution_, rhs_);
  constraints_.distribute(solution_);
}

double ReissnerMindlinShell::energy(const dealii::Vector<double>& field) const {
  return 0.5 * stiffness_.matrix_norm_square(field);
}

ShellPointResult ReissnerMindlinShell::result_at(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                                                 const dealii::Point<2>& unit_point) const {
  const dealii::Quadrature<2> quadrature(unit_point);
  dealii::FEValues<2, 3> fe_values(mapping_, fe_, quadrature,
                                   dealii::update_values | dealii::update_gradients |
                                       dealii::update_jacobians | dealii::update_jacobian_grads |
                                       dealii::update_quadrature_points);
  fe_values.reinit(cell);
  const dealii::FEValuesExtractors::Vector u_ex(0);
  const dealii::FEValuesExtractors::Vector theta_ex(3);
  std::vector<dealii::Tensor<1, 3>> u(1), theta(1);
  std::vector<dealii::Tensor<2, 3>> grad_u(1), grad_theta(1);
  fe_values[u_ex].get_function_values(solution_, u);
  fe_values[theta_ex].get_function_values(solution_, theta);
  fe_values[u_ex].get_function_gradients(solution_, grad_u);
  fe_values[theta_ex].get_function_gradients(solution_, grad_theta);

  const ShellMaterial& m = material_of(cell->material_id());
  const double t = m.thickness_m;
  const double shear_modulus = m.youngs_modulus_Pa / (2.0 * (1.0 + m.poisson_ratio));
  const sk::SurfacePoint s = sk::surface_point(fe_values.jacobian(0), fe_values.jacobian_grad(0));
  ShellPointResult r;
  r.position = fe_values.quadrature_point(0);
  r.normal = s.normal;
  r.displacement = u[0];
  r.rotation = theta[0];
  r.membrane_force =
      t * sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio, sk::membrane_strain(s, grad_u[0]));
  r.bending_moment =
      (t * t * t / 12.0) * sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio,
                                            sk::bending_strain(s, grad_u[0], theta[0], grad_theta[0]));
  r.shear_force = parameters_.shear_correction * shear_modulus * t * sk::shear_strain(s, grad_u[0], theta[0]);
  r.thickness_m = t;
  return r;
}

}  // namespace silo::fem
