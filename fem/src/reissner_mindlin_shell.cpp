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
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>

#include <petscksp.h>
#include <slepceps.h>

#include <algorithm>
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

dealii::ComponentMask component_mask(std::initializer_list<unsigned int> components) {
  dealii::ComponentMask mask(6, false);
  for (const unsigned int c : components) mask.set(c, true);
  return mask;
}

namespace {

/// Throws std::runtime_error naming the SLEPc / PETSc call that failed.
void check_petsc(PetscErrorCode code, const char* call) {
  if (code != 0) throw std::runtime_error(std::string("buckling_load_factors: ") + call + " failed");
}

}  // namespace

ReissnerMindlinShell::ReissnerMindlinShell(const dealii::Triangulation<2, 3>& triangulation,
                                           std::map<dealii::types::material_id, ShellMaterial> materials,
                                           const ShellParameters& parameters)
    : triangulation_(&triangulation),
      communicator_(triangulation.get_communicator()),
      materials_(std::move(materials)),
      parameters_(parameters),
      fe_(dealii::FE_Q<2, 3>(parameters.degree), 3, dealii::FE_Q<2, 3>(parameters.degree), 3),
      mapping_(parameters.degree),
      dof_handler_(triangulation) {
  if (parameters.degree < 1) throw std::invalid_argument("ReissnerMindlinShell: degree must be >= 1");
  for (const auto& [id, m] : materials_) {
    if (!(m.youngs_modulus_Pa > 0.0) || !(m.thickness_m > 0.0) || !(m.poisson_ratio > -1.0) ||
        !(m.poisson_ratio < 0.5) || !(m.density_kg_m3 >= 0.0))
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
  locally_owned_ = dof_handler_.locally_owned_dofs();
  dealii::DoFTools::extract_locally_relevant_dofs(dof_handler_, locally_relevant_);
  constraints_.clear();
  nodal_loads_.reinit(dof_handler_.n_dofs());
  solution_.reinit(dof_handler_.n_dofs());
  balance_ = ShellForceBalance{};
}

double ReissnerMindlinShell::constrain_vertex(const dealii::Point<3>& point,
                                              const dealii::ComponentMask& components) {
  double best = std::numeric_limits<double>::infinity();
  dealii::DoFHandler<2, 3>::active_cell_iterator best_cell;
  unsigned int best_vertex = 0;
  // Every cell, not only the locally owned ones: the constraints are the same on every rank.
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

unsigned int ReissnerMindlinShell::constrain_faces(
    const std::function<bool(const dealii::DoFHandler<2, 3>::face_iterator&)>& selected,
    const dealii::ComponentMask& components, dealii::AffineConstraints<double>& constraints) const {
  unsigned int added = 0;
  std::vector<dealii::types::global_dof_index> dofs(fe_.n_dofs_per_face());
  // Every cell, not only the locally owned ones: the constraints are the same on every rank.
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      if (!selected(cell->face(f))) continue;
      cell->face(f)->get_dof_indices(dofs);
      for (unsigned int i = 0; i < dofs.size(); ++i) {
        if (!components[fe_.face_system_to_component_index(i).first]) continue;
        if (constraints.is_constrained(dofs[i])) continue;
        constraints.add_line(dofs[i]);
        ++added;
      }
    }
  return added;
}

unsigned int ReissnerMindlinShell::constrain_boundary(dealii::types::boundary_id id,
                                                      const dealii::ComponentMask& components,
                                                      dealii::AffineConstraints<double>* target) {
  return constrain_faces(
      [id](const dealii::DoFHandler<2, 3>::face_iterator& face) {
        return face->at_boundary() && face->boundary_id() == id;
      },
      components, target != nullptr ? *target : constraints_);
}

unsigned int ReissnerMindlinShell::constrain_lines_with_manifold(dealii::types::manifold_id id,
                                                                 const dealii::ComponentMask& components) {
  return constrain_faces(
      [id](const dealii::DoFHandler<2, 3>::face_iterator& face) { return face->manifold_id() == id; },
      components, constraints_);
}

unsigned int ReissnerMindlinShell::constrain_circumferential_displacement(unsigned int id, bool boundary) {
  const std::vector<dealii::Point<3>> support = dof_support_points();
  unsigned int added = 0;
  std::vector<dealii::types::global_dof_index> dofs(fe_.n_dofs_per_face());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      const auto face = cell->face(f);
      const bool selected =
          boundary ? face->at_boundary() && face->boundary_id() == id : face->manifold_id() == id;
      if (!selected) continue;
      face->get_dof_indices(dofs);
      // Pair each node's u_x and u_y DoFs by their support point.
      for (unsigned int i = 0; i < dofs.size(); ++i) {
        if (fe_.face_system_to_component_index(i).first != 0) continue;
        const dealii::types::global_dof_index ux = dofs[i];
        dealii::types::global_dof_index uy = dealii::numbers::invalid_dof_index;
        for (unsigned int j = 0; j < dofs.size(); ++j)
          if (fe_.face_system_to_component_index(j).first == 1 &&
              support[dofs[j]].distance(support[ux]) <= 1e-12 * (1.0 + support[ux].norm()))
            uy = dofs[j];
        if (uy == dealii::numbers::invalid_dof_index)
          throw std::logic_error("no u_y DoF at a u_x DoF's node");
        if (constraints_.is_constrained(ux) || constraints_.is_constrained(uy)) continue;
        const double theta = std::atan2(support[ux][1], support[ux][0]);
        const double c = std::cos(theta), s = std::sin(theta);
        // -s u_x + c u_y = 0, solved for the component with the larger coefficient.
        if (std::abs(c) >= std::abs(s)) {
          constraints_.add_line(uy);
          constraints_.add_entry(uy, ux, s / c);
        } else {
          constraints_.add_line(ux);
          constraints_.add_entry(ux, uy, c / s);
        }
        ++added;
      }
    }
  return added;
}

