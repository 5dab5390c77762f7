#include "silo/dem/insertion.hpp"

#include "silo/dem/checkpoint.hpp"
#include "silo/dem/random.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace silo::dem {

RainInserter::RainInserter(RainInsertionSettings settings, int shape)
    : RainInserter(settings, std::vector<int>{shape}) {}

RainInserter::RainInserter(RainInsertionSettings settings, std::vector<int> shapes)
    : settings_(settings), shapes_(std::move(shapes)) {
  if (shapes_.empty()) throw std::invalid_argument("insertion needs at least one shape");
  if (!(settings_.rate_per_s > 0.0)) throw std::invalid_argument("insertion rate must be positive");
  if (settings_.target_count == 0 && !(settings_.target_mass_kg > 0.0)) {
    throw std::invalid_argument("insertion needs a target count or a target mass");
  }
  if (!(settings_.region.radius_m >= 0.0) || !(settings_.region.z_max_m >= settings_.region.z_min_m)) {
    throw std::invalid_argument("insertion region is empty");
  }
}

std::uint64_t RainInserter::target_count(double body_mass_kg) const {
  if (settings_.target_count > 0) return settings_.target_count;
  return static_cast<std::uint64_t>(std::ceil(settings_.target_mass_kg / body_mass_kg - 1e-9));
}

double RainInserter::mean_body_mass_kg(const Simulation& sim) const {
  double sum = 0.0;
  for (const int k : shapes_) sum += sim.shape(k).mass_kg;
  return sum / double(shapes_.size());
}

bool RainInserter::done() const {
  if (body_mass_kg_ <= 0.0) return false;
  return inserted_ >= target_count(body_mass_kg_);
}

std::size_t RainInserter::insert_due(Simulation& sim) {
  body_mass_kg_ = mean_body_mass_kg(sim);
  if (start_time_s_ < 0.0) start_time_s_ = sim.time_s();
  const std::uint64_t target = target_count(body_mass_kg_);
  const auto due = std::min<std::uint64_t>(
      target,
      static_cast<std::uint64_t>(std::floor((sim.time_s() - start_time_s_) * settings_.rate_per_s)) + 1);

  std::size_t added = 0;
  const InsertionRegion& region = settings_.region;
  while (inserted_ < due) {
    // The body's class, from a stream of its own (one shape: no draw at all).
    int shape_index = shapes_.front();
    if (shapes_.size() > 1) {
      RandomStream draw(settings_.seed ^ 0x51ce5c1a55e5ull, splitmix64(sim.next_body_id()));
      const auto k = std::min(shapes_.size() - 1, std::size_t(draw.uniform() * double(shapes_.size())));
      shape_index = shapes_[k];
    }
    const BodyShape& shape = sim.shape(shape_index);
    bool placed = false;
    for (int attempt = 0; attempt < settings_.attempts_per_body && !placed; ++attempt) {
      // The body's own stream: keyed by the global id it will carry (and the attempt), not by a
      // thread or a rank, so that a decomposed run draws the same numbers for the same body.
      // A body that found no room in one step goes on with fresh draws in the next.
      RandomStream random(settings_.seed, splitmix64(sim.next_body_id()) ^ attempts_for_body_++);
      ++attempt_;
      // Uniform in the disc (radius ~ sqrt(u)) and in height.
      const double rho = region.radius_m * std::sqrt(random.uniform());
      const double phi = 2.0 * pi * random.uniform();
      const Vec3 centre(region.centre_x_m + rho * std::cos(phi), region.centre_y_m + rho * std::sin(phi),
                        random.uniform(region.z_min_m, region.z_max_m));
      Quat q = Quat::Identity();
      if (settings_.random_orientation) {
        // Uniform random rotation (Shoemake 1992).
        const double u1 = random.uniform(), u2 = random.uniform(), u3 = random.uniform();
        q = Quat(std::sqrt(u1) * std::cos(2 * pi * u3), std::sqrt(1 - u1) * std::sin(2 * pi * u2),
                 std::sqrt(1 - u1) * std::cos(2 * pi * u2), std::sqrt(u1) * std::sin(2 * pi * u3));
      }
      bool free = true;
      for (const auto& s : shape.spheres) {
        if (!sim.is_free(centre + q * s.centre_m, s.radius_m)) {
          free = false;
          break;
        }
      }
      if (!free) continue;
      sim.add_body(shape_index, centre, q, settings_.initial_velocity_m_s);
      attempts_for_body_ = 0;
      placed = true;
    }
    if (!placed) break;  // the region is crowded: try again next step, once the bodies have fallen
    ++inserted_;
    ++added;
    inserted_mass_kg_ += shape.mass_kg;
  }
  return added;
}

void RainInserter::save_state(CheckpointWriter& out) const {
  out.section("rain insertion");
  out.value(static_cast<std::uint64_t>(shapes_.size()));
  for (const int k : shapes_) out.value(k);
  out.value(start_time_s_);
  out.value(inserted_);
  out.value(inserted_mass_kg_);
  out.value(body_mass_kg_);
  out.value(attempt_);
  out.value(attempts_for_body_);
}

void RainInserter::load_state(CheckpointReader& in) {
  in.section("rain insertion");
  in.expect(in.value<std::uint64_t>() == shapes_.size(),
            "the checkpoint inserts another number of bean sizes");
  for (const int k : shapes_)
    in.expect(in.value<int>() == k, "the checkpoint inserts another particle shape");
  in.value(start_time_s_);
  in.value(inserted_);
  in.value(inserted_mass_kg_);
  in.value(body_mass_kg_);
  in.value(attempt_);
  in.value(attempts_for_body_);
}

}  // namespace silo::dem
