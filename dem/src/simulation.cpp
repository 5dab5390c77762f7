// Set-up, bodies, the step sequence and the diagnostics of the DEM system.
#include "silo/dem/simulation.hpp"

#include "silo/dem/time_step.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace silo::dem {

Simulation::Simulation(SimulationSettings settings) : settings_(std::move(settings)) {
  if (!(settings_.time_step_s > 0.0)) throw std::invalid_argument("time step must be positive");
  if (!(settings_.skin_m >= 0.0)) throw std::invalid_argument("skin must not be negative");
  for (int d = 0; d < 3; ++d) {
    if (!(settings_.domain_max_m[d] > settings_.domain_min_m[d])) {
      throw std::invalid_argument("domain box must have a positive extent");
    }
  }
}

int Simulation::add_material(const MaterialProperties& material) {
  if (!(material.density_kg_m3 > 0.0) || !(material.youngs_modulus_Pa > 0.0) ||
      !(material.poisson_ratio > -1.0 && material.poisson_ratio < 0.5)) {
    throw std::invalid_argument("material '" + material.name + "': impossible elastic properties");
  }
  const std::size_t old_n = materials_.size();
  materials_.push_back(material);
  const std::size_t n = materials_.size();
  std::vector<InteractionProperties> table(n * n);
  std::vector<char> set(n * n, 0);
  for (std::size_t a = 0; a < old_n; ++a) {
    for (std::size_t b = 0; b < old_n; ++b) {
      table[a * n + b] = interactions_[a * old_n + b];
      set[a * n + b] = interaction_set_[a * old_n + b];
    }
  }
  interactions_ = std::move(table);
  interaction_set_ = std::move(set);
  pair_table_ready_ = false;
  return static_cast<int>(n - 1);
}

void Simulation::set_interaction(int a, int b, const InteractionProperties& interaction) {
  const int n = static_cast<int>(materials_.size());
  if (a < 0 || b < 0 || a >= n || b >= n) throw std::out_of_range("set_interaction: material");
  if (!(interaction.restitution > 0.0 && interaction.restitution <= 1.0)) {
    throw std::invalid_argument("restitution must lie in (0, 1]");
  }
  if (!(interaction.friction >= 0.0) || !(interaction.rolling_friction >= 0.0)) {
    throw std::invalid_argument("friction coefficients must not be negative");
  }
  interactions_[a * n + b] = interactions_[b * n + a] = interaction;
  interaction_set_[a * n + b] = interaction_set_[b * n + a] = 1;
  pair_table_ready_ = false;
}

int Simulation::add_shape(const BodyShape& shape) {
  if (shape.material < 0 || shape.material >= static_cast<int>(materials_.size())) {
    throw std::out_of_range("shape '" + shape.name + "': unknown material");
  }
  if (shape.spheres.empty() || !(shape.mass_kg > 0.0)) {
    throw std::invalid_argument("shape '" + shape.name + "' has no mass");
  }
  shapes_.push_back(shape);
  has_clumps_ = has_clumps_ || !shape.is_single_sphere();
  for (const auto& s : shape.spheres) max_sphere_radius_ = std::max(max_sphere_radius_, s.radius_m);
  grid_ready_ = false;
  lists_valid_ = false;
  time_step_checked_ = false;
  return static_cast<int>(shapes_.size() - 1);
}

int Simulation::add_wall(TriangleMeshWall wall) {
  if (wall.material() < 0 || wall.material() >= static_cast<int>(materials_.size())) {
    throw std::out_of_range("wall '" + wall.name() + "': unknown material");
  }
  walls_.push_back(std::move(wall));
  wall_element_offset_.clear();
  element_wall_.clear();
  element_triangle_.clear();
  num_triangles_total_ = 0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    wall_element_offset_.push_back(num_triangles_total_);
    for (std::size_t t = 0; t < walls_[w].num_triangles(); ++t) {
      element_wall_.push_back(static_cast<std::uint32_t>(w));
      element_triangle_.push_back(static_cast<std::uint32_t>(t));
    }
    num_triangles_total_ += static_cast<std::uint32_t>(walls_[w].num_triangles());
  }
  wall_impulse_.assign(num_wall_elements(), WallImpulse{});
  wall_force_.assign(num_wall_elements(), Vec3::Zero());
  // The element numbering changed: the wall contacts are forgotten.
  std::fill(wall_slot_count_.begin(), wall_slot_count_.end(), std::uint8_t{0});
  wall_slots_.clear();
  index_wall_slots();
  walls_binned_ = false;
  lists_valid_ = false;
  return static_cast<int>(walls_.size() - 1);
}

