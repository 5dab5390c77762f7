// The shell model of one silo: the midsurface mesh of its barrel and hopper (shell_mesh), the
// Reissner-Mindlin shell on it, the supports a designer picks, the load cases (uniform pressure, the
// EN 1991-4 style filling and discharge loads, self-weight, nodal loads from the DEM coupling), and
// the results a wall check needs: membrane forces, bending moments and face stresses in the
// meridional / hoop frame, maxima with their wall locations, a meridian profile, the reactions, the
// linear buckling factor and a ParaView file.
//
// Frames and signs (every result): e_h = e_z x x / |e_z x x| (hoop), e_m = n x e_h (meridional,
// pointing up the wall), n the outward midsurface normal. Face stresses sigma(zeta) = N / t +
// 12 zeta M / t^3, the inner face (in contact with the solid) at zeta = -t/2, the outer at +t/2.
// Tension positive. Locations are inner-wall locations (fem::locate_on_wall), as the DEM sensors use.
#pragma once

#include "silo/fem/reissner_mindlin_shell.hpp"
#include "silo/fem/shell_mesh.hpp"
#include "silo/fem/silo_loads.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace silo::fem {

/// How the silo is held.
enum class SiloSupport {
  ring_at_junction,    ///< u_z = u . e_theta = 0 on the crease ring (a seat under the transition); default
  top_rim_suspension,  ///< u_z = u . e_theta = 0 on the top rim (hung from the top)
  clamped_base_flange  ///< all six components fixed on the orifice rim (a flange at the outlet)
};

/// Parses "ring at junction" | "top rim suspension" | "clamped base flange"; throws otherwise.
SiloSupport silo_support_from_string(const std::string& name);
std::string to_string(SiloSupport support);

/// The wall material (both regions; the thicknesses come from the geometry).
struct WallMaterial {
  double youngs_modulus_Pa = 3.3e9;
  double poisson_ratio = 0.37;
  double density_kg_m3 = 1190.0;
};

struct SiloShellSettings {
  silo::geometry::SiloGeometry geometry;
  WallMaterial material;
  ShellParameters shell;  ///< degree, drilling factor, shear correction
  ShellMeshResolution resolution;
  SiloSupport support = SiloSupport::ring_at_junction;
  double gravity_m_s2 = 9.81;
  bool self_weight = false;  ///< add the wall's own weight rho t g to every load case
};

/// A load case. The internal pressure and the solid's wall pressures act on the INNER wall (as in a
/// silo, and as CalculiX applies a pressure on S8R shells) and are carried to the midsurface with the
/// ratio of the two areas (r_inner / r_mid along the same fibre), so the total force is the inner
/// wall's: the barrel's hoop force under a pressure p is p R with R the inner radius.
struct SiloLoadCase {
  std::string name;
  double pressure_Pa = 0.0;  ///< uniform internal pressure on the inner wall (> 0 pushes outwards)
  /// The EN 1991-4 style solid loads (normal pressure and downward wall friction), if any.
  std::optional<loads::BulkSolid> bulk_solid;
  loads::LoadCaseOptions solid_options;
};

/// One point's results in the wall frame.
struct WallPointResult {
  silo::geometry::WallLocation location;  ///< inner-wall location (region, z, theta)
  dealii::Point<3> midsurface_point;
  double radius_m;  ///< of the midsurface point
  double N_meridional_N_m, N_hoop_N_m, N_shear_N_m;
  double M_meridional_N, M_hoop_N, M_twist_N;  ///< [N m / m]
  double sigma_meridional_inner_Pa, sigma_meridional_outer_Pa;
  double sigma_hoop_inner_Pa, sigma_hoop_outer_Pa, sigma_hoop_mid_Pa;
  double sigma_vm_inner_Pa, sigma_vm_outer_Pa;
  double sigma_max_principal_Pa;  ///< the larger over both faces
  double u_normal_m;              ///< displacement along the outward normal
  double deflection_m;            ///< |u|
  dealii::Tensor<1, 3> displacement_m;
};

/// A maximum and where it is.
struct LocatedMaximum {
  double value = 0.0;
  silo::geometry::WallLocation at{silo::geometry::WallRegion::barrel, 0.0, 0.0};
};

