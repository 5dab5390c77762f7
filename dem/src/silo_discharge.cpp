#include "silo/dem/silo_discharge.hpp"

#include "silo/dem/checkpoint.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

namespace silo::dem {
namespace {

double wall_clock_s() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

}  // namespace

const char* to_string(DischargePhase phase) {
  switch (phase) {
    case DischargePhase::fill:
      return "fill";
    case DischargePhase::settle:
      return "settle";
    case DischargePhase::rest:
      return "rest";
    case DischargePhase::discharge:
      return "discharge";
    case DischargePhase::done:
      return "done";
  }
  return "?";
}

double steady_flow_rate(const std::vector<LoadCellSample>& samples, double total_kg, double lo, double hi) {
  double n = 0, st = 0, sm = 0, stt = 0, stm = 0;
  for (const auto& s : samples) {
    if (s.mass_kg < lo * total_kg || s.mass_kg > hi * total_kg) continue;
    n += 1;
    st += s.time_s;
    sm += s.mass_kg;
    stt += s.time_s * s.time_s;
    stm += s.time_s * s.mass_kg;
  }
  const double denom = n * stt - st * st;
  if (n < 2 || denom <= 0.0) return 0.0;
  return (n * stm - st * sm) / denom;
}

SiloDischarge::SiloDischarge(Simulation& sim, SiloDischargeSettings settings, int bean_shape, int gate_wall,
                             int gate_plane)
    : SiloDischarge(sim, std::move(settings), std::vector<int>{bean_shape}, gate_wall, gate_plane) {}

SiloDischarge::SiloDischarge(Simulation& sim, SiloDischargeSettings settings, std::vector<int> bean_shapes,
                             int gate_wall, int gate_plane)
    : sim_(sim),
      settings_(std::move(settings)),
      gate_wall_(gate_wall),
      gate_plane_(gate_plane),
      inserter_(settings_.fill, std::move(bean_shapes)) {
  if (!(settings_.load_cell_interval_s > 0.0))
    throw std::invalid_argument("load cell interval must be positive");
}

double SiloDischarge::discharged_mass_kg() const {
  double m = removed_mass_kg_;
  for (std::size_t b = 0; b < sim_.num_bodies(); ++b) {
    if (sim_.body_position(b).z() < 0.0) m += sim_.body_mass(b);
  }
  return m;
}

void SiloDischarge::remove_departed() {
  const double z_out = settings_.removal_z_m;
  double mass = 0.0;
  sim_.remove_bodies_if([&](std::size_t b) {
    if (sim_.body_position(b).z() < z_out) {
      mass += sim_.body_mass(b);
      ++removed_count_;
      return true;
    }
    return false;
  });
  removed_mass_kg_ += mass;
}

double phase_eta_s(double elapsed_s, double fraction_start, double fraction_now) {
  const double progress = fraction_now - fraction_start;
  if (!(progress > 0.0)) return -1.0;
  return elapsed_s * (1.0 - fraction_now) / progress;
}

double discharge_fraction_done(double discharged_kg, double charge_kg, double discharge_time_s,
                               double max_discharge_time_s) {
  const double by_mass = charge_kg > 0.0 ? discharged_kg / charge_kg : 0.0;
  const double by_time = max_discharge_time_s > 0.0 ? discharge_time_s / max_discharge_time_s : 0.0;
  return std::clamp(std::max(by_mass, by_time), 0.0, 1.0);
}

void SiloDischarge::maybe_progress(const Observers& obs, DischargePhase phase, double fraction_done) {
  if (!obs.progress) return;
  const double now = wall_clock_s();
  if (phase != progress_phase_) {
    progress_phase_ = phase;
    phase_wall_start_ = now;
    phase_fraction_start_ = fraction_done;
  }
  if (now - last_progress_ < settings_.progress_interval_s) return;
  const double rate =
      static_cast<double>(sim_.steps_done() - steps_at_last_progress_) / (now - last_progress_);
  char eta[64] = "ETA unknown (runs until settled)";
  if (fraction_done > 0.0 && fraction_done < 1.0) {
    // Phase-local estimate: the rest of this phase at the pace it went so far in this process. A
    // resumed run enters its phase part done, so the pace counts from the fraction it resumed at.
    const double eta_s = phase_eta_s(now - phase_wall_start_, phase_fraction_start_, fraction_done);
    if (eta_s >= 0.0)
      std::snprintf(eta, sizeof eta, "phase %.0f %% done, ETA %.0f s", 100.0 * fraction_done, eta_s);
    else
      std::snprintf(eta, sizeof eta, "phase %.0f %% done, ETA unknown", 100.0 * fraction_done);
  }
  char line[256];
  std::snprintf(line, sizeof line, "[%s] t = %.3f s simulated, %zu bodies, %.0f steps/s, %.0f s elapsed, %s",
                to_string(phase), sim_.time_s(), sim_.num_bodies(), rate, now - wall_start_, eta);
  obs.progress(line);
  last_progress_ = now;
  steps_at_last_progress_ = sim_.steps_done();
}

void SiloDischarge::open_gate() {
  if (settings_.gate == GateOpening::vanish) {
    if (gate_wall_ >= 0) sim_.wall(gate_wall_).set_enabled(false);
    if (gate_plane_ >= 0) sim_.plane(gate_plane_).enabled = false;
  } else {
    if (gate_wall_ >= 0) sim_.wall(gate_wall_).set_velocity(Vec3(settings_.gate_speed_m_s, 0.0, 0.0));
    if (gate_plane_ >= 0) sim_.plane(gate_plane_).enabled = false;
  }
}

// The procedure as a sequence of phases, each a loop of steps. All that a loop carries from one
// step to the next lives in members, so that a run stopped at the end of any step (end_of_step)
// and restored from a checkpoint enters the same loop at the next step and goes on bitwise as if
// it had not stopped.
SiloDischargeResult SiloDischarge::run(const Observers& obs) {
  SiloDischargeResult& result = result_;
  result.interrupted = false;
  const double dt = sim_.time_step_s();
  wall_start_ = last_progress_ = wall_clock_s();
  steps_at_last_progress_ = sim_.steps_done();
  progress_phase_ = DischargePhase::done;
  auto snapshot_due = [&](DischargePhase phase) {
    if (settings_.snapshot_interval_s <= 0.0 || !obs.snapshot) return;
    if (sim_.time_s() + 0.5 * dt >= next_snapshot_s_) {
      obs.snapshot(sim_, phase);
      next_snapshot_s_ += settings_.snapshot_interval_s;
    }
  };
  auto phase_change = [&](DischargePhase phase) {
    if (obs.phase_change) obs.phase_change(sim_, phase);
  };
  auto stop_requested = [&](DischargePhase phase) {
    if (obs.end_of_step && obs.end_of_step(sim_, phase)) {
      result.interrupted = true;
      return true;
    }
    return false;
  };
  const std::uint64_t remove_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.01 / dt));
  const std::uint64_t check_every = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(0.005 / dt));

  // ---- fill ----
  if (!started_) {
    started_ = true;
    next_snapshot_s_ = sim_.time_s();
    target_count_ = inserter_.target_count(inserter_.mean_body_mass_kg(sim_));
    phase_change(DischargePhase::fill);
  }
  if (phase_ == DischargePhase::fill) {
    while (!inserter_.done()) {
      inserter_.insert_due(sim_);
      snapshot_due(DischargePhase::fill);
      sim_.step();
      if (obs.after_step) obs.after_step(sim_, DischargePhase::fill);
      if (sim_.steps_done() % remove_every == 0) remove_departed();
      maybe_progress(obs, DischargePhase::fill,
                     static_cast<double>(inserter_.inserted()) / static_cast<double>(target_count_));
      if (stop_requested(DischargePhase::fill)) return result;
    }
    result.bodies_inserted = inserter_.inserted();
    result.fill_end_s = sim_.time_s();
    phase_change(DischargePhase::settle);
    settle_start_s_ = sim_.time_s();
    phase_ = DischargePhase::settle;
  }

  // ---- settle ----
  if (phase_ == DischargePhase::settle) {
    while (true) {
      sim_.step();
      if (obs.after_step) obs.after_step(sim_, DischargePhase::settle);
      snapshot_due(DischargePhase::settle);
      if (sim_.steps_done() % remove_every == 0) remove_departed();
      if (sim_.steps_done() % check_every == 0) {
        const double mean_ke =
            sim_.kinetic_energy_J() / static_cast<double>(std::max<std::size_t>(1, sim_.num_bodies()));
        if (mean_ke < settings_.settle_kinetic_energy_J && sim_.time_s() - settle_start_s_ > 0.05) {
          result.settled = true;
          break;
        }
        if (sim_.time_s() - settle_start_s_ >= settings_.max_settle_time_s) break;
      }
      maybe_progress(obs, DischargePhase::settle, 0.0);
      if (stop_requested(DischargePhase::settle)) return result;
    }
    result.settle_end_s = sim_.time_s();
    phase_change(DischargePhase::rest);
    rest_end_s_ = sim_.time_s() + settings_.rest_time_s;
    phase_ = DischargePhase::rest;
  }

  // ---- rest ----
  if (phase_ == DischargePhase::rest) {
    while (sim_.time_s() + 0.5 * dt < rest_end_s_) {
      sim_.step();
      if (obs.after_step) obs.after_step(sim_, DischargePhase::rest);
      snapshot_due(DischargePhase::rest);
      maybe_progress(obs, DischargePhase::rest,
                     1.0 - (rest_end_s_ - sim_.time_s()) / std::max(settings_.rest_time_s, dt));
      if (stop_requested(DischargePhase::rest)) return result;
    }
    result.charge_kg = 0.0;
    result.charged_count = 0;
    for (std::size_t b = 0; b < sim_.num_bodies(); ++b) {
      if (sim_.body_position(b).z() >= 0.0) {
        result.charge_kg += sim_.body_mass(b);
        ++result.charged_count;
      }
    }
    if (obs.snapshot) obs.snapshot(sim_, DischargePhase::rest);

    // ---- open ----
    phase_change(DischargePhase::discharge);
    removed_mass_kg_ = 0.0;
    removed_count_ = 0;
    // Bodies already below the orifice plane before opening (none in a closed silo) do not count.
    baseline_kg_ = discharged_mass_kg();
    baseline_count_ = 0;
    for (std::size_t b = 0; b < sim_.num_bodies(); ++b)
      if (sim_.body_position(b).z() < 0.0) ++baseline_count_;
    result.open_time_s = sim_.time_s();
    open_gate();
    gate_travel_m_ = 0.0;
    next_sample_s_ = 0.0;
    last_change_time_s_ = 0.0;
    last_mass_kg_ = 0.0;
    phase_ = DischargePhase::discharge;
  }

  // ---- discharge ----
  if (phase_ == DischargePhase::discharge) {
    const double charge = result.charge_kg;
    while (true) {
      sim_.step();
      if (obs.after_step) obs.after_step(sim_, DischargePhase::discharge);
      const double t = sim_.time_s() - result.open_time_s;
      if (gate_wall_ >= 0 && sim_.wall(gate_wall_).enabled() && settings_.gate == GateOpening::slide) {
        gate_travel_m_ += settings_.gate_speed_m_s * dt;
        if (gate_travel_m_ >= settings_.gate_travel_m) {
          sim_.wall(gate_wall_).set_velocity(Vec3::Zero());
          sim_.wall(gate_wall_).set_enabled(false);
        }
      }
      snapshot_due(DischargePhase::discharge);
      if (sim_.steps_done() % remove_every == 0) remove_departed();
      if (t + 0.5 * dt >= next_sample_s_) {
        const double m = discharged_mass_kg() - baseline_kg_;
        const LoadCellSample sample{t, m};
        result.load_cell.push_back(sample);
        if (obs.load_cell) obs.load_cell(sample);
        next_sample_s_ += settings_.load_cell_interval_s;
        if (m > last_mass_kg_ + 1e-12) {
          last_mass_kg_ = m;
          last_change_time_s_ = t;
        }
        const double remaining = charge - m;
        if (remaining <= settings_.empty_fraction * charge + 1e-9 * charge) {
          result.emptied = true;
          break;
        }
        if (t - last_change_time_s_ >= settings_.jam_time_s) {
          // Flow has stopped. One bean resting in a crease of the hopper's facets is not an arch.
          if (remaining > settings_.jam_residue_fraction * charge) {
            result.jammed = true;
          } else {
            result.stopped_with_residue = true;
          }
          break;
        }
        if (t >= settings_.max_discharge_time_s) break;
      }
      maybe_progress(obs, DischargePhase::discharge,
                     discharge_fraction_done(last_mass_kg_, charge, t, settings_.max_discharge_time_s));
      if (stop_requested(DischargePhase::discharge)) return result;
    }
    phase_ = DischargePhase::done;
  }

  // ---- the account ----
  result.end_time_s = sim_.time_s();
  result.discharged_kg = last_mass_kg_;
  result.discharge_time_s = result.emptied || result.jammed || result.stopped_with_residue
                                ? last_change_time_s_
                                : sim_.time_s() - result.open_time_s;
  result.flow_rate_kg_s = steady_flow_rate(result.load_cell, last_mass_kg_);
  // Bean for bean: what left counts once, whether it was removed below the rig or lies below the
  // orifice plane; what is left lies above it.
  result.discharged_count = removed_count_ - std::min(removed_count_, baseline_count_);
  result.remaining_count = 0;
  result.remaining_kg = 0.0;
  std::uint64_t uncounted = baseline_count_ - std::min(removed_count_, baseline_count_);
  for (std::size_t b = 0; b < sim_.num_bodies(); ++b) {
    if (sim_.body_position(b).z() < 0.0) {
      if (uncounted > 0)
        --uncounted;  // below the plane before the gate opened
      else
        ++result.discharged_count;
    } else {
      ++result.remaining_count;
      result.remaining_kg += sim_.body_mass(b);
    }
  }
  phase_change(DischargePhase::done);
  if (obs.snapshot) obs.snapshot(sim_, DischargePhase::done);
  return result;
}

