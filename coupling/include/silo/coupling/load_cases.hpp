// The wall's load cases from a DEM run, and the EN 1991-4 style code loads of the same beans.
//
//   fill            the mean wall loads over the rest: the whole charge in, static, before the gate
//                   opens (the windows inside [settle end, opening]).
//   discharge-mean  the mean over the steady discharge: from 20 % to 80 % of the discharged mass
//                   (the flow rate's window).
//   discharge-peak  the envelope: for every sensor-sized patch of the wall (wall_patches), the span of
//                   consecutive windows of the envelope length (default 0.5 s) within the discharge
//                   with the largest normal force on it; each patch's triangles carry their mean force
//                   over the span picked for the patch. Not an equilibrium state (each part of the wall takes
//                   its own worst moment), as a design envelope is not; funnel flow's overpressures at the
//                   stagnant zone's edge appear here.
//   en1991-filling, en1991-discharge  the analytic Janssen barrel and EN 1991-4 hopper pressures
//                   (fem/silo_loads.hpp) with the bulk unit weight, Janssen's K and the wall friction
//                   taken from the DEM run's settled bed (each number's source is stated).
#pragma once

#include "silo/coupling/dem_output.hpp"
#include "silo/fem/silo_loads.hpp"
#include "silo/geometry/silo_geometry.hpp"

#include <deal.II/base/tensor.h>

#include <string>
#include <vector>

namespace silo::coupling {

/// The mean force on every DEM wall element over a span of simulated time.
struct DemLoadCase {
  std::string name;
  std::string description;  ///< how the loads were formed (for the report)
  double start_s = 0.0;
  double end_s = 0.0;
  std::size_t windows = 0;  ///< DEM impulse windows used (summed over cells for the envelope)
  std::vector<dealii::Tensor<1, 3>> element_force_N;
  /// The envelope only: per shell cell the start of the span picked (NaN for a cell with no load).
  std::vector<double> cell_span_start_s;
};

/// The mean over the windows inside [t0_s, t1_s]; throws DemOutputError (naming wall_loads.csv)
/// when no window lies inside.
DemLoadCase mean_load_case(const WallLoadHistory& history, const std::string& name, double t0_s, double t1_s,
                           const std::string& description);

/// The mean over the windows whose mid-time lies inside [t0_s, t1_s] (the steady discharge: its
/// ends fall inside windows); the case's start_s and end_s say the span used. Throws DemOutputError
/// when no window's middle lies inside.
DemLoadCase centred_load_case(const WallLoadHistory& history, const std::string& name, double t0_s,
                              double t1_s, const std::string& description);

/// The rest, [settle end, opening]. When the run's windows straddle the rest (older runs did not
/// split them at the phases), the windows overlapping it that end by the opening are used and the
/// description says so.
DemLoadCase fill_load_case(const WallLoadHistory& history, const DemRunRecord& run);

/// The envelope over spans of `span_s` within [t0_s, t1_s], by group of elements (a patch of the wall,
/// or a shell cell): `cell_of_element` maps each element to its group (-1: none; those keep the mean
/// over [t0_s, t1_s]), `n_cells` groups in all. The normal
/// force of an element is the component of its force against its normal (the beans push the wall
/// outwards). A discharge shorter than one span uses the whole discharge (said in the description).
DemLoadCase envelope_load_case(const WallLoadHistory& history, const std::vector<int>& cell_of_element,
                               unsigned int n_cells, double t0_s, double t1_s, double span_s);

/// Sensor-sized patches of the wall for the envelope: the meridian (arc length from the orifice
/// ring, across the transition) cut into bands of `side_m`, each band into sectors of about `side_m`
/// of its own circumference. Returns each element's patch (-1 for elements not on the silo wall) and
/// sets `n_patches`. The envelope at this scale is a wall pressure as a 38 mm sensor would read it,
/// not a single triangle's (which a few bean contacts make noisy: the largest of many noisy spans
/// would grow with the noise, not with the flow).
std::vector<int> wall_patches(const std::vector<WallElement>& elements,
                              const geometry::SiloGeometry& geometry, double side_m, unsigned int& n_patches);

/// The EN 1991-4 style solid of a DEM run's settled bed, and where each number came from.
struct DerivedSolid {
  fem::loads::BulkSolid solid;
  std::string unit_weight_source, lateral_ratio_source, wall_friction_source, internal_friction_source;
  double barrel_bed_depth_m = 0.0;
  unsigned int bands_used = 0;
};

/// From the rest wall profile (rest_wall_profile.csv: bands of height with their mean normal and
/// downward shear traction and region) and the rest record:
///   gamma = bed weight / volume below the bed surface (the bulk unit weight);
///   mu_w  = sum of shear / sum of pressure over the barrel bands deeper than 3 cm below the surface
///           and at least 2 cm above the transition (the friction the bed mobilises); the hopper's
///           the same over the hopper bands;
///   K     = the one-parameter least-squares fit of Janssen's p_h(h) = gamma R / (2 mu) (1 - exp(-h /
///           z0)), z0 = R / (2 K mu) over those barrel bands (K in steps of 0.001 over [0.1, 3], as
///           bench/paper-janssen-k does).
/// A bed too shallow for 4 barrel bands keeps the deck's K and barrel friction (`fallback`), as
/// a hopper with no loaded band keeps the deck's hopper friction; the sources say which.
/// The internal friction angle always comes from the deck (a DEM run does not measure it).
DerivedSolid derive_solid(const NumericTable& rest_profile, const DemRunRecord& run,
                          const geometry::SiloGeometry& geometry, const fem::loads::BulkSolid& fallback,
                          double gravity_m_s2);

}  // namespace silo::coupling
