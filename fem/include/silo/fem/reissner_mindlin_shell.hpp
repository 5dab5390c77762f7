// The linear elastic Naghdi / Reissner-Mindlin shell of fem/DESIGN.md on a Triangulation<2, 3>
// midsurface: displacement u and GLOBAL Cartesian rotation theta (director increment theta x n),
// FESystem(FE_Q(p)^3, FE_Q(p)^3) (components 0-2 u, 3-5 theta), MappingQ(p), isotropic material per
// material id, membrane + bending + transverse shear energy plus the drilling stabilisation that ties
// theta . n to the membrane's in-plane rotation.
//
// Serial first step: deal.II SparseMatrix, UMFPACK. The strain measures are free functions of one
// point's geometry (`shell_kinematics`), so each can be tested on its own.
#pragma once

#include <deal.II/base/derivative_form.h>
#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <map>

namespace silo::fem {

/// Linear strains of the basic shell model at one midsurface point (fem/DESIGN.md "Kinematics").
/// All tensors are Cartesian 3x3; gradients are tangential (`grad_s f = f_,a (x) a^a`, what
/// FEValues<2,3>::shape_grad returns), (grad u)_ij = d u_i / d x_j.
namespace shell_kinematics {

/// The midsurface's local geometry at a point.
struct SurfacePoint {
  dealii::Tensor<1, 3> normal;      ///< n = a_1 x a_2 / |a_1 x a_2|
  dealii::Tensor<2, 3> projector;   ///< P = I - n (x) n
  dealii::Tensor<2, 3> weingarten;  ///< L = grad_s n
  dealii::Tensor<1, 3> t1;          ///< a_1 / |a_1|
  dealii::Tensor<1, 3> t2;          ///< n x t1
};

/// From the mapping's Jacobian J_ia = d x_i / d xi_a and its gradient H_iab = d^2 x_i / d xi_a d xi_b
/// (FEValues' jacobian and jacobian_grad).
SurfacePoint surface_point(const dealii::DerivativeForm<1, 2, 3>& jacobian,
                           const dealii::DerivativeForm<2, 2, 3>& jacobian_grad);

/// e = sym(P grad_s u P).
dealii::Tensor<2, 3> membrane_strain(const SurfacePoint& s, const dealii::Tensor<2, 3>& grad_u);

/// k = sym(P [grad_s(theta x n) + (grad_s u)^T L] P), grad_s(theta x n) = [theta]x L - [n]x grad theta.
dealii::Tensor<2, 3> bending_strain(const SurfacePoint& s, const dealii::Tensor<2, 3>& grad_u,
                                    const dealii::Tensor<1, 3>& theta,
                                    const dealii::Tensor<2, 3>& grad_theta);

/// g = P (grad_s u)^T n + theta x n.
dealii::Tensor<1, 3> shear_strain(const SurfacePoint& s, const dealii::Tensor<2, 3>& grad_u,
                                  const dealii::Tensor<1, 3>& theta);

/// theta . n - w_n(u), w_n = 1/2 [t2 . (grad_s u) t1 - t1 . (grad_s u) t2]: zero for rigid motions.
double drilling_strain(const SurfacePoint& s, const dealii::Tensor<2, 3>& grad_u,
                       const dealii::Tensor<1, 3>& theta);

/// The plane-stress law C e = E / (1 - nu^2) [(1 - nu) e + nu tr(e) P] (e tangential).
dealii::Tensor<2, 3> plane_stress(const SurfacePoint& s, double youngs_modulus, double poisson_ratio,
                                  const dealii::Tensor<2, 3>& strain);

}  // namespace shell_kinematics

/// Isotropic linear elastic wall of one region (material id).
struct ShellMaterial {
  double youngs_modulus_Pa;
  double poisson_ratio;
  double thickness_m;
};

struct ShellParameters {
  unsigned int degree = 2;        ///< p of FE_Q and MappingQ; QGauss(p + 1)
  double drilling_factor = 1e-3;  ///< gamma_d: drilling stiffness gamma_d G t
  double shear_correction = 5.0 / 6.0;
};

/// The resultants and fields at one point of a cell.
struct ShellPointResult {
  dealii::Point<3> position;
  dealii::Tensor<1, 3> normal;
  dealii::Tensor<1, 3> displacement;
  dealii::Tensor<1, 3> rotation;
  dealii::Tensor<2, 3> membrane_force;  ///< N = t C e  [N/m], tangential tensor
  dealii::Tensor<2, 3> bending_moment;  ///< M = t^3/12 C k  [N m/m]
  dealii::Tensor<1, 3> shear_force;     ///< Q = kappa G t g  [N/m]
  double thickness_m;
};

/// Usage: construct, setup_dofs(), add constraints (constraints() or constrain_vertex()),
/// assemble_system(), solve(), then solution() / result_at().
class ReissnerMindlinShell {
public:
  /// `materials` maps each material id of the mesh to its wall (throws at assembly if one is missing).
  /// The triangulation must outlive this object.
  ReissnerMindlinShell(const dealii::Triangulation<2, 3>& triangulation,
                       std::map<dealii::types::material_id, ShellMaterial> materials,
                       const ShellParameters& parameters = ShellParameters{});