int Simulation::add_plane(PlaneWall plane) {
  if (plane.material < 0 || plane.material >= static_cast<int>(materials_.size())) {
    throw std::out_of_range("plane '" + plane.name + "': unknown material");
  }
  const double length = plane.normal.norm();
  if (!(length > 0.0)) throw std::invalid_argument("plane '" + plane.name + "': zero normal");
  plane.normal /= length;
  planes_.push_back(std::move(plane));
  wall_impulse_.assign(num_wall_elements(), WallImpulse{});
  wall_force_.assign(num_wall_elements(), Vec3::Zero());
  return static_cast<int>(planes_.size() - 1);
}

GlobalId Simulation::add_body(int shape_index, const Vec3& position, const Quat& orientation,
                              const Vec3& velocity, const Vec3& angular_velocity) {
  if (shape_index < 0 || shape_index >= static_cast<int>(shapes_.size())) {
    throw std::out_of_range("add_body: unknown shape");
  }
  const BodyShape& shape = shapes_[shape_index];
  const GlobalId id = next_body_id_++;
  const Quat q = orientation.normalized();
  const Vec3 inverse_inertia = shape.principal_inertia_kg_m2.cwiseInverse();
  // L = R I R^T omega
  const Vec3 omega_body = q.conjugate() * angular_velocity;
  const Vec3 angular_momentum = q * shape.principal_inertia_kg_m2.cwiseProduct(omega_body);

  body_id_.push_back(id);
  body_shape_.push_back(shape_index);
  position_.push_back(position);
  velocity_.push_back(velocity);
  angular_momentum_.push_back(angular_momentum);
  angular_velocity_.push_back(angular_velocity);
  orientation_.push_back(q);
  mass_.push_back(shape.mass_kg);
  inverse_mass_.push_back(1.0 / shape.mass_kg);
  inverse_inertia_.push_back(inverse_inertia);
  // Until the next force evaluation the body feels gravity only: a body is normally inserted
  // clear of the others. Re-evaluating every force here instead would advance the tangential
  // springs of all contacts twice in one step.
  force_.push_back(shape.mass_kg * settings_.gravity_m_s2);
  torque_.push_back(Vec3::Zero());
  body_first_sphere_.push_back(static_cast<std::uint32_t>(sphere_body_.size()));
  body_num_spheres_.push_back(static_cast<std::uint32_t>(shape.spheres.size()));

  const auto body = static_cast<std::uint32_t>(body_id_.size() - 1);
  for (const auto& s : shape.spheres) {
    sphere_body_.push_back(body);
    sphere_offset_.push_back(s.centre_m);
    sphere_radius_.push_back(s.radius_m);
    sphere_material_.push_back(shape.material);
    sphere_id_.push_back(next_sphere_id_++);
    sphere_position_.push_back(position + q * s.centre_m);
    sphere_velocity_.push_back(velocity + angular_velocity.cross(q * s.centre_m));
    sphere_force_.push_back(Vec3::Zero());
    sphere_torque_.push_back(Vec3::Zero());
    sphere_position_at_build_.push_back(sphere_position_.back());
    wall_slot_count_.push_back(0);
    wall_slot_start_.push_back(wall_slot_start_.back());  // no wall contact yet
  }
  lists_valid_ = false;
  return id;
}

std::size_t Simulation::remove_bodies_if(const std::function<bool(std::size_t)>& predicate) {
  std::vector<std::uint32_t> keep;
  keep.reserve(num_bodies());
  for (std::size_t b = 0; b < num_bodies(); ++b) {
    if (!predicate(b)) keep.push_back(static_cast<std::uint32_t>(b));
  }
  const std::size_t removed = num_bodies() - keep.size();
  if (removed == 0) return 0;
  if (lists_valid_ && !history_saved_) save_pair_history();
  apply_sphere_permutation(keep);  // the kept bodies keep their forces (the removed ones are far)
  lists_valid_ = false;
  return removed;
}