void ReissnerMindlinShell::add_boundary_line_load(dealii::types::boundary_id id,
                                                  const dealii::Tensor<1, 3>& force_per_length) {
  const dealii::QGauss<1> quadrature(parameters_.degree + 1);
  dealii::FEFaceValues<2, 3> face_values(mapping_, fe_, quadrature,
                                         dealii::update_values | dealii::update_JxW_values);
  std::vector<dealii::types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators())
    for (const unsigned int f : cell->face_indices()) {
      if (!cell->face(f)->at_boundary() || cell->face(f)->boundary_id() != id) continue;
      face_values.reinit(cell, f);
      cell->get_dof_indices(dofs);
      for (unsigned int i = 0; i < fe_.n_dofs_per_cell(); ++i) {
        const unsigned int c = fe_.system_to_component_index(i).first;
        if (c >= 3) continue;
        double value = 0.0;
        for (const unsigned int q : face_values.quadrature_point_indices())
          value += force_per_length[c] * face_values.shape_value(i, q) * face_values.JxW(q);
        nodal_loads_[dofs[i]] += value;
      }
    }
}

void ReissnerMindlinShell::assemble_cell(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                                         const ShellLoads& loads, dealii::FullMatrix<double>& cell_matrix,
                                         dealii::Vector<double>& cell_rhs) const {
  const dealii::QGauss<2> quadrature(parameters_.degree + 1);
  dealii::FEValues<2, 3> fe_values(mapping_, fe_, quadrature,
                                   dealii::update_values | dealii::update_gradients |
                                       dealii::update_jacobians | dealii::update_jacobian_grads |
                                       dealii::update_quadrature_points | dealii::update_JxW_values);
  const unsigned int n = fe_.n_dofs_per_cell();
  cell_matrix.reinit(n, n);
  cell_rhs.reinit(n);
  std::vector<dealii::Tensor<2, 3>> e(n), ce(n), k(n), ck(n);
  std::vector<dealii::Tensor<1, 3>> g(n);
  std::vector<double> d(n);
  std::vector<unsigned int> component(n);
  for (unsigned int i = 0; i < n; ++i) component[i] = fe_.system_to_component_index(i).first;

  const ShellMaterial& m = material_of(cell->material_id());
  const double t = m.thickness_m;
  const double shear_modulus = m.youngs_modulus_Pa / (2.0 * (1.0 + m.poisson_ratio));
  const double shear_stiffness = parameters_.shear_correction * shear_modulus * t;
  const double drilling_stiffness = parameters_.drilling_factor * shear_modulus * t;
  const double bending_factor = t * t * t / 12.0;
  const dealii::Tensor<1, 3> self_weight = m.density_kg_m3 * t * loads.gravity_m_s2;
  fe_values.reinit(cell);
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
    // The force per unit area at this point: pressure along +n, the traction field, self-weight.
    dealii::Tensor<1, 3> f = loads.pressure_Pa * s.normal + self_weight;
    if (loads.traction) f += loads.traction(fe_values.quadrature_point(q), s.normal, cell->material_id());
    const double jxw = fe_values.JxW(q);
    for (unsigned int i = 0; i < n; ++i) {
      for (unsigned int j = i; j < n; ++j) {
        const double value = t * dealii::scalar_product(ce[i], e[j]) +
                             bending_factor * dealii::scalar_product(ck[i], k[j]) +
                             shear_stiffness * (g[i] * g[j]) + drilling_stiffness * d[i] * d[j];
        cell_matrix(i, j) += value * jxw;
      }
      if (component[i] < 3) cell_rhs(i) += f[component[i]] * fe_values.shape_value(i, q) * jxw;
    }
  }
  for (unsigned int i = 0; i < n; ++i)
    for (unsigned int j = 0; j < i; ++j) cell_matrix(i, j) = cell_matrix(j, i);
}

