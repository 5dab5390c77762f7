// The linear elastic Naghdi / Reissner-Mindlin shell of fem/DESIGN.md on a Triangulation<2, 3>
// midsurface: displacement u and GLOBAL Cartesian rotation theta (director increment theta x n),
// FESystem(FE_Q(p)^3, FE_Q(p)^3) (components 0-2 u, 3-5 theta), MappingQ(p), isotropic material per
// material id, membrane + bending + transverse shear energy plus the drilling stabilisation that ties
// theta . n to the membrane's in-plane rotation.
//
// Linear algebra through deal.II's PETSc wrappers: the stiffness is a PETScWrappers::MPI::SparseMatrix
// solved with MUMPS. Pass a dealii::parallel::shared::Triangulation<2, 3> to run on several MPI ranks
// (every rank holds the mesh, METIS splits the cells, each rank assembles its own); a plain
// Triangulation runs on one process. After solve() every rank holds the whole solution, so point
// results, reactions and outputs are the same on every rank. The strain measures are free functions
// of one point's geometry (`shell_kinematics`), so each can be tested on its own.
#pragma once

#include <deal.II/base/derivative_form.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/mpi.h>
#include <deal.II/base/point.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/base/tensor.h>
#include <deal.II/base/types.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/component_mask.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/fe/mapping_q.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/petsc_vector.h>
#include <deal.II/lac/vector.h>

#include <functional>
#include <initializer_list>
#include <map>
#include <vector>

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

/// The mask selecting the given components of the shell's FESystem (0-2 u, 3-5 theta).
dealii::ComponentMask component_mask(std::initializer_list<unsigned int> components);

/// Isotropic linear elastic wall of one region (material id).
struct ShellMaterial {
  double youngs_modulus_Pa;
  double poisson_ratio;
  double thickness_m;
  double density_kg_m3 = 0.0;  ///< for the self-weight rho t g
};

struct ShellParameters {
  unsigned int degree = 2;        ///< p of FE_Q and MappingQ; QGauss(p + 1)
  double drilling_factor = 1e-3;  ///< gamma_d: drilling stiffness gamma_d G t
  double shear_correction = 5.0 / 6.0;
};

/// A distributed load at a midsurface point: force per unit MIDSURFACE area [N/m^2] from the position,
/// the outward unit normal and the cell's material id (region).
using TractionFunction = std::function<dealii::Tensor<1, 3>(
    const dealii::Point<3>& position, const dealii::Tensor<1, 3>& normal, dealii::types::material_id region)>;

/// The distributed loads of a load case, integrated consistently (int f . v dA) at assembly.
struct ShellLoads {
  double pressure_Pa = 0.0;           ///< uniform, along +n: > 0 is internal pressure (pushes outwards)
  TractionFunction traction;          ///< empty: none
  dealii::Tensor<1, 3> gravity_m_s2;  ///< self-weight rho t g per unit area (zero vector: none)
};

/// Resultant forces of a solved case (each summed over the whole mesh, the same on every rank).
struct ShellForceBalance {
  dealii::Tensor<1, 3> applied_force_N;              ///< distributed loads plus nodal loads
  dealii::Tensor<1, 3> support_reaction_N;           ///< K u - f summed over the constrained DoFs and
                                                     ///< the masters of their constraints
  dealii::Tensor<1, 3> applied_moment_N_m;           ///< about the origin
  dealii::Tensor<1, 3> support_reaction_moment_N_m;  ///< about the origin (nodal moments included)
};

/// The resultants and fields at one point of a cell.
struct ShellPointResult {
  dealii::Point<3> position;
  dealii::Tensor<1, 3> normal;
  dealii::Tensor<1, 3> displacement;
  dealii::Tensor<1, 3> rotation;
  dealii::Tensor<2, 3> membrane_force;  ///< N = t C e  [N/m], tangential tensor
  dealii::Tensor<2, 3> bending_moment;  ///< M = t^3/12 C k  [N m/m], tangential tensor
  dealii::Tensor<1, 3> shear_force;     ///< Q = kappa G t g  [N/m]
  double thickness_m;
  dealii::types::material_id region;
};