template <typename Self, typename Io>
void SiloDischarge::transfer_state(Self& self, Io& io) {
  constexpr bool saving = std::is_same_v<Io, CheckpointWriter>;
  io.section("silo procedure");
  io.value(self.phase_);
  if constexpr (!saving) {
    const DischargePhase p = self.phase_;
    io.expect(p == DischargePhase::fill || p == DischargePhase::settle || p == DischargePhase::rest ||
                  p == DischargePhase::discharge,
              "the procedure's phase is not one a run can be resumed in");
  }
  io.value(self.started_);
  io.value(self.next_snapshot_s_);
  if constexpr (saving)
    self.inserter_.save_state(io);
  else
    self.inserter_.load_state(io);
  io.value(self.target_count_);
  io.value(self.settle_start_s_);
  io.value(self.rest_end_s_);
  io.value(self.removed_mass_kg_);
  io.value(self.removed_count_);
  io.value(self.baseline_kg_);
  io.value(self.baseline_count_);
  io.value(self.gate_travel_m_);
  io.value(self.next_sample_s_);
  io.value(self.last_change_time_s_);
  io.value(self.last_mass_kg_);
  io.section("silo procedure result");
  auto& r = self.result_;
  io.value(r.bodies_inserted);
  io.value(r.charge_kg);
  io.value(r.fill_end_s);
  io.value(r.settle_end_s);
  io.value(r.open_time_s);
  io.value(r.settled);
  io.value(r.charged_count);
  io.array(r.load_cell);
}

void SiloDischarge::save_state(CheckpointWriter& out) const { transfer_state(*this, out); }

void SiloDischarge::load_state(CheckpointReader& in) {
  result_ = SiloDischargeResult{};  // what the stream does not hold starts afresh
  transfer_state(*this, in);
}

}  // namespace silo::dem