void ReissnerMindlinShell::assemble_system(const ShellLoads& loads) {
  loads_ = loads;
  constraints_.close();
  dealii::DynamicSparsityPattern dsp(locally_relevant_);
  dealii::DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false,
                                          triangulation_->locally_owned_subdomain());
  dealii::SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_, communicator_, locally_relevant_);
  stiffness_.reinit(locally_owned_, locally_owned_, dsp, communicator_);
  rhs_.reinit(locally_owned_, communicator_);

  const unsigned int n = fe_.n_dofs_per_cell();
  dealii::FullMatrix<double> cell_matrix(n, n);
  dealii::Vector<double> cell_rhs(n);
  std::vector<dealii::types::global_dof_index> dof_indices(n);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    assemble_cell(cell, loads, cell_matrix, cell_rhs);
    cell->get_dof_indices(dof_indices);
    constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dof_indices, stiffness_, rhs_);
  }

  // Nodal loads: each rank adds those on the DoFs it owns; a load on a constrained DoF goes to its
  // reaction (distributed like a cell vector).
  if (nodal_loads_.size() != dof_handler_.n_dofs())
    throw std::logic_error("assemble_system: nodal_loads() has the wrong size");
  for (const dealii::types::global_dof_index i : locally_owned_) {
    if (nodal_loads_[i] == 0.0) continue;
    dealii::Vector<double> one(1);
    one[0] = nodal_loads_[i];
    const std::vector<dealii::types::global_dof_index> index{i};
    constraints_.distribute_local_to_global(one, index, rhs_);
  }
  stiffness_.compress(dealii::VectorOperation::add);
  rhs_.compress(dealii::VectorOperation::add);
}

dealii::Vector<double> ReissnerMindlinShell::gather(const dealii::PETScWrappers::MPI::Vector& v) const {
  std::vector<dealii::types::global_dof_index> owned;
  owned.reserve(locally_owned_.n_elements());
  for (const dealii::types::global_dof_index i : locally_owned_) owned.push_back(i);
  std::vector<double> values(owned.size());
  v.extract_subvector_to(owned, values);
  std::vector<double> local(dof_handler_.n_dofs(), 0.0), whole(dof_handler_.n_dofs(), 0.0);
  for (std::size_t k = 0; k < owned.size(); ++k) local[owned[k]] = values[k];
  dealii::Utilities::MPI::sum(local, communicator_, whole);
  dealii::Vector<double> result(dof_handler_.n_dofs());
  for (dealii::types::global_dof_index i = 0; i < result.size(); ++i) result[i] = whole[i];
  return result;
}

