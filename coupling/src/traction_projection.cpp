#include "silo/coupling/traction_projection.hpp"

#include <deal.II/base/quadrature.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace silo::coupling {

namespace {

/// The cell of `handler` that is `cell` of the same triangulation.
dealii::DoFHandler<2, 3>::active_cell_iterator same_cell(
    const dealii::DoFHandler<2, 3>::active_cell_iterator& cell, const dealii::DoFHandler<2, 3>& handler) {
  return dealii::DoFHandler<2, 3>::active_cell_iterator(&cell->get_triangulation(), cell->level(),
                                                        cell->index(), &handler);
}

unsigned int checked_degree(unsigned int degree, unsigned int shell_degree) {
  if (degree < 1 || degree > shell_degree)
    throw std::invalid_argument("TractionProjection: the field's degree must be 1 to the shell's (" +
                                std::to_string(shell_degree) + "), not " + std::to_string(degree));
  return degree;
}

}  // namespace

TractionProjection::TractionProjection(const fem::SiloShellModel& model, unsigned int degree)
    : model_(model),
      vector_fe_(dealii::FE_Q<2, 3>(checked_degree(degree, model.settings().shell.degree)), 3),
      scalar_fe_(degree),
      vector_handler_(model.triangulation()),
      scalar_handler_(model.triangulation()) {
  vector_handler_.distribute_dofs(vector_fe_);
  scalar_handler_.distribute_dofs(scalar_fe_);
  dealii::DynamicSparsityPattern dsp(vector_handler_.n_dofs());
  dealii::DoFTools::make_sparsity_pattern(vector_handler_, dsp);
  sparsity_.copy_from(dsp);
  mass_.reinit(sparsity_);

  // M_ij = int N_i N_j dA per component (the components do not couple). Every rank holds every
  // cell of the shared triangulation and assembles all of them: the projection is serial.
  const dealii::MappingQ<2, 3>& mapping = model.shell().mapping();
  const dealii::QGauss<2> quadrature(model.settings().shell.degree + 2);
  dealii::FEValues<2, 3> fv(mapping, vector_fe_, quadrature,
                            dealii::update_values | dealii::update_JxW_values);
  const unsigned int n = vector_fe_.n_dofs_per_cell();
  dealii::FullMatrix<double> local(n, n);
  std::vector<dealii::types::global_dof_index> dofs(n);
  for (const auto& cell : vector_handler_.active_cell_iterators()) {
    fv.reinit(cell);
    local = 0.0;
    for (unsigned int i = 0; i < n; ++i) {
      const unsigned int ci = vector_fe_.system_to_component_index(i).first;
      for (unsigned int j = 0; j < n; ++j) {
        if (vector_fe_.system_to_component_index(j).first != ci) continue;
        double m = 0.0;
        for (unsigned int q = 0; q < quadrature.size(); ++q)
          m += fv.shape_value(i, q) * fv.shape_value(j, q) * fv.JxW(q);
        local(i, j) = m;
      }
    }
    cell->get_dof_indices(dofs);
    mass_.add(dofs, local);
  }
  preconditioner_.initialize(mass_,
                             dealii::PreconditionSSOR<dealii::SparseMatrix<double>>::AdditionalData(1.2));

  // The shell's FE is (Q_p)^3 displacements then (Q_p)^3 rotations. The field's Q_q (q <= p) shape
  // functions lie in Q_p on the same cells and mapping, N^q_i = sum_j N^q_i(x_j) N^p_j over the Q_p
  // nodes x_j, so the field's load vector is F^q_i = sum_j N^q_i(x_j) F^p_j: the weights below, per
  // shell displacement DoF of a cell, over the field's DoFs of the same component.
  const dealii::FESystem<2, 3>& shell_fe = model.shell().fe();
  const unsigned int n_shell = shell_fe.n_dofs_per_cell();
  restriction_.assign(n_shell, {});
  for (unsigned int j = 0; j < n_shell; ++j) {
    const auto [component, node] = shell_fe.system_to_component_index(j);
    if (component >= 3) continue;
    const dealii::Point<2> x = shell_fe.base_element(0).unit_support_point(node);
    for (unsigned int i = 0; i < n; ++i) {
      if (vector_fe_.system_to_component_index(i).first != component) continue;
      const double w = vector_fe_.shape_value(i, x);
      if (std::abs(w) > 1e-14) restriction_[j].emplace_back(i, w);
    }
  }
}

