// The rig's instruments on a DEM system: wall pressure gauges over patches of wall triangles, the
// wall pressure profile over bands of height, the bed's free surface, and the marker layer whose
// descent gives the mass flow index. Generic: which triangles form a sensor patch, where the bands
// and the marker layer lie, the caller decides from the silo geometry.
#pragma once

#include "silo/dem/simulation.hpp"

#include <cstddef>
#include <limits>
#include <string>
#include <vector>

namespace silo::dem {

/// A pressure sensor glued to a patch of one mesh wall's triangles. It reads the wall impulses
/// (WallImpulse, exact: the time integral of every contact force on the triangles), so an interval's
/// reading is the mean load over that interval, however short the contacts within it.
class WallPatchGauge {
public:
  /// Throws std::invalid_argument for an empty patch or a triangle index out of range.
  WallPatchGauge(std::string name, const Simulation& sim, int wall, std::vector<std::size_t> triangles);

  struct Reading {
    double normal_Pa = 0.0;  ///< mean normal traction the particles exert, outwards positive
    double shear_Pa = 0.0;   ///< magnitude of the mean tangential (friction) traction
    double interval_s = 0.0;
  };

  /// Starts an averaging interval at the simulation's current impulse sums.
  void start(const Simulation& sim);
  /// The mean traction since start() (or the last read), and starts the next interval.
  Reading read(const Simulation& sim);

  const std::string& name() const { return name_; }
  double area_m2() const { return area_m2_; }
  const std::vector<std::size_t>& triangles() const { return triangles_; }
  int wall() const { return wall_; }

  /// The start of the current interval (checkpoint.hpp); the patch is the set-up.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

private:
  Vec3 summed_impulse(const Simulation& sim, std::vector<Vec3>* per_triangle) const;

  std::string name_;
  int wall_;
  std::vector<std::size_t> triangles_;
  double area_m2_ = 0.0;
  std::vector<Vec3> last_impulse_;  ///< per triangle, at the start of the interval
  double last_time_s_ = 0.0;
};

/// The wall pressure profile of one mesh wall: the mean normal traction and the mean wall friction
/// along the meridian (downwards positive) over bands of height, averaged over an interval of
/// simulated time. Like the gauge, it reads the exact wall impulses. A triangle belongs to the band
/// that holds its centroid; triangles outside every band are left out.
class WallBandProfile {
public:
  /// `band_edges_m`: increasing heights z_0 < z_1 < ... < z_n of n bands. Throws
  /// std::invalid_argument for fewer than two edges or edges that do not increase.
  WallBandProfile(const Simulation& sim, int wall, std::vector<double> band_edges_m);

  struct Band {
    double z_bottom_m = 0.0, z_top_m = 0.0;
    double area_m2 = 0.0;        ///< wall area of the band's triangles
    double normal_Pa = 0.0;      ///< mean normal traction, outwards positive (the wall pressure)
    double shear_down_Pa = 0.0;  ///< mean friction traction along the wall's downward meridian
    double force_z_N = 0.0;      ///< mean vertical force on the band's triangles (up positive)
  };

  /// Starts the averaging interval at the simulation's current impulse sums.
  void start(const Simulation& sim);
  /// The bands' mean loads since start(); an empty interval gives zero loads.
  std::vector<Band> read(const Simulation& sim) const;

  /// The start of the interval (checkpoint.hpp); the bands are the set-up.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

private:
  int wall_;
  std::vector<double> edges_;
  std::vector<int> band_of_triangle_;  ///< -1: in no band
  std::vector<Vec3> start_impulse_;    ///< per triangle
  double start_time_s_ = 0.0;
};

/// Height of a bed's free surface: the mean, over the cells of a square grid of side `cell_m` over
/// the cross-section, of the highest point (centre + bounding radius) of the bodies in the cell.
/// Bodies below `z_min_m` are ignored (those that left the silo). Zero with no body.
double bed_surface_height_m(const Simulation& sim, double cell_m, double z_min_m = 0.0);

/// The marker layer: the bodies whose centre lies within a band of heights when it is tagged, split
/// by where they are in the cross-section: within one diameter of the wall, and within one diameter
/// of the axis. Their mean descent, over the window from tagging until the first marker reaches the
/// end height (the transition: below it the hopper bends the paths), gives v_wall and v_center, and
/// the mass flow index MFI = v_wall / v_center (1: plug flow; near 0: funnel flow).
class MarkerLayer {
public:
  struct Settings {
    double z_min_m = 0.0, z_max_m = 0.0;  ///< the band of centre heights tagged
    double wall_radius_m = 0.0;           ///< inner radius of the barrel at the band
    double diameter_m = 0.0;              ///< one bean diameter: the width of the two classes
    double end_z_m = 0.0;                 ///< the window ends when a marker's centre falls below this
  };
  struct Result {
    double v_wall_m_s = 0.0, v_center_m_s = 0.0;
    /// Sample standard deviation of the markers' own mean velocities in each class, in m/s (NaN
    /// below two markers): how much the few beans of a class disagree.
    double v_wall_sd_m_s = std::numeric_limits<double>::quiet_NaN();
    double v_center_sd_m_s = std::numeric_limits<double>::quiet_NaN();
    std::size_t n_wall = 0, n_center = 0;  ///< markers behind each velocity (at the end of the window)
    std::size_t n_tagged = 0;
    double window_s = 0.0;
    bool window_closed = false;  ///< a marker reached end_z (false: the run ended first)
    /// v_wall / v_center; 0 when v_center is not positive.
    double mfi() const { return v_center_m_s > 0.0 ? v_wall_m_s / v_center_m_s : 0.0; }
    /// Standard error of mfi() from the finite number of markers: the two class means' standard
    /// errors, sd / sqrt(n), carried through the ratio v_w / v_c to first order,
    /// se = sqrt(sd_w^2 / n_w + MFI^2 sd_c^2 / n_c) / v_c (defined for a wall class at rest too).
    /// NaN where a class has fewer than two markers (no spread to read) or v_c is not positive.
    double mfi_standard_error() const;
  };

  /// Tags the markers now. Throws std::invalid_argument for an empty band or a non-positive size.
  MarkerLayer(const Simulation& sim, const Settings& settings);

  /// Follows the markers (call every few milliseconds of simulated time); does nothing once the
  /// window has closed.
  void update(const Simulation& sim);

  const Result& result() const { return result_; }

  /// The tagged markers and the window so far (checkpoint.hpp).
  void save_state(CheckpointWriter& out) const;
  /// A marker layer as save_state wrote it.
  static MarkerLayer load(CheckpointReader& in);

private:
  MarkerLayer() = default;
  struct Marker {
    GlobalId id;
    double z0;
    bool at_wall;
  };
  Settings settings_;
  std::vector<Marker> markers_;
  double t0_ = 0.0;
  Result result_;
};

}  // namespace silo::dem