dealii::PETScWrappers::MPI::Vector ReissnerMindlinShell::distribute_vector(
    const dealii::Vector<double>& v) const {
  dealii::PETScWrappers::MPI::Vector result(locally_owned_, communicator_);
  for (const dealii::types::global_dof_index i : locally_owned_) result(i) = v[i];
  result.compress(dealii::VectorOperation::insert);
  return result;
}

void ReissnerMindlinShell::solve() {
  dealii::PETScWrappers::MPI::Vector x(locally_owned_, communicator_);
  dealii::SolverControl control(1, 0.0);
  dealii::PETScWrappers::SparseDirectMUMPS direct(control, communicator_);
  direct.set_symmetric_mode(true);
  direct.solve(stiffness_, x, rhs_);
  solution_ = gather(x);
  constraints_.distribute(solution_);
  compute_force_balance();
}

std::vector<dealii::Point<3>> ReissnerMindlinShell::dof_support_points() const {
  // Every cell, not only the locally owned ones: every rank holds every cell of a shared
  // triangulation.
  std::vector<dealii::Point<3>> support(dof_handler_.n_dofs());
  const dealii::Quadrature<2> points(fe_.get_unit_support_points());
  dealii::FEValues<2, 3> fe_values(mapping_, fe_, points, dealii::update_quadrature_points);
  std::vector<dealii::types::global_dof_index> dofs(fe_.n_dofs_per_cell());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    fe_values.reinit(cell);
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < dofs.size(); ++i) support[dofs[i]] = fe_values.quadrature_point(i);
  }
  return support;
}

void ReissnerMindlinShell::compute_force_balance() {
  const std::vector<dealii::Point<3>> support = dof_support_points();
  // r = K u - f with the unconstrained cell matrices, and the applied loads, over the owned cells.
  const unsigned int n = fe_.n_dofs_per_cell();
  dealii::FullMatrix<double> cell_matrix(n, n);
  dealii::Vector<double> cell_rhs(n), cell_u(n), cell_r(n);
  std::vector<dealii::types::global_dof_index> dofs(n);
  std::vector<double> residual(dof_handler_.n_dofs(), 0.0), whole(dof_handler_.n_dofs(), 0.0);
  std::vector<double> applied(6, 0.0);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    assemble_cell(cell, loads_, cell_matrix, cell_rhs);
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < n; ++i) cell_u[i] = solution_[dofs[i]];
    cell_matrix.vmult(cell_r, cell_u);
    for (unsigned int i = 0; i < n; ++i) {
      residual[dofs[i]] += cell_r[i] - cell_rhs[i];
      // The consistent nodal forces of a distributed load have its resultant exactly (the shape
      // functions sum to one); their moment about the origin is taken at the support points.
      const unsigned int c = fe_.system_to_component_index(i).first;
      if (c >= 3) continue;
      dealii::Tensor<1, 3> force;
      force[c] = cell_rhs[i];
      const dealii::Tensor<1, 3> moment = dealii::cross_product_3d(support[dofs[i]], force);
      applied[c] += cell_rhs[i];
      for (unsigned int a = 0; a < 3; ++a) applied[3 + a] += moment[a];
    }
  }
  dealii::Utilities::MPI::sum(residual, communicator_, whole);
  std::vector<double> applied_total(6, 0.0);
  dealii::Utilities::MPI::sum(applied, communicator_, applied_total);

  ShellForceBalance b;
  for (unsigned int a = 0; a < 3; ++a) {
    b.applied_force_N[a] = applied_total[a];
    b.applied_moment_N_m[a] = applied_total[3 + a];
  }
  for (dealii::types::global_dof_index i = 0; i < nodal_loads_.size(); ++i) whole[i] -= nodal_loads_[i];
  // Component of each DoF from the cells (FESystem numbering is per cell).
  std::vector<unsigned int> component_of(dof_handler_.n_dofs(), 0);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    cell->get_dof_indices(dofs);
    for (unsigned int i = 0; i < n; ++i) component_of[dofs[i]] = fe_.system_to_component_index(i).first;
  }
  for (dealii::types::global_dof_index i = 0; i < nodal_loads_.size(); ++i) {
    if (nodal_loads_[i] == 0.0) continue;
    const unsigned int c = component_of[i];
    if (c < 3) {
      dealii::Tensor<1, 3> force;
      force[c] = nodal_loads_[i];
      b.applied_force_N += force;
      b.applied_moment_N_m += dealii::cross_product_3d(support[i], force);
    } else {
      b.applied_moment_N_m[c - 3] += nodal_loads_[i];
    }
  }
  // The supports act on the constrained DoFs and, through a linear constraint (u_s = a u_m, the
  // circumferential ring support), also on its master DoFs: the condensed equation of a master
  // holds only together with its slave's, so both carry part of the constraint's reaction.
  std::vector<char> carries(whole.size(), 0);
  for (dealii::types::global_dof_index i = 0; i < whole.size(); ++i) {
    if (!constraints_.is_constrained(i)) continue;
    carries[i] = 1;
    if (const auto* entries = constraints_.get_constraint_entries(i))
      for (const auto& entry : *entries) carries[entry.first] = 1;
  }
  for (dealii::types::global_dof_index i = 0; i < whole.size(); ++i) {
    if (!carries[i]) continue;
    const unsigned int c = component_of[i];
    if (c < 3) {
      dealii::Tensor<1, 3> force;
      force[c] = whole[i];
      b.support_reaction_N += force;
      b.support_reaction_moment_N_m += dealii::cross_product_3d(support[i], force);
    } else {
      b.support_reaction_moment_N_m[c - 3] += whole[i];
    }
  }
  balance_ = b;
}

