// The input deck of a silo case: one plain struct per `.prm` subsection.
//
// The deck is a deal.II ParameterHandler file. parameters.cpp declares every entry with a pattern
// and a one-line documentation string, parses it, and checks what a pattern cannot (restitution in
// (0, 1], an orifice narrower than the barrel, ...). Every error names the file, the line and the
// entry; nothing is written before a deck has been parsed and checked in full.
//
// Subsections and entries are named as in the comments below ("Geometry" / "Orifice diameter").
// Units are SI: m, kg, s, Pa; angles in deg, moisture in %. The deck grammar is deal.II's
// (`subsection NAME` ... `end`, `set NAME = VALUE`, '#' comments, a trailing '\' joins lines), with
// three restrictions: an entry may be set only once, `include` is refused, and subsections do not
// nest. Entries a deck leaves out keep the defaults below.
#pragma once

#include "silo/geometry/silo_geometry.hpp"

#include <nlohmann/json.hpp>

#include <ostream>
#include <stdexcept>
#include <string>

namespace silo::app {

/// A bad input deck: what() reads "FILE:LINE: entry 'Subsection/Entry': what is wrong".
class InputError : public std::runtime_error {
public:
  InputError(std::string file, unsigned int line, std::string entry, const std::string& message);
  const std::string& file() const { return file_; }
  unsigned int line() const { return line_; }          ///< 1-based; 0 when the problem has no line
  const std::string& entry() const { return entry_; }  ///< "Subsection/Entry name" or ""

private:
  std::string file_;
  unsigned int line_;
  std::string entry_;
};

struct RunParameters {                // subsection Run
  unsigned int seed = 1;              // Seed
  unsigned int threads = 0;           // Threads (0: OpenMP default)
  double progress_interval_s = 10.0;  // Progress interval (wall-clock seconds between progress lines)
};

struct GeometryParameters {                // subsection Geometry
  double barrel_inner_diameter_m = 0.150;  // Barrel inner diameter
  double barrel_height_m = 0.500;          // Barrel height
  double hopper_angle_deg = 55.0;          // Hopper angle, as written in the deck (deg, in (0, 90))
  std::string hopper_angle_convention = "to horizontal";  // Hopper angle convention:
                                                          // "to horizontal" | "half-angle from vertical".
                                                          // hopper_angle_deg is NOT converted: the angle to
                                                          // the horizontal is 90 - hopper_angle_deg when the
                                                          // convention is "half-angle from vertical".
  double orifice_diameter_m = 0.040;                      // Orifice diameter
  double barrel_wall_thickness_m = 0.003;                 // Barrel wall thickness
  double hopper_wall_thickness_m = 0.003;                 // Hopper wall thickness
  std::string wall_mesh = "generated";                    // Wall mesh: "generated" or a path to an STL file.
                                                          // A relative path in a deck file is taken from the
                                                          // deck's folder (from the working directory for
  // parse_case_text); the field holds the resolved path,
  // checked to exist (as_parsed keeps what was written).
  double wall_mesh_length_unit_m = 1.0;        // Wall mesh length unit (0.001 for an STL in mm)
  unsigned int circumferential_segments = 64;  // Circumferential segments of the generated mesh
};

struct BeanParameters {                 // subsection Bean
  double moisture_content_pct = 12.0;   // Moisture content (wet basis, informational)
  std::string shape = "sphere";         // Shape: "sphere" | "clump" (three-sphere bean)
  double diameter_m = 7.88e-3;          // Diameter (sphere: d_mean = (L W T)^(1/3)); must be
                                        // below the orifice diameter (clump: Length must be)
  double length_m = 8.20e-3;            // Length (clump)
  double width_m = 7.52e-3;             // Width (clump)
  double thickness_m = 7.93e-3;         // Thickness (clump); Length >= Width, Length >= Thickness
  double density_kg_m3 = 1200.0;        // Density (not measured by the study: assumed)
  double youngs_modulus_Pa = 2.9329e9;  // Young's modulus (measured)
  double poisson_ratio = 0.138;         // Poisson's ratio, in (-1, 0.5)
  double size_spread = 0.0;             // Size spread: relative sd of the size, five classes
};

struct WallMaterialParameters {             // subsection Wall material
  double density_kg_m3 = 1190.0;            // Density (PMMA)
  double youngs_modulus_Pa = 3.3e9;         // Young's modulus
  double poisson_ratio = 0.37;              // Poisson's ratio, in (-1, 0.5)
  double contact_compliance_m_per_N = 0.0;  // Contact compliance: the wall's give behind a contact, m/N
};

// Both subsections default to these generic values; the reference deck sets the measured
// particle-wall ones (12 %: 0.367, 0.267, 0.043) and the study's choices for particle-particle.
struct InteractionParameters {     // subsections Particle-particle and Particle-wall
  double restitution = 0.5;        // Restitution, in (0, 1]
  double friction = 0.3;           // Friction (Coulomb sliding coefficient)
  double rolling_friction = 0.05;  // Rolling friction (mu_r, dimensionless)
  // Particle-particle only: capillary cohesion between wet beans (0 volume: dry).
  double liquid_bridge_volume_m3 = 0.0;  // Liquid bridge volume, m3
  double surface_tension_N_m = 0.072;    // Surface tension, N/m
  double contact_angle_deg = 0.0;        // Contact angle, degrees
};

struct ContactModelParameters {                         // subsection Contact model
  std::string normal_tangential_law = "hertz-mindlin";  // Normal-tangential law
  std::string rolling_resistance = "type A";            // Rolling resistance: "none" | "type A" | "type C"
  double rolling_damping_ratio = 0.3;                   // Rolling damping ratio (type C only), in [0, 1]
};

struct IntegrationParameters {             // subsection Integration
  double time_step_s = 2e-5;               // Time step
  double reduced_youngs_modulus_Pa = 5e7;  // Reduced Young's modulus (0: use the measured one;
                                           // otherwise at most Bean/Young's modulus)
  double gravity_m_s2 = 9.81;              // Gravity
  double skin_fraction = 0.4;              // Verlet skin, as a fraction of the largest sphere diameter
                                           // (> 0)
};

struct ProcedureParameters {              // subsection Procedure
  double fill_mass_kg = 7.0;              // Fill mass (used when Fill count is 0; then > 0)
  unsigned int fill_count = 0;            // Fill count (beans; 0: fill to Fill mass)
  double insertion_rate_per_s = 4000;     // Insertion rate (beans per second)
  double settle_kinetic_energy_J = 1e-7;  // Settled kinetic energy (mean per bean)
  double max_settle_time_s = 5.0;         // Maximum settle time after the last insertion
  double rest_time_s = 0.1;               // Rest time (after settling, before opening)
  std::string gate = "slide";             // Gate: "slide" | "vanish"
  double gate_speed_m_s = 0.5;            // Gate speed (slide)
  double max_discharge_time_s = 60.0;     // Maximum discharge time
  double jam_time_s = 2.0;                // Jam time: no bean discharged for this long = jammed
  double jam_residue_fraction = 0.01;     // Jam residue fraction: ... unless at most this share is
                                          // left (a residue on the hopper wall), in [0, 1)
  double empty_fraction = 0.0;            // Empty fraction: stop once at most this share remains,
                                          // in [0, 1)
};

struct OutputParameters {               // subsection Output
  double snapshot_interval_s = 0.1;     // Snapshot interval (0: no particle snapshots)
  double load_cell_interval_s = 0.01;   // Load cell interval (sampling of the discharged mass; > 0)
  double sensor_interval_s = 0.01;      // Sensor interval (averaging of the wall sensors A-E; > 0)
  double wall_load_window_s = 0.1;      // Wall load window (impulse windows for the wall model; > 0)
  double profile_band_height_m = 0.02;  // Profile band height (settled wall pressure profile; > 0)
  double checkpoint_interval_s = 900;   // Checkpoint interval (wall-clock s between checkpoints; 0: none)
};

struct ShellModelParameters {                // subsection Shell model
  unsigned int degree = 4;                   // Degree (p of FE_Q and MappingQ, 1..6)
  unsigned int circumferential_cells = 32;   // Circumferential cells (a multiple of 4)
  unsigned int barrel_meridional_cells = 0;  // Barrel meridional cells (0: near-square cells)
  unsigned int hopper_meridional_cells = 0;  // Hopper meridional cells (0: near-square cells)
  unsigned int global_refinements = 0;       // Global refinements
  std::string support = "ring at junction";  // Support
  bool self_weight = true;                   // Self weight ("true" | "false")
  bool buckling_analysis = false;            // Buckling analysis (linear, SLEPc)
};

struct SiloLoadParameters {                 // subsection Silo loads (EN 1991-4 style reference loads)
  double bulk_unit_weight_N_m3 = 7360.0;    // Bulk unit weight
  double lateral_pressure_ratio = 0.63;     // Lateral pressure ratio K
  double wall_friction_barrel = 0.267;      // Wall friction barrel
  double wall_friction_hopper = 0.267;      // Wall friction hopper
  double internal_friction_angle_deg = 25;  // Internal friction angle (hopper discharge)
  double discharge_factor_C_h = 1.15;       // Discharge factor C_h
  double discharge_factor_C_w = 1.10;       // Discharge factor C_w
  double bottom_load_factor_C_b = 1.0;      // Bottom load factor C_b
};

struct WallCheckParameters {           // subsection Wall check (silo run: the verdict)
  double allowable_stress_Pa = 5e6;    // Allowable stress (long-term PMMA design stress)
  double deflection_limit_m = 1e-3;    // Deflection limit
  double required_lba_factor = 2.0;    // Required LBA factor
  bool buckling_analysis = true;       // Buckling analysis (LBA of every load case)
  double envelope_window_s = 0.5;      // Envelope window (discharge-peak averaging window)
  double envelope_patch_m = 0.038;     // Envelope patch size (discharge-peak: the sensors' side)
  double geometry_tolerance_m = 1e-3;  // Geometry tolerance (DEM wall to shell inner face)
  bool mesh_sensitivity = true;        // Mesh sensitivity (the governing case on a refined mesh)
};

struct CaseParameters {
  std::string source;  ///< file the deck came from (or the embedded default's name)
  RunParameters run;
  GeometryParameters geometry;
  BeanParameters bean;
  WallMaterialParameters wall_material;
  InteractionParameters particle_particle;
  InteractionParameters particle_wall;
  ContactModelParameters contact_model;
  IntegrationParameters integration;
  ProcedureParameters procedure;
  OutputParameters output;
  ShellModelParameters shell_model;
  SiloLoadParameters silo_loads;
  WallCheckParameters wall_check;
  nlohmann::json as_parsed;  ///< every entry as parsed, for manifest.json
};

/// Parses and checks a deck file. Throws InputError: for a file that cannot be read (line 0, no
/// entry); an unknown subsection or entry, or a value failing its pattern (the line of the
/// statement); a value that breaks a physical check (the line of the entry, or line 0 and
/// "(default)" in the message when the deck left it at its default; a check between two entries
/// names the one the deck set). `source` is `path`; `as_parsed` holds every entry as text.
CaseParameters parse_case_file(const std::string& path);

/// Parses and checks deck text; `name` stands for the file in error messages and in `source`.
CaseParameters parse_case_text(const std::string& text, const std::string& name);

/// The silo's geometry as the case describes it (the hopper angle converted to the to-horizontal
/// convention).
geometry::SiloGeometry silo_geometry(const CaseParameters& params);

/// How far the sliding gate travels from the opening until the orifice is wholly open (m): one and
/// a half orifice diameters and 1 cm.
double gate_travel_m(const geometry::SiloGeometry& geometry);

/// Seconds from the opening until the gate has cleared the orifice: its travel at its speed for a
/// sliding gate, 0 for one that vanishes.
double gate_opening_duration_s(const CaseParameters& params);

/// Writes the full documented template (every entry, its default, pattern and documentation),
/// in declaration order after a short comment header; it parses back to the defaults.
void print_parameter_template(std::ostream& out);

}  // namespace silo::app