struct SiloShellSummary {
  LocatedMaximum max_von_mises_Pa, max_principal_Pa, max_deflection_m;
  dealii::Tensor<1, 3> total_applied_force_N, support_reaction_N;
  double relative_residual = 0.0;
  unsigned int n_dofs = 0, n_cells = 0, mpi_ranks = 1;
  std::optional<double> lba_factor;
  std::string hopper_class;       ///< "steep" / "shallow" for a solid load case, else empty
  unsigned int points_rated = 0;  ///< wall points the maxima are taken over
};

class SiloShellModel {
public:
  /// Builds the mesh on `communicator` (several ranks: a parallel::shared::Triangulation split by
  /// METIS) and distributes the DoFs. Throws std::invalid_argument for a bad geometry or material.
  SiloShellModel(const SiloShellSettings& settings, MPI_Comm communicator);

  /// Applies the supports, assembles the load case (plus the nodal loads already in nodal_loads())
  /// and solves it.
  void solve(const SiloLoadCase& load_case);

  /// Nodal loads for the next solve (the coupling's exactly conservative loads): size n_dofs.
  dealii::Vector<double>& nodal_loads() { return shell_->nodal_loads(); }

  /// The smallest positive linear buckling factor of the solved case under the same supports.
  double linear_buckling_factor();

  /// The results at every Gauss-Lobatto point (p + 1 per direction) of every cell, and their maxima.
  SiloShellSummary summary() const;
  /// The same with the maxima taken over the points where `where` holds only (a wall zone).
  SiloShellSummary summary(const std::function<bool(const geometry::WallLocation&)>& where) const;

  /// The meridian theta = 0: `per_cell` points per cell from the orifice to the top, each cell's
  /// ends included (so the crease appears once from each side).
  std::vector<WallPointResult> meridian(unsigned int per_cell = 8) const;

  /// The results at the points (unit cell coordinates) of one cell, from one evaluation of the cell.
  std::vector<WallPointResult> wall_results_on_cell(
      const dealii::DoFHandler<2, 3>::active_cell_iterator& cell, const dealii::Quadrature<2>& points) const;

  /// The result at one point of a cell.
  WallPointResult wall_result(const dealii::DoFHandler<2, 3>::active_cell_iterator& cell,
                              const dealii::Point<2>& unit_point) const;

  /// A field beside the solution in the ParaView output: values on a DoFHandler of this model's
  /// triangulation, scalar or a 3-vector (its components written as one vector).
  struct ExtraField {
    const dealii::DoFHandler<2, 3>* dof_handler;
    const dealii::Vector<double>* values;
    std::string name;
  };

  /// ParaView output of the solved case: `stem`.vtu (curved cells of the mapping's degree) with the
  /// displacement, normal deflection, membrane forces, moments and face stresses and the `extra`
  /// fields, written by rank 0 from the whole mesh. Returns the file name written (on rank 0; empty
  /// elsewhere).
  std::string write_vtu(const std::string& directory, const std::string& stem,
                        const std::vector<ExtraField>& extra = {}) const;

  const ReissnerMindlinShell& shell() const { return *shell_; }
  const SiloShellSettings& settings() const { return settings_; }
  const ShellMidsurface& midsurface() const { return midsurface_; }
  const dealii::Triangulation<2, 3>& triangulation() const { return *triangulation_; }
  MPI_Comm communicator() const { return communicator_; }

private:
  /// Replaces the shell's constraints by the supports of settings().support.
  void apply_supports();

  SiloShellSettings settings_;
  MPI_Comm communicator_;
  ShellMidsurface midsurface_;
  std::unique_ptr<dealii::Triangulation<2, 3>> triangulation_;
  std::unique_ptr<ReissnerMindlinShell> shell_;
  std::string hopper_class_;
  bool solved_ = false;
};

/// A shell point's resultants in the wall frame (e_h, e_m of the header) and its face stresses; the
/// `location` is left to the caller (it needs the geometry and the cell's region).
WallPointResult wall_frame_result(const ShellPointResult& point);

/// Plane-stress invariants of a (meridional, hoop, shear) stress state.
double von_mises(double s11, double s22, double s12);
double max_principal(double s11, double s22, double s12);

}  // namespace silo::fem