dealii::Vector<double> ReissnerMindlinShell::apply_stiffness(const dealii::Vector<double>& v) const {
  const dealii::PETScWrappers::MPI::Vector x = distribute_vector(v);
  dealii::PETScWrappers::MPI::Vector y(locally_owned_, communicator_);
  stiffness_.vmult(y, x);
  return gather(y);
}

double ReissnerMindlinShell::energy(const dealii::Vector<double>& v) const {
  return 0.5 * (v * apply_stiffness(v));
}

double ReissnerMindlinShell::relative_residual() const {
  dealii::Vector<double> r = apply_stiffness(solution_);
  const dealii::Vector<double> f = gather(rhs_);
  // The constrained rows hold u = 0 against a zero right-hand side: leave them out.
  for (dealii::types::global_dof_index i = 0; i < r.size(); ++i)
    r[i] = constraints_.is_constrained(i) ? 0.0 : r[i] - f[i];
  return r.l2_norm() / f.l2_norm();
}

std::vector<double> ReissnerMindlinShell::buckling_load_factors(
    const dealii::AffineConstraints<double>& buckling_constraints, unsigned int count) const {
  dealii::AffineConstraints<double> constraints;
  constraints.copy_from(buckling_constraints);
  constraints.close();
  dealii::DynamicSparsityPattern dsp(locally_relevant_);
  dealii::DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints, false,
                                          triangulation_->locally_owned_subdomain());
  dealii::SparsityTools::distribute_sparsity_pattern(dsp, locally_owned_, communicator_, locally_relevant_);
  dealii::PETScWrappers::MPI::SparseMatrix stiffness, geometric;
  stiffness.reinit(locally_owned_, locally_owned_, dsp, communicator_);
  geometric.reinit(locally_owned_, locally_owned_, dsp, communicator_);

  const unsigned int n = fe_.n_dofs_per_cell();
  dealii::FullMatrix<double> cell_matrix(n, n), cell_geometric(n, n);
  dealii::Vector<double> cell_rhs(n);
  std::vector<dealii::types::global_dof_index> dofs(n);
  const dealii::QGauss<2> quadrature(parameters_.degree + 1);
  dealii::FEValues<2, 3> fe_values(mapping_, fe_, quadrature,
                                   dealii::update_values | dealii::update_gradients |
                                       dealii::update_jacobians | dealii::update_jacobian_grads |
                                       dealii::update_JxW_values);
  const dealii::FEValuesExtractors::Vector u_ex(0);
  std::vector<dealii::Tensor<2, 3>> grad_u(quadrature.size());
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    assemble_cell(cell, ShellLoads{}, cell_matrix, cell_rhs);
    // K_G(v, w) = int sum_i grad_s v_i . N grad_s w_i dA: the membrane forces of the pre-buckling
    // state acting on the rotation of the midsurface's line elements (the "initial stress" matrix;
    // Chapelle and Bathe 2011 ch. 9; rotations' own contribution neglected, as usual for thin shells).
    fe_values.reinit(cell);
    fe_values[u_ex].get_function_gradients(solution_, grad_u);
    const ShellMaterial& m = material_of(cell->material_id());
    cell_geometric = 0.0;
    for (const unsigned int q : fe_values.quadrature_point_indices()) {
      const sk::SurfacePoint s = sk::surface_point(fe_values.jacobian(q), fe_values.jacobian_grad(q));
      const dealii::Tensor<2, 3> membrane_force =
          m.thickness_m *
          sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio, sk::membrane_strain(s, grad_u[q]));
      for (unsigned int i = 0; i < n; ++i) {
        const unsigned int ci = fe_.system_to_component_index(i).first;
        if (ci >= 3) continue;
        const dealii::Tensor<1, 3> n_grad_i = membrane_force * fe_values.shape_grad(i, q);
        for (unsigned int j = 0; j < n; ++j) {
          if (fe_.system_to_component_index(j).first != ci) continue;
          cell_geometric(i, j) += (n_grad_i * fe_values.shape_grad(j, q)) * fe_values.JxW(q);
        }
      }
    }
    cell->get_dof_indices(dofs);
    constraints.distribute_local_to_global(cell_matrix, dofs, stiffness);
    constraints.distribute_local_to_global(cell_geometric, dofs, geometric);
  }
  stiffness.compress(dealii::VectorOperation::add);
  geometric.compress(dealii::VectorOperation::add);
  // The constrained rows of K_G got a diagonal entry from the condensation: zero them, so those
  // DoFs have an infinite load factor instead of a spurious finite one.
  std::vector<dealii::types::global_dof_index> constrained_rows;
  for (const dealii::types::global_dof_index i : locally_owned_)
    if (constraints.is_constrained(i)) constrained_rows.push_back(i);
  geometric.clear_rows(constrained_rows, 0.0);

  // (K + lambda K_G) phi = 0 is (-K_G) phi = mu K phi with mu = 1 / lambda: K symmetric positive
  // definite, K_G symmetric indefinite (a GHEP); the largest positive mu is the smallest positive
  // lambda. The spectral transform applies K^-1 by a MUMPS Cholesky factorisation.
  dealii::PETScWrappers::MPI::SparseMatrix minus_geometric;
  minus_geometric.reinit(locally_owned_, locally_owned_, dsp, communicator_);
  minus_geometric.add(-1.0, geometric);
  EPS eps;
  check_petsc(EPSCreate(communicator_, &eps), "EPSCreate");
  check_petsc(EPSSetOperators(eps, static_cast<Mat>(minus_geometric), static_cast<Mat>(stiffness)),
              "EPSSetOperators");
  check_petsc(EPSSetProblemType(eps, EPS_GHEP), "EPSSetProblemType");
  check_petsc(EPSSetType(eps, EPSKRYLOVSCHUR), "EPSSetType");
  check_petsc(EPSSetWhichEigenpairs(eps, EPS_LARGEST_REAL), "EPSSetWhichEigenpairs");
  check_petsc(EPSSetDimensions(eps, std::max(count, 1u) + 5, PETSC_DEFAULT, PETSC_DEFAULT),
              "EPSSetDimensions");
  check_petsc(EPSSetTolerances(eps, 1e-10, 2000), "EPSSetTolerances");
  ST st;
  check_petsc(EPSGetST(eps, &st), "EPSGetST");
  check_petsc(STSetType(st, STSHIFT), "STSetType");
  KSP ksp;
  check_petsc(STGetKSP(st, &ksp), "STGetKSP");
  check_petsc(KSPSetType(ksp, KSPPREONLY), "KSPSetType");
  PC pc;
  check_petsc(KSPGetPC(ksp, &pc), "KSPGetPC");
  check_petsc(PCSetType(pc, PCCHOLESKY), "PCSetType");
  check_petsc(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS), "PCFactorSetMatSolverType");
  check_petsc(EPSSolve(eps), "EPSSolve");
  PetscInt converged = 0;
  check_petsc(EPSGetConverged(eps, &converged), "EPSGetConverged");
  std::vector<double> factors;
  for (PetscInt i = 0; i < converged; ++i) {
    PetscScalar mu_real = 0.0, mu_imag = 0.0;
    check_petsc(EPSGetEigenvalue(eps, i, &mu_real, &mu_imag), "EPSGetEigenvalue");
    if (mu_real > 0.0) factors.push_back(1.0 / mu_real);
  }
  check_petsc(EPSDestroy(&eps), "EPSDestroy");
  std::sort(factors.begin(), factors.end());
  if (factors.size() > count) factors.resize(count);
  return factors;
}