  /// Distributes the DoFs and clears the constraints.
  void setup_dofs();

  /// The constraints applied at assembly (homogeneous or not); close() is called by assemble_system.
  dealii::AffineConstraints<double>& constraints() { return constraints_; }

  /// Constrains (to zero) the selected components (0-2 u, 3-5 theta) of the DoFs at the mesh vertex
  /// nearest to `point`; returns the distance from `point` to that vertex.
  double constrain_vertex(const dealii::Point<3>& point, const dealii::ComponentMask& components);

  /// Stiffness matrix and right-hand side with the constraints condensed (constrained rows/columns
  /// keep a positive diagonal). Loads: uniform pressure along +n (`pressure_Pa` > 0 pushes outwards,
  /// i.e. internal pressure), consistent, plus `nodal_loads()` added as they are.
  void assemble_system(double pressure_Pa = 0.0);

  /// Solves K x = f with UMFPACK and distributes the constraints.
  void solve();

  /// Nodal loads (size n_dofs after setup_dofs) added to the right-hand side by assemble_system.
  dealii::Vector<double>& nodal_loads() { return nodal_loads_; }

  /// u^T K u / 2 with the assembled (condensed) matrix.
  double energy(const dealii::Vector<double>& field) const;

  ShellPointResult result_at(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                             const dealii::Point<2>& unit_point) const;

  const dealii::DoFHandler<2, 3>& dof_handler() const { return dof_handler_; }
  const dealii::MappingQ<2, 3>& mapping() const { return mapping_; }
  const dealii::FESystem<2, 3>& fe() const { return fe_; }
  const dealii::SparseMatrix<double>& stiffness_matrix() const { return stiffness_; }
  const dealii::Vector<double>& system_rhs() const { return rhs_; }
  const dealii::Vector<double>& solution() const { return solution_; }

private:
  const ShellMaterial& material_of(dealii::types::material_id id) const;

  const dealii::Triangulation<2, 3>* triangulation_;
  std::map<dealii::types::material_id, ShellMaterial> materials_;
  ShellParameters parameters_;
  dealii::FESystem<2, 3> fe_;
  dealii::MappingQ<2, 3> mapping_;
  dealii::DoFHandler<2, 3> dof_handler_;
  dealii::AffineConstraints<double> constraints_;
  dealii::SparsityPattern sparsity_;
  dealii::SparseMatrix<double> stiffness_;
  dealii::Vector<double> rhs_;
  dealii::Vector<double> nodal_loads_;
  dealii::Vector<double> solution_;
};

}  // namespace silo::fem
