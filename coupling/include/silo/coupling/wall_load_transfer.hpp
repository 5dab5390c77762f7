// The conservative transfer of the DEM's wall loads onto the shell.
//
// Each DEM wall triangle carries a mean force f (its window impulse over the window's length),
// acting at its centroid c on the INNER wall (the DEM walls are the shell's inner face). The shell
// lives on its midsurface, half a thickness further out. For every triangle the set-up finds, once,
// the midsurface point x on the material fibre through c (fem::locate_on_wall's inverse), the
// shell cell holding it and its unit point xi there, and keeps the values of the cell's shape
// functions N_i(xi). A load then goes onto the load vector as
//     F_i += N_i(xi) f          (the u DoFs)
//     M_i += N_i(xi) (c - x) x f  (the rotation DoFs: the moment of f about x, from the lever of
//                                  the inner face and of the facet over the midsurface)
// The shape functions sum to one (FE_Q) and interpolate the position exactly (MappingQ of the
// same degree on the same Gauss-Lobatto points), so sum F_i = f and
// sum x_i x F_i + sum M_i = x x f + (c - x) x f = c x f: the total force and moment of every
// triangle are kept to round-off, its normal and friction components alike (tests/coupling).
//
// The set-up also refuses a shell that is not the DEM wall's: a triangle whose centroid lies
// further than the tolerance from the shell's inner face (the midsurface point less half the
// thickness along the normal) names the triangle, its position and the distance.
#pragma once

#include "silo/coupling/dem_output.hpp"
#include "silo/fem/silo_shell_model.hpp"

#include <deal.II/base/tensor.h>
#include <deal.II/lac/vector.h>

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::coupling {

/// The DEM wall and the shell do not describe the same silo.
class GeometryMismatchError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/// Total force and moment (about the origin) of a set of loads.
struct LoadResultant {
  dealii::Tensor<1, 3> force_N;
  dealii::Tensor<1, 3> moment_N_m;
};

class WallLoadTransfer {
public:
  /// Sets the transfer up for the silo-wall elements (region 0 and 1; the gate and other planes
  /// are not part of the shell). Throws GeometryMismatchError when an element's centroid is more
  /// than `tolerance_m` from the shell's inner face, or lies outside the shell mesh.
  WallLoadTransfer(const fem::SiloShellModel& model, const std::vector<WallElement>& elements,
                   double tolerance_m);

  /// The nodal loads (size n_dofs; forces on the u DoFs, moments on the rotation DoFs) of the mean
  /// force of every element (size: elements; those not on the shell are skipped).
  dealii::Vector<double> nodal_loads(const std::vector<dealii::Tensor<1, 3>>& element_force_N) const;

  /// Force and moment about the origin of the element forces acting at the centroids of the shell's
  /// elements (what the nodal loads must reproduce).
  LoadResultant element_resultant(const std::vector<dealii::Tensor<1, 3>>& element_force_N) const;
  /// Force and moment about the origin of nodal loads: sum over DoFs of x_i x F_i plus the nodal
  /// moments, x_i the DoF's support point.
  LoadResultant nodal_resultant(const dealii::Vector<double>& nodal_loads) const;

  /// The active shell cell (index in the triangulation's active cells) of each element; -1 for an
  /// element that is not on the shell. Groups the elements for the envelope load case.
  const std::vector<int>& cell_of_element() const { return cell_of_element_; }
  unsigned int n_cells() const { return n_cells_; }
  /// The largest distance of an element's centroid from the shell's inner face, and that element.
  double largest_distance_m() const { return largest_distance_m_; }
  std::size_t element_farthest() const { return element_farthest_; }
  std::size_t n_transferred() const { return n_transferred_; }

private:
  struct Entry {
    std::uint32_t element;
    dealii::Tensor<1, 3> lever_m;  ///< centroid minus midsurface point
    std::uint32_t first_dof;       ///< into cell_dofs_: the cell's DoFs
    std::uint32_t first_value;     ///< into values_: N_i(xi) of the cell's shape functions
  };
  std::vector<Entry> entries_;
  std::vector<dealii::types::global_dof_index> cell_dofs_;
  std::vector<unsigned int> components_;  ///< of each shape function of a cell
  std::vector<double> values_;
  std::vector<dealii::Point<3>> centroids_;
  std::vector<dealii::Point<3>> support_points_;  ///< of every DoF
  std::vector<unsigned int> dof_component_;       ///< of every DoF
  std::vector<int> cell_of_element_;
  unsigned int n_cells_ = 0;
  unsigned int dofs_per_cell_ = 0;
  unsigned int n_dofs_ = 0;  ///< dealii::Vector's size_type
  double largest_distance_m_ = 0.0;
  std::size_t element_farthest_ = 0;
  std::size_t n_transferred_ = 0;
};

}  // namespace silo::coupling
