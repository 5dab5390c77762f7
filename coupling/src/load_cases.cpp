#include "silo/coupling/load_cases.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace silo::coupling {

namespace {

std::string seconds(double t) {
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(3);
  s << t << " s";
  return s.str();
}

DemLoadCase mean_over(const WallLoadHistory& history, const std::string& name, std::size_t first,
                      std::size_t last, const std::string& description) {
  DemLoadCase c;
  c.name = name;
  c.description = description;
  c.start_s = history.windows()[first].start_s;
  c.end_s = history.windows()[last - 1].end_s;
  c.windows = last - first;
  c.element_force_N = history.summed_impulse_N_s(first, last);
  const double duration = c.end_s - c.start_s;
  for (auto& f : c.element_force_N) f /= duration;
  return c;
}

}  // namespace

DemLoadCase mean_load_case(const WallLoadHistory& history, const std::string& name, double t0_s, double t1_s,
                           const std::string& description) {
  const auto [first, last] = history.windows_within(t0_s, t1_s);
  if (first >= last) {
    std::ostringstream s;
    s << "no wall-load window lies within " << seconds(t0_s) << " to " << seconds(t1_s) << " for the '"
      << name << "' load case (the Output/Wall load window is longer than that span?)";
    throw DemOutputError("wall_loads.csv", 0, s.str());
  }
  return mean_over(history, name, first, last, description);
}

DemLoadCase centred_load_case(const WallLoadHistory& history, const std::string& name, double t0_s,
                              double t1_s, const std::string& description) {
  const auto [first, last] = history.windows_centred_in(t0_s, t1_s);
  if (first >= last) {
    std::ostringstream s;
    s << "no wall-load window has its middle within " << seconds(t0_s) << " to " << seconds(t1_s)
      << " for the '" << name << "' load case";
    throw DemOutputError("wall_loads.csv", 0, s.str());
  }
  DemLoadCase c = mean_over(history, name, first, last, description);
  c.description += " (the wall-load windows centred in " + seconds(t0_s) + " to " + seconds(t1_s) + ": " +
                   seconds(c.start_s) + " to " + seconds(c.end_s) + ")";
  return c;
}

DemLoadCase fill_load_case(const WallLoadHistory& history, const DemRunRecord& run) {
  const std::string what = "the mean over the rest (the whole charge in, static, before the gate opens)";
  const auto [first, last] = history.windows_within(run.settle_end_s, run.open_time_s);
  if (first < last) return mean_over(history, "fill", first, last, what);
  // Windows that straddle the rest: those overlapping it that end by the opening (the bed settled
  // before the rest began: its kinetic energy was below the settle threshold).
  std::size_t a = history.windows().size(), b = 0;
  for (std::size_t w = 0; w < history.windows().size(); ++w) {
    const ImpulseWindow& win = history.windows()[w];
    if (win.end_s > run.settle_end_s && win.end_s <= run.open_time_s + 5e-7) {
      a = std::min(a, w);
      b = w + 1;
    }
  }
  if (a >= b) {
    std::ostringstream s;
    s << "no wall-load window ends within the rest (" << seconds(run.settle_end_s) << " to "
      << seconds(run.open_time_s) << "): the fill load case needs one";
    throw DemOutputError(run.directory / "wall_loads.csv", 0, s.str());
  }
  DemLoadCase c = mean_over(history, "fill", a, b, what);
  c.description += "; the run's windows straddle the rest, so the windows ending within it are used (" +
                   seconds(c.start_s) + " to " + seconds(c.end_s) + ", the settled bed)";
  return c;
}

