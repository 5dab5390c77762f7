// Rain insertion: bodies appear at random, non-overlapping places in a region above the bed, at a
// controlled rate, until a target count or mass. Positions and orientations come from each body's
// own counter-based stream, keyed by the seed, the body's global id and the placement attempt, so a
// fill is reproducible from the seed alone.
#pragma once

#include "silo/dem/simulation.hpp"

#include <cstdint>
#include <vector>

namespace silo::dem {

/// A vertical cylindrical slab on the z axis of (x, y) = centre.
struct InsertionRegion {
  double centre_x_m = 0.0, centre_y_m = 0.0;
  double radius_m = 0.05;  ///< body centres lie within this radius
  double z_min_m = 0.0, z_max_m = 0.1;
};

struct RainInsertionSettings {
  InsertionRegion region;
  double rate_per_s = 1000.0;      ///< bodies per second of simulated time
  std::uint64_t target_count = 0;  ///< stop after this many bodies (0: use the mass)
  double target_mass_kg = 0.0;     ///< stop once this mass has been inserted
  Vec3 initial_velocity_m_s = Vec3(0.0, 0.0, -1.0);
  int attempts_per_body = 40;  ///< placement attempts per body and step before waiting
  std::uint64_t seed = 1;
  bool random_orientation = true;
};

class RainInserter {
public:
  RainInserter(RainInsertionSettings settings, int shape);
  /// Several shapes (a size distribution's classes), each body one of them with equal probability,
  /// drawn from its own stream keyed by the seed and its id (not by the placement attempt, so a body
  /// keeps its class while it waits for room). One shape draws nothing: the fill is the same as
  /// with the single-shape constructor.
  RainInserter(RainInsertionSettings settings, std::vector<int> shapes);

  /// Inserts the bodies that are due at the simulation's current time; returns how many.
  std::size_t insert_due(Simulation& sim);
  bool done() const;
  std::uint64_t inserted() const { return inserted_; }
  double inserted_mass_kg() const { return inserted_mass_kg_; }
  /// Placement attempts so far: inserted() / attempts() tells how crowded the region was.
  std::uint64_t attempts() const { return attempt_; }
  /// The count the target amounts to for bodies of mass `body_mass_kg`.
  std::uint64_t target_count(double body_mass_kg) const;
  /// The mean mass of a body over the shapes (the classes are equally likely).
  double mean_body_mass_kg(const Simulation& sim) const;
  const std::vector<int>& shapes() const { return shapes_; }

  /// The counters (checkpoint.hpp); the settings are the set-up.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

private:
  RainInsertionSettings settings_;
  std::vector<int> shapes_;
  double start_time_s_ = -1.0;
  std::uint64_t inserted_ = 0;
  double inserted_mass_kg_ = 0.0;
  double body_mass_kg_ = 0.0;
  std::uint64_t attempt_ = 0;            ///< placement attempts so far
  std::uint64_t attempts_for_body_ = 0;  ///< attempts for the body being placed
};

}  // namespace silo::dem