/// Usage: construct, setup_dofs(), add constraints (constrain_vertex, constrain_boundary or
/// constraints()), optionally fill nodal_loads(), assemble_system(loads), solve(), then solution(),
/// result_at() and force_balance().
class ReissnerMindlinShell {
public:
  /// `materials` maps each material id of the mesh to its wall (throws at assembly if one is missing).
  /// The triangulation must outlive this object; its communicator is the one the solver uses.
  ReissnerMindlinShell(const dealii::Triangulation<2, 3>& triangulation,
                       std::map<dealii::types::material_id, ShellMaterial> materials,
                       const ShellParameters& parameters = ShellParameters{});

  /// Distributes the DoFs and clears the constraints and the nodal loads.
  void setup_dofs();

  /// The constraints applied at assembly (homogeneous); closed by assemble_system. They cover every
  /// DoF of the mesh on every rank, so they must be added identically on every rank.
  dealii::AffineConstraints<double>& constraints() { return constraints_; }

  /// Constrains (to zero) the selected components (0-2 u, 3-5 theta) of the DoFs at the mesh vertex
  /// nearest to `point`; returns the distance from `point` to that vertex.
  double constrain_vertex(const dealii::Point<3>& point, const dealii::ComponentMask& components);

  /// Constrains (to zero) the selected components of every DoF on the boundary faces with id `id`,
  /// in `target` (default: constraints(); e.g. the extra supports of a buckling analysis); returns the
  /// number of DoFs newly constrained.
  unsigned int constrain_boundary(dealii::types::boundary_id id, const dealii::ComponentMask& components,
                                  dealii::AffineConstraints<double>* target = nullptr);

  /// Constrains (to zero) the selected components of every DoF on the cell faces (lines) whose
  /// manifold id is `id` (e.g. the crease ring of the silo mesh); returns the number newly constrained.
  unsigned int constrain_lines_with_manifold(dealii::types::manifold_id id,
                                             const dealii::ComponentMask& components);

  /// Constrains the displacement along the circumference about the z axis, u . e_theta = 0
  /// (e_theta = (-sin theta, cos theta, 0)), at every node of the lines whose manifold id is `id`
  /// (`boundary` false) or of the boundary faces with that id (`boundary` true), leaving the radial
  /// and (unless constrained otherwise) the vertical component free: a ring support that takes
  /// horizontal loads by shear along the ring, as a stand's seat does, instead of at single points.
  /// Returns the number of nodes constrained.
  unsigned int constrain_circumferential_displacement(unsigned int id, bool boundary);
  /// Nodal loads (size n_dofs after setup_dofs, the same on every rank) added to the right-hand side by
  /// assemble_system: force components on u DoFs [N], moments on theta DoFs [N m].
  dealii::Vector<double>& nodal_loads() { return nodal_loads_; }

  /// Adds the consistent nodal loads of a uniform line load `force_per_length` [N/m] along the
  /// boundary faces with id `id` (an edge load, e.g. a rim load) to nodal_loads().
  void add_boundary_line_load(dealii::types::boundary_id id, const dealii::Tensor<1, 3>& force_per_length);

  /// Stiffness matrix and right-hand side with the constraints condensed (constrained rows/columns
  /// keep a positive diagonal), from the distributed `loads` plus nodal_loads().
  void assemble_system(const ShellLoads& loads = ShellLoads{});

  /// Solves K x = f with MUMPS, distributes the constraints, gathers the whole solution on every
  /// rank and computes the force balance.
  void solve();

  /// The whole solution vector (every rank), valid after solve().
  const dealii::Vector<double>& solution() const { return solution_; }

  /// Applied loads and support reactions of the solved case.
  const ShellForceBalance& force_balance() const { return balance_; }

