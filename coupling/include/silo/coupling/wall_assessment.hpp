// The structural verdict of one load case: the shell solved under it, its largest stresses and
// deflection with their wall locations, the linear buckling factor, and the utilization ratios
// against the allowables.
//
// Utilization of a load case = the largest of
//   von Mises          max over both faces of sigma_vm / allowable stress;
//   tension            max principal (tension) stress on either face / allowable stress (PMMA fails
//                      in tension: crazing starts at the tensile face);
//   deflection         largest |u| / deflection limit;
//   buckling           required LBA factor / the LBA factor (the load factor of the first linear
//                      buckling mode must be at least the required one);
// SAFE when it is at most 1. The governing criterion names the ratio that sets it and where.
#pragma once

#include "silo/coupling/wall_load_transfer.hpp"
#include "silo/fem/silo_shell_model.hpp"

#include <deal.II/lac/vector.h>

#include <optional>
#include <string>
#include <vector>

namespace silo::coupling {

struct AssessmentLimits {
  double allowable_stress_Pa = 5e6;  ///< long-term design stress of PMMA
  double deflection_limit_m = 1e-3;
  double required_lba_factor = 2.0;
  bool buckling_analysis = true;
};

/// A zone of the wall: the ring band of meridional arc length s_min..s_max (s from the orifice ring
/// up along the inner wall, all around), e.g. the height of the sensor where the pressure peaks.
struct WallZone {
  std::string name;
  double s_min_m = 0.0, s_max_m = 0.0;
};

/// A load case rated over one zone of the wall only: its largest stresses and deflection there
/// against the same allowables. The buckling factor belongs to the whole shell (its first mode is
/// global), so the zone's utilization leaves it out; the case's utilization includes it.
struct ZoneRating {
  WallZone zone;
  fem::SiloShellSummary shell;  ///< the maxima over the zone's points
  double von_mises_ratio = 0.0, tension_ratio = 0.0, deflection_ratio = 0.0;
  double utilization = 0.0;
  std::string governing;
  geometry::WallLocation governing_at{geometry::WallRegion::barrel, 0.0, 0.0};
  bool safe = false;
};

struct CaseAssessment {
  std::string name;
  std::string source;  ///< "DEM" or "EN 1991-4"
  std::string description;
  fem::SiloShellSummary shell;
  double von_mises_ratio = 0.0, tension_ratio = 0.0, deflection_ratio = 0.0;
  std::optional<double> buckling_ratio;
  double utilization = 0.0;
  std::string governing;  ///< "von Mises", "tension", "deflection" or "buckling"
  geometry::WallLocation governing_at{geometry::WallRegion::barrel, 0.0, 0.0};
  bool safe = false;
  /// DEM cases: the resultants of the DEM element forces on the shell and of the nodal loads, and
  /// |difference| / |element resultant| of force and of moment.
  std::optional<LoadResultant> element_resultant, nodal_resultant;
  double force_rel_error = 0.0, moment_rel_error = 0.0;
  std::vector<fem::WallPointResult> meridian;  ///< theta = 0
  std::optional<ZoneRating> zone;              ///< the case over the zone asked for
};

/// Solves `load_case` on `model` with `nodal_loads` (the DEM loads through the transfer; null for a
/// code load case) and assesses it, over the whole wall and, if given, over `zone` on its own.
CaseAssessment assess_load_case(fem::SiloShellModel& model, const fem::SiloLoadCase& load_case,
                                const dealii::Vector<double>* nodal_loads, const AssessmentLimits& limits,
                                const WallZone* zone = nullptr);

/// The solved case of `model` rated over `zone`. Throws std::invalid_argument when no wall point
/// (Gauss-Lobatto point of the shell's cells) lies in the zone.
ZoneRating rate_zone(const fem::SiloShellModel& model, const WallZone& zone, const AssessmentLimits& limits);

/// Fills the utilization ratios, the governing criterion and the verdict from `shell` and the limits.
void rate(CaseAssessment& assessment, const AssessmentLimits& limits);

}  // namespace silo::coupling
