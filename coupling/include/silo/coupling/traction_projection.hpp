// The DEM's wall loads as a traction field, for plots and ParaView: the L2 projection of the
// conservative nodal forces onto the shell's own displacement space.
//
// The nodal forces F^p_j that WallLoadTransfer puts on the shell's Q_p displacement DoFs are the
// load vector of the traction t the triangles exert, F^p_j = int_S N^p_j t dA over the midsurface S
// (here a sum over the triangles' centroids). The field lives in a Q_q space, q <= p (default 1:
// one value per cell corner), whose functions are Q_p functions, N^q_i = sum_j N^q_i(x_j) N^p_j, so
// its load vector is F^q_i = sum_j N^q_i(x_j) F^p_j exactly; its L2 projection t_h = sum_i t_i N^q_i
// (one copy per Cartesian component) solves
//     M t = F^q,    M_ik = int_S N^q_i N^q_k dA.
// The shape functions sum to one, so int_S t_h dA = 1^T M t = 1^T F^q = the triangles' total force:
// the field carries the resultant of the loads it shows, to the solver's tolerance (tests/coupling).
// Why not q = p: the triangles' centroids (4 per cell around at 16 cells, about 8 mm apart along
// the wall) sample the high-order shape functions too coarsely for their integrals, so a uniform
// pressure projected into Q_3 wobbles by 20 % from node to node; bilinear functions are sampled
// well (tests/coupling). The projection smooths: a load on one triangle spreads over the cells
// around its nearest corners. The structural analysis uses the nodal forces, not this field.
//
// The traction is per unit MIDSURFACE area: in the barrel the inner face is smaller by R / (R + t/2),
// so a uniform pressure p on the inner face reads p R / (R + t/2) here. Derived fields at the nodes:
// the normal pressure t . n (n the outward midsurface normal: what the beans push outwards with) and
// the magnitude of the tangential (friction) part.
#pragma once

#include "silo/fem/silo_shell_model.hpp"

#include <deal.II/base/tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/precondition.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <utility>
#include <vector>

namespace silo::coupling {

/// One projected traction field.
struct TractionField {
  dealii::Vector<double> traction_Pa;         ///< on vector_dof_handler(): (t_x, t_y, t_z)
  dealii::Vector<double> normal_pressure_Pa;  ///< on scalar_dof_handler(): t . n, outwards
  dealii::Vector<double> shear_traction_Pa;   ///< on scalar_dof_handler(): |t - (t . n) n|
  unsigned int cg_iterations = 0;             ///< the most over the three components
};

class TractionProjection {
public:
  /// Assembles the midsurface mass matrix of a Q_`degree` field (1 to the shell's degree) on
  /// `model`'s mesh and mapping (set up once per mesh).
  explicit TractionProjection(const fem::SiloShellModel& model, unsigned int degree = 1);

  /// The traction of the nodal loads (size: the shell's n_dofs; only the displacement DoFs are read).
  TractionField project(const dealii::Vector<double>& nodal_loads) const;

  /// int_S t_h dA of a projected traction (by quadrature, independent of the solve).
  dealii::Tensor<1, 3> resultant_N(const dealii::Vector<double>& traction_Pa) const;

  const dealii::DoFHandler<2, 3>& vector_dof_handler() const { return vector_handler_; }
  const dealii::DoFHandler<2, 3>& scalar_dof_handler() const { return scalar_handler_; }

private:
  const fem::SiloShellModel& model_;
  dealii::FESystem<2, 3> vector_fe_;
  dealii::FE_Q<2, 3> scalar_fe_;
  dealii::DoFHandler<2, 3> vector_handler_, scalar_handler_;
  dealii::SparsityPattern sparsity_;
  dealii::SparseMatrix<double> mass_;
  dealii::PreconditionSSOR<dealii::SparseMatrix<double>> preconditioner_;
  /// For each of a cell's shell DoFs: the field's local DoFs of its component with the weight
  /// N^q_i(x_j) of the shell node x_j (none for a rotation DoF).
  std::vector<std::vector<std::pair<unsigned int, double>>> restriction_;
};

}  // namespace silo::coupling