  /// K v with the assembled (condensed) matrix, for any vector held whole on every rank.
  dealii::Vector<double> apply_stiffness(const dealii::Vector<double>& v) const;

  /// v^T K v / 2 with the assembled (condensed) matrix.
  double energy(const dealii::Vector<double>& v) const;

  /// ||K u - f|| / ||f|| of the solved system (condensed), a check of the linear solver.
  double relative_residual() const;

  /// Linear buckling (LBA) of the solved case: the smallest positive load factors lambda with
  /// (K + lambda K_G) phi = 0, K_G the geometric stiffness of the membrane forces N of the current
  /// solution, K and K_G under `buckling_constraints` (the same DoF numbering; pass constraints()
  /// for the supports of the solve). SLEPc Krylov-Schur on K_G phi = -(1/lambda) K phi with MUMPS for
  /// K. Returns up to `count` factors in increasing order (fewer if fewer converge).
  std::vector<double> buckling_load_factors(const dealii::AffineConstraints<double>& buckling_constraints,
                                            unsigned int count = 1) const;

  ShellPointResult result_at(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                             const dealii::Point<2>& unit_point) const;

  /// The results at every point of `points` (unit cell coordinates) of one cell.
  std::vector<ShellPointResult> results_on_cell(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                                                const dealii::Quadrature<2>& points) const;

  /// The support point (mapped node) of every DoF, the same on every rank.
  std::vector<dealii::Point<3>> dof_support_points() const;
  const dealii::DoFHandler<2, 3>& dof_handler() const { return dof_handler_; }
  const dealii::MappingQ<2, 3>& mapping() const { return mapping_; }
  const dealii::FESystem<2, 3>& fe() const { return fe_; }
  const dealii::PETScWrappers::MPI::SparseMatrix& stiffness_matrix() const { return stiffness_; }
  const dealii::PETScWrappers::MPI::Vector& system_rhs() const { return rhs_; }
  const ShellMaterial& material_of(dealii::types::material_id id) const;
  MPI_Comm communicator() const { return communicator_; }
  const dealii::IndexSet& locally_owned_dofs() const { return locally_owned_; }

private:
  /// Adds the selected components of every DoF on the faces `selected` accepts to `constraints`.
  unsigned int constrain_faces(
      const std::function<bool(const dealii::DoFHandler<2, 3>::face_iterator&)>& selected,
      const dealii::ComponentMask& components, dealii::AffineConstraints<double>& constraints) const;

  /// Cell stiffness and consistent load vector (no constraints). `applied` gets the cell's resultant
  /// force and moment about the origin.
  void assemble_cell(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell, const ShellLoads& loads,
                     dealii::FullMatrix<double>& cell_matrix, dealii::Vector<double>& cell_rhs) const;
  void compute_force_balance();
  dealii::Vector<double> gather(const dealii::PETScWrappers::MPI::Vector& v) const;
  dealii::PETScWrappers::MPI::Vector distribute_vector(const dealii::Vector<double>& v) const;

  const dealii::Triangulation<2, 3>* triangulation_;
  MPI_Comm communicator_;
  std::map<dealii::types::material_id, ShellMaterial> materials_;
  ShellParameters parameters_;
  dealii::FESystem<2, 3> fe_;
  dealii::MappingQ<2, 3> mapping_;
  dealii::DoFHandler<2, 3> dof_handler_;
  dealii::IndexSet locally_owned_;
  dealii::IndexSet locally_relevant_;
  dealii::AffineConstraints<double> constraints_;
  dealii::PETScWrappers::MPI::SparseMatrix stiffness_;
  dealii::PETScWrappers::MPI::Vector rhs_;
  dealii::Vector<double> nodal_loads_;
  dealii::Vector<double> solution_;
  ShellLoads loads_;  ///< those of the last assembly, for the force balance
  ShellForceBalance balance_;
};

}  // namespace silo::fem