void Simulation::apply_sphere_permutation(const std::vector<std::uint32_t>& new_to_old) {
  // Bodies first, then their spheres in the new body order (spheres stay contiguous per body).
  auto permute = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out;
    out.reserve(new_to_old.size());
    for (const auto old : new_to_old) out.push_back(v[old]);
    v.swap(out);
  };
  const std::vector<std::uint32_t> old_first = body_first_sphere_;
  const std::vector<std::uint32_t> old_count = body_num_spheres_;
  permute(body_id_);
  permute(body_shape_);
  permute(position_);
  permute(velocity_);
  permute(angular_momentum_);
  permute(angular_velocity_);
  permute(orientation_);
  permute(mass_);
  permute(inverse_mass_);
  permute(inverse_inertia_);
  permute(force_);
  permute(torque_);
  permute(body_num_spheres_);

  std::vector<std::uint32_t> sphere_new_to_old;
  sphere_new_to_old.reserve(sphere_body_.size());
  body_first_sphere_.resize(new_to_old.size());
  for (std::size_t nb = 0; nb < new_to_old.size(); ++nb) {
    body_first_sphere_[nb] = static_cast<std::uint32_t>(sphere_new_to_old.size());
    const std::uint32_t ob = new_to_old[nb];
    for (std::uint32_t k = 0; k < old_count[ob]; ++k) sphere_new_to_old.push_back(old_first[ob] + k);
  }
  auto permute_spheres = [&](auto& v) {
    std::remove_reference_t<decltype(v)> out;
    out.reserve(sphere_new_to_old.size());
    for (const auto old : sphere_new_to_old) out.push_back(v[old]);
    v.swap(out);
  };
  permute_spheres(sphere_offset_);
  permute_spheres(sphere_radius_);
  permute_spheres(sphere_material_);
  permute_spheres(sphere_id_);
  permute_spheres(sphere_position_);
  permute_spheres(sphere_velocity_);
  permute_spheres(sphere_force_);
  permute_spheres(sphere_torque_);
  permute_spheres(sphere_position_at_build_);
  {
    // The compact wall contacts follow their spheres.
    std::vector<WallContactSlot> out;
    out.reserve(wall_slots_.size());
    for (const auto os : sphere_new_to_old) {
      out.insert(out.end(), wall_slots_.begin() + wall_slot_start_[os],
                 wall_slots_.begin() + wall_slot_start_[os + 1]);
    }
    wall_slots_.swap(out);
  }
  permute_spheres(wall_slot_count_);
  index_wall_slots();
  sphere_body_.resize(sphere_new_to_old.size());
  for (std::size_t nb = 0; nb < new_to_old.size(); ++nb) {
    for (std::uint32_t k = 0; k < body_num_spheres_[nb]; ++k) {
      sphere_body_[body_first_sphere_[nb] + k] = static_cast<std::uint32_t>(nb);
    }
  }
}

void Simulation::build_pair_table() {
  const int n = static_cast<int>(materials_.size());
  pair_table_.resize(n);
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      if (interaction_set_[a * n + b]) {
        pair_table_.set(a, b, make_pair_coefficients(materials_[a], materials_[b], interactions_[a * n + b]));
      }
    }
  }
  // Every particle material must know how it meets every particle and wall material present.
  std::vector<int> particle_materials;
  for (const auto& s : shapes_) particle_materials.push_back(s.material);
  std::vector<int> partners = particle_materials;
  for (const auto& w : walls_) partners.push_back(w.material());
  for (const auto& p : planes_) partners.push_back(p.material);
  for (const int a : particle_materials) {
    for (const int b : partners) {
      if (!pair_table_.is_set(a, b)) {
        throw std::invalid_argument("no interaction set between materials '" + materials_[a].name +
                                    "' and '" + materials_[b].name + "'");
      }
    }
  }
  has_capillary_bridges_ = false;
  for (const int a : particle_materials)
    for (const int b : particle_materials) has_capillary_bridges_ |= pair_table_(a, b).bridge_volume_m3 > 0.0;
  pair_table_ready_ = true;
}

double Simulation::rayleigh_fraction() const {
  double fraction = 0.0;
  for (const auto& shape : shapes_) {
    double r_min = 1e300;
    for (const auto& s : shape.spheres) r_min = std::min(r_min, s.radius_m);
    const auto& m = materials_[shape.material];
    const double dt_r = rayleigh_time_step(r_min, m.density_kg_m3, m.youngs_modulus_Pa, m.poisson_ratio);
    fraction = std::max(fraction, settings_.time_step_s / dt_r);
  }
  return fraction;
}