ShellPointResult ReissnerMindlinShell::result_at(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                                                 const dealii::Point<2>& unit_point) const {
  return results_on_cell(cell, dealii::Quadrature<2>(unit_point)).front();
}

std::vector<ShellPointResult> ReissnerMindlinShell::results_on_cell(
    const dealii::DoFHandler<2, 3>::active_cell_iterator& cell, const dealii::Quadrature<2>& points) const {
  dealii::FEValues<2, 3> fe_values(mapping_, fe_, points,
                                   dealii::update_values | dealii::update_gradients |
                                       dealii::update_jacobians | dealii::update_jacobian_grads |
                                       dealii::update_quadrature_points);
  fe_values.reinit(cell);
  const dealii::FEValuesExtractors::Vector u_ex(0);
  const dealii::FEValuesExtractors::Vector theta_ex(3);
  const unsigned int n = points.size();
  std::vector<dealii::Tensor<1, 3>> u(n), theta(n);
  std::vector<dealii::Tensor<2, 3>> grad_u(n), grad_theta(n);
  fe_values[u_ex].get_function_values(solution_, u);
  fe_values[theta_ex].get_function_values(solution_, theta);
  fe_values[u_ex].get_function_gradients(solution_, grad_u);
  fe_values[theta_ex].get_function_gradients(solution_, grad_theta);

  const ShellMaterial& m = material_of(cell->material_id());
  const double t = m.thickness_m;
  const double shear_modulus = m.youngs_modulus_Pa / (2.0 * (1.0 + m.poisson_ratio));
  std::vector<ShellPointResult> results(n);
  for (unsigned int q = 0; q < n; ++q) {
    const sk::SurfacePoint s = sk::surface_point(fe_values.jacobian(q), fe_values.jacobian_grad(q));
    ShellPointResult& r = results[q];
    r.position = fe_values.quadrature_point(q);
    r.normal = s.normal;
    r.displacement = u[q];
    r.rotation = theta[q];
    r.membrane_force =
        t * sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio, sk::membrane_strain(s, grad_u[q]));
    r.bending_moment =
        (t * t * t / 12.0) * sk::plane_stress(s, m.youngs_modulus_Pa, m.poisson_ratio,
                                              sk::bending_strain(s, grad_u[q], theta[q], grad_theta[q]));
    r.shear_force =
        parameters_.shear_correction * shear_modulus * t * sk::shear_strain(s, grad_u[q], theta[q]);
    r.thickness_m = t;
    r.region = cell->material_id();
  }
  return results;
}

}  // namespace silo::fem