DemLoadCase envelope_load_case(const WallLoadHistory& history, const std::vector<int>& cell_of_element,
                               unsigned int n_cells, double t0_s, double t1_s, double span_s) {
  if (!(span_s > 0.0)) throw std::invalid_argument("envelope_load_case: the span must be positive");
  if (cell_of_element.size() != history.elements().size())
    throw std::invalid_argument("envelope_load_case: one cell per element is needed");
  const auto [first, last] = history.windows_within(t0_s, t1_s);
  if (first >= last) {
    std::ostringstream s;
    s << "no wall-load window lies within the discharge (" << seconds(t0_s) << " to " << seconds(t1_s) << ")";
    throw DemOutputError("wall_loads.csv", 0, s.str());
  }
  const auto& windows = history.windows();
  const auto& elements = history.elements();
  const std::size_t n_windows = last - first;

  // The spans: each window's start with the fewest following windows that reach the span's length.
  struct Span {
    std::size_t first, last;
  };
  std::vector<Span> spans;
  for (std::size_t i = first; i < last; ++i) {
    std::size_t j = i;
    while (j < last && windows[j].end_s - windows[i].start_s < span_s - 1e-9) ++j;
    if (j >= last) break;
    spans.push_back({i, j + 1});
  }
  const bool whole = spans.empty();
  if (whole) spans.push_back({first, last});

  // Normal force impulse of each cell in each window, then prefix sums along the windows.
  std::vector<double> normal(static_cast<std::size_t>(n_cells) * (n_windows + 1), 0.0);
  const auto at = [&](unsigned int cell, std::size_t w) -> double& {
    return normal[cell * (n_windows + 1) + w];
  };
  for (std::size_t w = first; w < last; ++w)
    for (std::size_t r = windows[w].first; r < windows[w].last; ++r) {
      const std::uint32_t e = history.row_element(r);
      const int cell = cell_of_element[e];
      if (cell < 0) continue;
      at(static_cast<unsigned int>(cell), w - first + 1) +=
          -(history.row_impulse_N_s(r) * elements[e].normal);
    }
  for (unsigned int c = 0; c < n_cells; ++c)
    for (std::size_t w = 1; w <= n_windows; ++w) at(c, w) += at(c, w - 1);

  // Each cell's span with the largest mean normal force.
  std::vector<std::size_t> best(n_cells, 0);
  DemLoadCase result;
  result.cell_span_start_s.assign(n_cells, std::numeric_limits<double>::quiet_NaN());
  for (unsigned int c = 0; c < n_cells; ++c) {
    double best_force = -std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < spans.size(); ++s) {
      const double duration = windows[spans[s].last - 1].end_s - windows[spans[s].first].start_s;
      const double force = (at(c, spans[s].last - first) - at(c, spans[s].first - first)) / duration;
      if (force > best_force) {
        best_force = force;
        best[c] = s;
      }
    }
    if (at(c, n_windows) != 0.0) result.cell_span_start_s[c] = windows[spans[best[c]].first].start_s;
  }

  // Every element's mean force over its cell's span (elements off the shell: the whole discharge).
  result.name = "discharge-peak";
  result.start_s = windows[first].start_s;
  result.end_s = windows[last - 1].end_s;
  result.element_force_N.assign(elements.size(), dealii::Tensor<1, 3>());
  std::vector<char> used(spans.size(), 0);
  for (unsigned int c = 0; c < n_cells; ++c) used[best[c]] = 1;
  std::vector<std::vector<std::size_t>> span_elements(spans.size());
  std::vector<std::size_t> off_shell;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (cell_of_element[e] < 0)
      off_shell.push_back(e);
    else
      span_elements[best[static_cast<std::size_t>(cell_of_element[e])]].push_back(e);
  }
  for (std::size_t s = 0; s < spans.size(); ++s) {
    if (!used[s] || span_elements[s].empty()) continue;
    const std::vector<dealii::Tensor<1, 3>> impulse =
        history.summed_impulse_N_s(spans[s].first, spans[s].last);
    const double duration = windows[spans[s].last - 1].end_s - windows[spans[s].first].start_s;
    for (std::size_t e : span_elements[s]) result.element_force_N[e] = impulse[e] / duration;
    result.windows += spans[s].last - spans[s].first;
  }
  {
    const std::vector<dealii::Tensor<1, 3>> impulse = history.summed_impulse_N_s(first, last);
    const double duration = result.end_s - result.start_s;
    for (std::size_t e : off_shell) result.element_force_N[e] = impulse[e] / duration;
  }
  std::ostringstream d;
  d << "the envelope: for each patch of the wall, the "
    << (whole ? "whole discharge (shorter than one span of " : "span of ") << span_s << " s"
    << (whole ? ")" : "") << " with the largest mean normal force on it, among " << spans.size()
    << " spans of consecutive wall-load windows from " << seconds(result.start_s) << " to "
    << seconds(result.end_s) << "; not an equilibrium state";
  result.description = d.str();
  return result;
}

std::vector<int> wall_patches(const std::vector<WallElement>& elements,
                              const geometry::SiloGeometry& geometry, double side_m,
                              unsigned int& n_patches) {
  if (!(side_m > 0.0)) throw std::invalid_argument("wall_patches: the patch side must be positive");
  const double top =
      geometry::meridional_position_m(geometry, geometry::WallRegion::barrel, geometry.top_z_m());
  const unsigned int bands = std::max(1u, static_cast<unsigned int>(std::ceil(top / side_m - 1e-9)));
  const double band = top / bands;
  // Sectors per band from the radius at the band's middle.
  std::vector<unsigned int> first(bands + 1, 0), sectors(bands, 1);
  for (unsigned int k = 0; k < bands; ++k) {
    const double s_mid = (k + 0.5) * band;
    const double s_h =
        geometry::meridional_position_m(geometry, geometry::WallRegion::hopper, geometry.transition_z_m());
    const double z = s_mid <= s_h ? s_mid * std::sin(geometry.hopper_angle_to_horizontal_rad())
                                  : geometry.transition_z_m() + (s_mid - s_h);
    sectors[k] = std::max(
        1u, static_cast<unsigned int>(std::lround(2.0 * M_PI * geometry.inner_radius_at(z) / side_m)));
    first[k + 1] = first[k] + sectors[k];
  }
  n_patches = first[bands];
  std::vector<int> patch(elements.size(), -1);
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (elements[e].region != 0 && elements[e].region != 1) continue;
    const dealii::Point<3>& c = elements[e].centroid_m;
    const geometry::WallLocation at = geometry::locate_on_wall(geometry, Eigen::Vector3d(c[0], c[1], c[2]));
    const double s = geometry::meridional_position_m(geometry, at.region, at.z_m);
    const unsigned int k = std::min(bands - 1, static_cast<unsigned int>(std::max(0.0, s) / band));
    const unsigned int j =
        std::min(sectors[k] - 1, static_cast<unsigned int>(at.theta_deg / 360.0 * sectors[k]));
    patch[e] = static_cast<int>(first[k] + j);
  }
  return patch;
}