void Simulation::check_time_step() {
  const double fraction = rayleigh_fraction();
  if (fraction > settings_.rayleigh_refusal_fraction) {
    std::ostringstream msg;
    msg << "time step " << settings_.time_step_s << " s is " << 100.0 * fraction
        << " % of the Rayleigh time step: the integration would be unstable (refused above "
        << 100.0 * settings_.rayleigh_refusal_fraction << " %)";
    throw std::invalid_argument(msg.str());
  }
  if (fraction > settings_.rayleigh_warning_fraction && logger_) {
    std::ostringstream msg;
    msg << "warning: time step is " << 100.0 * fraction << " % of the Rayleigh time step (above "
        << 100.0 * settings_.rayleigh_warning_fraction << " %)";
    logger_(msg.str());
  }
  time_step_checked_ = true;
}

void Simulation::step() {
  const double dt = settings_.time_step_s;
  if (!time_step_checked_) check_time_step();
  if (!pair_table_ready_) build_pair_table();
  if (!lists_valid_) rebuild_neighbor_lists();
  if (!forces_valid_) compute_forces(false);

  kick(0.5 * dt);
  drift(dt);  // also moves the walls and decides whether the lists must be rebuilt
  if (!lists_valid_) rebuild_neighbor_lists();
  compute_forces(true);
  kick(0.5 * dt);
  time_s_ += dt;
  ++steps_;
}

void Simulation::run_steps(std::uint64_t steps) {
  for (std::uint64_t i = 0; i < steps; ++i) step();
}

void Simulation::reset_wall_impulses() {
  std::fill(wall_impulse_.begin(), wall_impulse_.end(), WallImpulse{});
  impulse_window_s_ = 0.0;
}

double Simulation::translational_kinetic_energy_J() const {
  double e = 0.0;
  for (std::size_t b = 0; b < num_bodies(); ++b) e += 0.5 * mass_[b] * velocity_[b].squaredNorm();
  return e;
}

double Simulation::rotational_kinetic_energy_J() const {
  double e = 0.0;
  for (std::size_t b = 0; b < num_bodies(); ++b) {
    const Vec3 l_body = orientation_[b].conjugate() * angular_momentum_[b];
    e += 0.5 * l_body.cwiseProduct(l_body).dot(inverse_inertia_[b]);
  }
  return e;
}

double Simulation::potential_energy_J() const {
  double e = 0.0;
  for (std::size_t b = 0; b < num_bodies(); ++b) e -= mass_[b] * settings_.gravity_m_s2.dot(position_[b]);
  return e;
}

double Simulation::elastic_energy_J() const {
  double e = 0.0;
  if (lists_valid_ && pair_table_ready_) {
    for (std::size_t p = 0; p < pair_a_.size(); ++p) {
      const std::uint32_t a = pair_a_[p], b = pair_b_[p];
      const double dist = (sphere_position_[a] - sphere_position_[b]).norm();
      const double delta = sphere_radius_[a] + sphere_radius_[b] - dist;
      if (delta <= 0.0) continue;
      const double r_eff = sphere_radius_[a] * sphere_radius_[b] / (sphere_radius_[a] + sphere_radius_[b]);
      const double e_star = pair_table_(sphere_material_[a], sphere_material_[b]).effective_youngs_Pa;
      e += 8.0 / 15.0 * e_star * std::sqrt(r_eff) * std::pow(delta, 2.5);
    }
  }
  for (const WallContactSlot& slot : wall_slots_) e += slot.elastic_energy_J;
  return e;
}

Vec3 Simulation::linear_momentum() const {
  Vec3 p = Vec3::Zero();
  for (std::size_t b = 0; b < num_bodies(); ++b) p += mass_[b] * velocity_[b];
  return p;
}

Vec3 Simulation::angular_momentum_about_origin() const {
  Vec3 l = Vec3::Zero();
  for (std::size_t b = 0; b < num_bodies(); ++b) {
    l += angular_momentum_[b] + position_[b].cross(mass_[b] * velocity_[b]);
  }
  return l;
}

double Simulation::total_mass_kg() const {
  double m = 0.0;
  for (const double mb : mass_) m += mb;
  return m;
}

double Simulation::max_relative_overlap() const {
  double worst = 0.0;
  for (std::size_t p = 0; p < pair_a_.size() && lists_valid_; ++p) {
    const std::uint32_t a = pair_a_[p], b = pair_b_[p];
    const double delta =
        sphere_radius_[a] + sphere_radius_[b] - (sphere_position_[a] - sphere_position_[b]).norm();
    worst = std::max(worst, delta / std::min(sphere_radius_[a], sphere_radius_[b]));
  }
  return worst;
}

