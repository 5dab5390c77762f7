// Forward models of what the rig's instruments add to the true signals: the load cell under the
// orifice, the membrane wall pressure sensors, and the few tracked beans behind the mass flow index.
// A diagnosis runs the simulated signal through them before comparing with a recording, so that a
// mismatch is blamed on an instrument before it is blamed on the physics. Each model is an add-on to
// the baseline: at its neutral parameters (zeros, gain 1) the reading is the true signal, exactly.
#pragma once

#include <vector>

namespace silo::diagnosis {

/// The weighing box under the orifice on its load cell. Neutral (reading = discharged mass):
/// drop_height_m = exit_velocity_m_s = time_constant_s = 0, gain = 1.
struct LoadCellModel {
  double drop_height_m = 0.0;      ///< h: fall from the orifice plane to the box's floor (or heap)
  double exit_velocity_m_s = 0.0;  ///< v0: the stream's downward speed through the orifice plane
  double time_constant_s = 0.0;    ///< tau: the cell's first-order lag (cell, box and amplifier)
  double gain = 1.0;               ///< calibration factor of the cell, reading / load
  double gravity_m_s2 = 9.81;      ///< g: both the stream's fall and the cell's force-to-mass factor
};

/// The load cell's reading, in kg, at the times of the record. `discharged_kg` is m(t_i), the mass
/// that has passed below the orifice plane by `time_s` t_i since the gate opened, taken piecewise
/// linear between the samples (zero before the first one); the flow rate W = dm/dt is its slope.
///
/// The stream falls for t_f = (sqrt(v0^2 + 2 g h) - v0) / g and lands at v_imp = sqrt(v0^2 + 2 g h);
/// the cell carries the mass already in the box and the stream's momentum flux:
///   r(t) = m(t - t_f) + W(t - t_f) v_imp / g,
/// then lags, tau dy/dt = r - y with y(t_0) = r(t_0), and reads gain * y. For a steady stream the
/// in-flight mass W t_f and the impact W v_imp / g differ by W v0 / g, so the reading settles at
///   gain * (m(t) + W (v0 / g - tau)),
/// the discharged mass itself when the stream leaves the orifice from rest and the cell is quick.
/// Throws std::invalid_argument, naming the entry, for unequal sizes, times that do not strictly
/// increase, non-finite values, or parameters that are negative or not finite (gain, g > 0).
std::vector<double> load_cell_reading_kg(const LoadCellModel& model, const std::vector<double>& time_s,
                                         const std::vector<double>& discharged_kg);

/// A membrane wall pressure sensor (FSR406-type force-sensing resistor behind a membrane). Neutral
/// (reading = wall pressure): gain = 1, offset_Pa = drift_Pa_per_s = hysteresis_Pa = 0.
struct PressureSensorModel {
  double gain = 1.0;            ///< calibration factor, reading / pressure
  double offset_Pa = 0.0;       ///< zero error at the first sample
  double drift_Pa_per_s = 0.0;  ///< creep of the zero with time since the first sample
  double hysteresis_Pa = 0.0;   ///< h: half-width of the play (backlash) between loading and unloading
};

/// The sensor's reading, in Pa, of the true wall pressure p_k at times t_k. The hysteresis is a play
/// operator of half-width h, y_0 = p_0, y_k = min(p_k + h, max(p_k - h, y_{k-1})): on loading the
/// reading trails h below the pressure, on unloading h above, and a turn of less than 2 h does not
/// move it. Then reading_k = gain * y_k + offset_Pa + drift_Pa_per_s * (t_k - t_0).
/// Throws std::invalid_argument, naming the entry, for unequal sizes, times that do not strictly
/// increase, non-finite values, a negative hysteresis, or a gain that is not positive.
std::vector<double> pressure_sensor_reading_Pa(const PressureSensorModel& model,
                                               const std::vector<double>& time_s,
                                               const std::vector<double>& pressure_Pa);

/// Standard deviation of the mass flow index MFI = v_w / v_c measured from the mean descent speeds
/// of n_w wall markers and n_c centre markers, whose own speeds spread with s_w and s_c (m/s): the
/// delta method for a ratio of two independent sample means,
///   sd = MFI sqrt((s_w / v_w)^2 / n_w + (s_c / v_c)^2 / n_c) = sqrt(s_w^2 / n_w + MFI^2 s_c^2 / n_c) / v_c,
/// evaluated in the second form, which holds for a wall layer at rest (v_w = 0) too: the DEM marker
/// layer's own formula (dem::MarkerLayer::Result::mfi_standard_error), so that the recorded and the
/// simulated index carry the same error. Zero spreads give zero. Throws std::invalid_argument for
/// n < 2 (a class of one bean has no spread to read), v_c <= 0, a negative spread, or a non-finite
/// value.
double mfi_sampling_sd(double v_wall_mean_m_s, double v_wall_sd_m_s, int n_wall, double v_center_mean_m_s,
                       double v_center_sd_m_s, int n_center);

}  // namespace silo::diagnosis