DerivedSolid derive_solid(const NumericTable& rest_profile, const DemRunRecord& run,
                          const geometry::SiloGeometry& geometry, const fem::loads::BulkSolid& fallback,
                          double gravity_m_s2) {
  DerivedSolid d;
  d.solid = fallback;
  const double surface = run.bed_surface_z_m;
  const double z_t = geometry.transition_z_m();
  const double R = geometry.barrel_radius_m();
  const double volume = geometry.inner_volume_below(surface);
  if (!(volume > 0.0))
    throw DemOutputError(run.directory / "summary.json", 0, "the bed surface is below the orifice");
  const double gamma = run.bed_weight_N / volume;
  d.solid.unit_weight_N_m3 = gamma;
  {
    std::ostringstream s;
    s.precision(4);
    s << "DEM: bed weight " << run.bed_weight_N << " N over the volume below the bed surface (z = " << surface
      << " m), " << geometry.inner_volume_below(surface) * 1e3 << " L (bulk density " << gamma / gravity_m_s2
      << " kg/m3)";
    d.unit_weight_source = s.str();
  }
  d.barrel_bed_depth_m = std::max(0.0, surface - z_t);

  const auto& z_lo = rest_profile["z_bottom_m"];
  const auto& z_hi = rest_profile["z_top_m"];
  const auto& region = rest_profile["region_1"];
  const auto& band_area = rest_profile["area_m2"];
  const auto& p_n = rest_profile["normal_Pa"];
  const auto& tau = rest_profile["shear_down_Pa"];
  struct Band {
    double depth, p_h, tau;
  };
  std::vector<Band> barrel;
  double hopper_shear = 0.0, hopper_normal = 0.0;
  for (std::size_t r = 0; r < rest_profile.rows(); ++r) {
    if (region[r] == 1.0) {
      hopper_shear += tau[r] * band_area[r];
      hopper_normal += p_n[r] * band_area[r];
      continue;
    }
    if (z_hi[r] > surface) continue;
    const double depth = surface - 0.5 * (z_lo[r] + z_hi[r]);
    if (depth > 0.03 && depth < surface - z_t - 0.02) barrel.push_back({depth, p_n[r], tau[r]});
  }
  if (hopper_normal > 0.0 && hopper_shear > 0.0) {
    d.solid.wall_friction_hopper_mu = hopper_shear / hopper_normal;
    d.wall_friction_source =
        "DEM: the friction the settled bed mobilises, sum of shear / sum of pressure (hopper: all bands";
  } else {
    d.wall_friction_source = "hopper: the deck's Silo loads/Wall friction hopper (no loaded hopper band";
  }
  d.bands_used = static_cast<unsigned int>(barrel.size());
  double sum_tau = 0.0, sum_p = 0.0;
  for (const Band& b : barrel) {
    sum_tau += b.tau;
    sum_p += b.p_h;
  }
  if (barrel.size() >= 4 && sum_tau > 0.0 && sum_p > 0.0) {
    const double mu = sum_tau / sum_p;
    d.solid.wall_friction_barrel_mu = mu;
    d.wall_friction_source += "; barrel: the " + std::to_string(barrel.size()) +
                              " bands deeper than 3 cm below the surface and 2 cm above the transition)";
    const double p_inf = gamma * R / (2.0 * mu);
    double best_sse = std::numeric_limits<double>::infinity(), best_K = fallback.lateral_pressure_ratio_K;
    for (int i = 100; i < 3000; ++i) {
      const double K = i / 1000.0;
      const double z0 = R / (2.0 * K * mu);
      double sse = 0.0;
      for (const Band& b : barrel) {
        const double e = b.p_h - p_inf * (1.0 - std::exp(-b.depth / z0));
        sse += e * e;
      }
      if (sse < best_sse) {
        best_sse = sse;
        best_K = K;
      }
    }
    d.solid.lateral_pressure_ratio_K = std::min(best_K, 1.5);
    d.lateral_ratio_source = "DEM: Janssen's form fitted to the settled bed's barrel pressures (" +
                             std::to_string(barrel.size()) + " bands)";
  } else {
    d.wall_friction_source +=
        "; barrel: the deck's Silo loads/Wall friction barrel, the bed too shallow in the "
        "barrel for a fit)";
    d.lateral_ratio_source =
        "the deck's Silo loads/Lateral pressure ratio K (the bed too shallow in the barrel for a Janssen "
        "fit: " +
        std::to_string(barrel.size()) + " bands)";
  }
  d.internal_friction_source =
      "the deck's Silo loads/Internal friction angle (a DEM run does not measure it)";
  return d;
}

}  // namespace silo::coupling