bool Simulation::is_free(const Vec3& centre, double radius, double gap) const {
  for (std::size_t s = 0; s < num_spheres(); ++s) {
    const double reach = radius + sphere_radius_[s] + gap;
    if ((sphere_position_[s] - centre).squaredNorm() < reach * reach) return false;
  }
  return true;
}

namespace {

template <typename T>
std::size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

template <typename T>
std::size_t capacity_bytes(const std::vector<std::vector<T>>& blocks) {
  std::size_t bytes = blocks.capacity() * sizeof(std::vector<T>);
  for (const auto& b : blocks) bytes += b.capacity() * sizeof(T);
  return bytes;
}

template <typename... Vectors>
std::size_t total_capacity_bytes(const Vectors&... v) {
  return (capacity_bytes(v) + ...);
}

}  // namespace

std::vector<MemoryUse> Simulation::memory_by_structure() const {
  return {
      {"bodies", total_capacity_bytes(body_id_, body_shape_, position_, velocity_, angular_momentum_,
                                      angular_velocity_, orientation_, mass_, inverse_mass_, inverse_inertia_,
                                      force_, torque_, body_first_sphere_, body_num_spheres_)},
      {"spheres", total_capacity_bytes(sphere_body_, sphere_offset_, sphere_radius_, sphere_material_,
                                       sphere_id_, sphere_position_, sphere_velocity_, sphere_force_,
                                       sphere_torque_, sphere_position_at_build_)},
      {"cell grid",
       total_capacity_bytes(cell_start_, cell_spheres_, sphere_cell_, cell_triangle_start_, cell_triangles_)},
      {"pair list", total_capacity_bytes(pair_start_, pair_a_, pair_b_, reverse_start_, pair_reverse_slot_)},
      {"pair contact history",
       total_capacity_bytes(pair_tangential_spring_, pair_rolling_spring_, pair_bridge_)},
      {"pair loads", total_capacity_bytes(pair_load_)},
      {"history saved over a rebuild",
       total_capacity_bytes(saved_start_, saved_partner_, saved_tangential_spring_, saved_rolling_spring_,
                            saved_bridge_)},
      {"pair list build buffers", total_capacity_bytes(block_pairs_b_, block_pairs_source_, reverse_fill_)},
      {"clump pair groups",
       total_capacity_bytes(pair_group_of_, pair_group_start_, pair_group_members_, pair_touch_normal_,
                            group_low_, group_high_, group_count_, group_order_, body_wall_start_,
                            body_wall_sphere_, body_wall_normal_)},
      {"wall contacts",
       total_capacity_bytes(wall_slots_, wall_slot_count_, wall_slot_start_, block_wall_slots_)},
      {"wall candidates", total_capacity_bytes(candidate_start_, candidate_element_, block_candidates_)},
      {"wall loads", total_capacity_bytes(wall_impulse_, wall_force_, element_wall_, element_triangle_)},
  };
}

std::string Simulation::startup_report() const {
  std::ostringstream out;
  std::size_t triangles = 0;
  for (const auto& w : walls_) triangles += w.num_triangles();
  out << "DEM system: " << num_bodies() << " bodies (" << num_spheres() << " spheres, " << shapes_.size()
      << " shapes), " << walls_.size() << " wall meshes (" << triangles << " triangles), " << planes_.size()
      << " planes\n";
  out << "  time step " << settings_.time_step_s << " s = " << 100.0 * rayleigh_fraction()
      << " % of the Rayleigh time step; rolling resistance " << to_string(settings_.rolling_resistance)
      << "\n";
  for (const auto& m : materials_) {
    out << "  material '" << m.name << "': E = " << m.youngs_modulus_Pa << " Pa, nu = " << m.poisson_ratio
        << ", rho = " << m.density_kg_m3 << " kg/m3\n";
  }
  if (settings_.wall_compliance_m_per_N > 0.0)
    out << "  walls compliant behind each contact: " << settings_.wall_compliance_m_per_N << " m/N\n";
  out << "  Verlet skin " << (skin_ > 0.0 ? skin_ : settings_.skin_m) << " m; largest initial overlap "
      << 100.0 * max_relative_overlap() << " % of a radius";
  return out.str();
}

}  // namespace silo::dem
