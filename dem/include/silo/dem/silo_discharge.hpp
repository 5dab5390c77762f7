// The lab procedure on a DEM system: fill by rain insertion, settle, rest, open the gate, discharge
// until empty or jammed, weighing what passes the orifice plane (the load cell).
//
// Coordinates follow the silo geometry: z = 0 on the orifice plane, the axis at x = y = 0.
#pragma once

#include "silo/dem/insertion.hpp"
#include "silo/dem/simulation.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace silo::dem {

enum class DischargePhase { fill, settle, rest, discharge, done };
const char* to_string(DischargePhase phase);

enum class GateOpening { slide, vanish };

struct SiloDischargeSettings {
  RainInsertionSettings fill;
  double settle_kinetic_energy_J = 1e-7;  ///< settled once the mean kinetic energy per body is below
  double max_settle_time_s = 5.0;
  double rest_time_s = 0.1;
  GateOpening gate = GateOpening::slide;
  double gate_speed_m_s = 0.5;
  double gate_travel_m = 0.1;  ///< the sliding gate is removed after this travel
  double removal_z_m = -0.1;   ///< bodies below this height have left the rig
  double max_discharge_time_s = 60.0;
  double jam_time_s = 2.0;  ///< no body through the orifice for this long: jammed
  /// ... unless at most this share of the charge is left: a few beans lodged on the hopper wall
  /// are a residue, not an arch over the orifice (the flow ran until the silo was empty).
  double jam_residue_fraction = 0.01;
  double empty_fraction = 0.0;  ///< stop once at most this share of the charge remains
  double load_cell_interval_s = 0.01;
  double snapshot_interval_s = 0.0;   ///< 0: no snapshots
  double progress_interval_s = 10.0;  ///< wall-clock seconds between progress reports
};

struct LoadCellSample {
  double time_s;   ///< since the gate opened
  double mass_kg;  ///< discharged mass (bodies whose centre has passed below the orifice plane)
};

struct SiloDischargeResult {
  std::uint64_t bodies_inserted = 0;
  double charge_kg = 0.0;
  double fill_end_s = 0.0, settle_end_s = 0.0, open_time_s = 0.0, end_time_s = 0.0;
  bool settled = false;  ///< false when the settle phase hit its time limit
  bool jammed = false;
  bool emptied = false;
  bool stopped_with_residue = false;  ///< flow stopped with at most jam_residue_fraction left
  /// The end-of-step observer stopped the run (to resume later from a checkpoint): the other
  /// fields hold what was known at that point.
  bool interrupted = false;
  double discharged_kg = 0.0;
  /// Bean accounting at the end: charged (in the silo, above the orifice plane, when the gate
  /// opened) = discharged (below the plane or removed below the rig) + remaining (still above it).
  std::uint64_t charged_count = 0, discharged_count = 0, remaining_count = 0;
  double remaining_kg = 0.0;
  double discharge_time_s = 0.0;  ///< from opening until the last body passed (or the stop)
  double flow_rate_kg_s = 0.0;    ///< least-squares slope of the load cell over 20-80 % of the discharge
  std::vector<LoadCellSample> load_cell;
};

/// Least-squares slope of mass against time over the samples between `lo` and `hi` of `total`.
double steady_flow_rate(const std::vector<LoadCellSample>& samples, double total_kg, double lo = 0.2,
                        double hi = 0.8);

/// Wall-clock seconds left in a phase that went from `fraction_start` to `fraction_now` done in
/// `elapsed_s`, at that pace; negative when it made no progress (no estimate). `fraction_start` is
/// not zero for a run resumed in the middle of the phase.
double phase_eta_s(double elapsed_s, double fraction_start, double fraction_now);

/// How much of a discharge is done: it ends when the charge has left or at the time limit,
/// whichever comes first, so the larger of the two shares (0..1); the progress line's ETA.
double discharge_fraction_done(double discharged_kg, double charge_kg, double discharge_time_s,
                               double max_discharge_time_s);

class SiloDischarge {
public:
  struct Observers {
    /// Every snapshot interval of simulated time, and once at the end of each phase.
    std::function<void(const Simulation&, DischargePhase)> snapshot;
    /// Every load cell interval after opening.
    std::function<void(const LoadCellSample&)> load_cell;
    /// A progress line, a few times a minute at most.
    std::function<void(const std::string&)> progress;
    /// Once at each phase change (the phase that starts).
    std::function<void(const Simulation&, DischargePhase)> phase_change;
    /// After every time step (instruments with their own cadence).
    std::function<void(const Simulation&, DischargePhase)> after_step;
    /// At the end of every step of every phase, when the procedure's state is complete (the place
    /// for a checkpoint: save_state here and the resumed run continues with the next step).
    /// Returning true stops the run; run() then returns with `interrupted` set.
    std::function<bool(const Simulation&, DischargePhase)> end_of_step;
  };

  /// `gate_wall` is the index of the gate mesh in the simulation (or -1 with no gate, e.g. when
  /// the orifice is closed by a plane `gate_plane`).
  SiloDischarge(Simulation& sim, SiloDischargeSettings settings, int bean_shape, int gate_wall,
                int gate_plane = -1);
  /// A fill of several bean shapes (the classes of a size distribution, insertion.hpp).
  SiloDischarge(Simulation& sim, SiloDischargeSettings settings, std::vector<int> bean_shapes, int gate_wall,
                int gate_plane = -1);

  /// Runs the procedure from where it stands: from the start, or from the step after the one
  /// at which a checkpoint was saved (load_state), until the silo is empty, jammed, at the time
  /// limit, or stopped by Observers::end_of_step.
  SiloDischargeResult run(const Observers& observers);

  /// The procedure's own state (phase, insertion counters, load cell, clocks of the jam and
  /// empty checks); the DEM system saves itself (Simulation::save_state).
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

  DischargePhase phase() const { return phase_; }

private:
  /// One list of the procedure's checkpoint state for saving and loading (Simulation's pattern).
  template <typename Self, typename Io>
  static void transfer_state(Self& self, Io& io);

  double discharged_mass_kg() const;
  void remove_departed();
  void maybe_progress(const Observers& obs, DischargePhase phase, double fraction_done);
  void open_gate();

  Simulation& sim_;
  SiloDischargeSettings settings_;
  int gate_wall_, gate_plane_;
  double removed_mass_kg_ = 0.0;
  std::uint64_t removed_count_ = 0;
  // Where the procedure stands: what a checkpoint must hold besides the DEM system.
  DischargePhase phase_ = DischargePhase::fill;
  bool started_ = false;  ///< the fill phase has begun
  double next_snapshot_s_ = 0.0;
  RainInserter inserter_;
  std::uint64_t target_count_ = 0;
  double settle_start_s_ = 0.0;
  double rest_end_s_ = 0.0;
  double baseline_kg_ = 0.0;  ///< below the orifice plane before opening (none in a closed silo)
  std::uint64_t baseline_count_ = 0;
  double gate_travel_m_ = 0.0;
  double next_sample_s_ = 0.0;
  double last_change_time_s_ = 0.0, last_mass_kg_ = 0.0;
  SiloDischargeResult result_;
  double wall_start_ = 0.0, last_progress_ = 0.0, phase_wall_start_ = 0.0;
  double phase_fraction_start_ = 0.0;  // fraction_done when this process entered the phase
  DischargePhase progress_phase_ = DischargePhase::done;
  std::uint64_t steps_at_last_progress_ = 0;
};

}  // namespace silo::dem