TractionField TractionProjection::project(const dealii::Vector<double>& nodal_loads) const {
  const dealii::DoFHandler<2, 3>& shell_handler = model_.shell().dof_handler();
  if (nodal_loads.size() != shell_handler.n_dofs())
    throw std::invalid_argument("TractionProjection::project: the nodal loads are not the shell's size");
  // F^q = sum_j N^q_i(x_j) F^p_j, each shell DoF taken once (from the first cell that holds it: a
  // node on a cell's boundary is nonzero only for field functions that cell shares).
  dealii::Vector<double> rhs(vector_handler_.n_dofs());
  const unsigned int n_shell = model_.shell().fe().n_dofs_per_cell();
  std::vector<dealii::types::global_dof_index> shell_dofs(n_shell), dofs(vector_fe_.n_dofs_per_cell());
  std::vector<bool> taken(shell_handler.n_dofs(), false);
  for (const auto& cell : vector_handler_.active_cell_iterators()) {
    cell->get_dof_indices(dofs);
    same_cell(cell, shell_handler)->get_dof_indices(shell_dofs);
    for (unsigned int j = 0; j < n_shell; ++j) {
      if (restriction_[j].empty() || taken[shell_dofs[j]]) continue;
      taken[shell_dofs[j]] = true;
      for (const auto& [i, w] : restriction_[j]) rhs[dofs[i]] += w * nodal_loads[shell_dofs[j]];
    }
  }

  TractionField field;
  field.traction_Pa.reinit(vector_handler_.n_dofs());
  if (rhs.l2_norm() > 0.0) {
    dealii::SolverControl control(2000, 1e-13 * rhs.l2_norm());
    dealii::SolverCG<dealii::Vector<double>> cg(control);
    cg.solve(mass_, field.traction_Pa, rhs, preconditioner_);
    field.cg_iterations = control.last_step();
  }

  // The normal and tangential parts at the nodes, from the outward midsurface normal there; a node
  // on the barrel-hopper crease (two normals) takes the mean over its cells.
  field.normal_pressure_Pa.reinit(scalar_handler_.n_dofs());
  field.shear_traction_Pa.reinit(scalar_handler_.n_dofs());
  std::vector<unsigned int> visits(scalar_handler_.n_dofs(), 0);
  const dealii::Quadrature<2> nodes(scalar_fe_.get_unit_support_points());
  dealii::FEValues<2, 3> fv(model_.shell().mapping(), scalar_fe_, nodes, dealii::update_normal_vectors);
  std::vector<dealii::types::global_dof_index> scalar_dofs(scalar_fe_.n_dofs_per_cell());
  for (const auto& cell : scalar_handler_.active_cell_iterators()) {
    fv.reinit(cell);
    cell->get_dof_indices(scalar_dofs);
    same_cell(cell, vector_handler_)->get_dof_indices(dofs);
    for (unsigned int k = 0; k < nodes.size(); ++k) {
      dealii::Tensor<1, 3> t;
      for (unsigned int c = 0; c < 3; ++c)
        t[c] = field.traction_Pa[dofs[vector_fe_.component_to_system_index(c, k)]];
      const dealii::Tensor<1, 3> n = fv.normal_vector(k);
      const double p = t * n;
      field.normal_pressure_Pa[scalar_dofs[k]] += p;
      field.shear_traction_Pa[scalar_dofs[k]] += (t - p * n).norm();
      ++visits[scalar_dofs[k]];
    }
  }
  for (unsigned int i = 0; i < visits.size(); ++i)
    if (visits[i] > 0) {
      field.normal_pressure_Pa[i] /= visits[i];
      field.shear_traction_Pa[i] /= visits[i];
    }
  return field;
}

dealii::Tensor<1, 3> TractionProjection::resultant_N(const dealii::Vector<double>& traction_Pa) const {
  if (traction_Pa.size() != vector_handler_.n_dofs())
    throw std::invalid_argument("TractionProjection::resultant_N: not a traction of this projection");
  const dealii::QGauss<2> quadrature(model_.settings().shell.degree + 2);
  dealii::FEValues<2, 3> fv(model_.shell().mapping(), vector_fe_, quadrature,
                            dealii::update_values | dealii::update_JxW_values);
  std::vector<dealii::Vector<double>> values(quadrature.size(), dealii::Vector<double>(3));
  dealii::Tensor<1, 3> total;
  for (const auto& cell : vector_handler_.active_cell_iterators()) {
    fv.reinit(cell);
    fv.get_function_values(traction_Pa, values);
    for (unsigned int q = 0; q < quadrature.size(); ++q)
      for (unsigned int c = 0; c < 3; ++c) total[c] += values[q][c] * fv.JxW(q);
  }
  return total;
}

}  // namespace silo::coupling
