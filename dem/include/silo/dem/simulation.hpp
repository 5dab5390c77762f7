// The DEM system: bodies (spheres and rigid clumps), walls, contacts, and the time step.
//
// One step is velocity Verlet (half kick, drift, forces, half kick) for translation and the
// Dullweber-Leimkuhler-McLachlan splitting for clump rotation. The force stages are:
//   neighbour search  (neighbor_search.cpp)  cell grid + Verlet skin, pair and wall candidate lists
//   contact forces    (contact_forces.cpp)   particle-particle pairs, then per sphere its walls
//   integration       (integrator.cpp)       kicks, drift, free rotation, sphere placement
//
// Determinism: every parallel loop writes only to the elements it owns (the pair loop runs over
// first spheres and sums their share in pair order; the second sphere's share goes to a per-pair
// array, gathered per sphere in a fixed order; wall impulses are summed serially from per-sphere
// slots), so a run is bitwise identical for any number of threads. Hence also any split of the
// loops among the threads: they are handed out in dynamic chunks, which balance a bed below and
// falling beans above, and two cores of unequal speed (what a VM's vCPUs often are); where items
// write into buffers, the buffers belong to fixed blocks of items and are joined in block order.
#pragma once

#include "silo/dem/contact/contact_law_factory.hpp"
#include "silo/dem/materials.hpp"
#include "silo/dem/shape.hpp"
#include "silo/dem/types.hpp"
#include "silo/dem/walls.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace silo::dem {

class CheckpointWriter;
class CheckpointReader;

struct SimulationSettings {
  double time_step_s = 2e-5;
  Vec3 gravity_m_s2 = Vec3(0.0, 0.0, -9.81);
  /// Verlet skin (m); 0 chooses 0.4 x the largest sphere diameter.
  double skin_m = 0.0;
  /// Box of the cell grid; particles outside it are still found (their cells are clamped).
  Vec3 domain_min_m = Vec3(-1.0, -1.0, -1.0);
  Vec3 domain_max_m = Vec3(1.0, 1.0, 1.0);
  NormalTangentialLaw normal_tangential_law = NormalTangentialLaw::hertz_mindlin;
  RollingResistanceModel rolling_resistance = RollingResistanceModel::constant_torque;
  double rolling_damping_ratio = 0.3;  ///< type C only
  /// Local normal compliance of every wall behind a sphere's contact, m/N (its deflection under a
  /// point load per newton, in series with the Hertz spring: contact/wall_compliance.hpp); 0: rigid.
  double wall_compliance_m_per_N = 0.0;
  double rayleigh_warning_fraction = 0.2;  ///< warn when dt exceeds this fraction of dt_R
  double rayleigh_refusal_fraction = 1.0;  ///< refuse to run above this fraction
  /// Rebuild the neighbour lists in cell order every this many rebuilds (0: never reorder).
  int reorder_every_rebuilds = 4;
};

/// Where a wall contact of a sphere sits and what it carries.
struct WallContactSlot {
  std::uint32_t element = 0;      ///< global wall element: triangles of all meshes, then planes
  std::int32_t wall = -1;         ///< mesh index, or -1 - plane index for a plane
  std::uint32_t feature_key = 0;  ///< face: triangle; edge: edge id; vertex: vertex id (per mesh)
  std::uint8_t feature = 0;       ///< TriangleFeature, or 255 for a plane
  Vec3 normal = Vec3::Zero();
  ContactHistory history;
  Vec3 force_on_wall_N = Vec3::Zero();  ///< this step's force on the wall element
  Vec3 contact_point_m = Vec3::Zero();
  double elastic_energy_J = 0.0;  ///< energy in the Hertz normal spring, (2/5) k_n delta^2
};

/// Bytes held by one group of the engine's arrays (their capacities): where the memory per
/// particle goes.
struct MemoryUse {
  std::string structure;
  std::size_t bytes = 0;
};

struct NeighborStatistics {
  std::uint64_t rebuilds = 0;
  std::uint64_t pairs = 0;  ///< sphere pairs in the current Verlet list
  std::uint64_t wall_candidates = 0;
  std::uint64_t contacts = 0;               ///< touching sphere pairs in the last force evaluation
  std::uint64_t wall_contacts = 0;          ///< wall contacts in the last force evaluation
  std::uint64_t dropped_wall_contacts = 0;  ///< beyond the slot capacity (should stay 0)
};

class Simulation {
public:
  static constexpr int max_wall_contacts_per_sphere = 8;
  /// Loops over fewer items than this run on one thread: forking a team costs more than it
  /// saves for a handful of particles (and stalls on a machine whose cores are busy).
  static constexpr std::int64_t parallel_threshold = 512;

  explicit Simulation(SimulationSettings settings);

  // ---- set-up ------------------------------------------------------------------------------
  int add_material(const MaterialProperties& material);
  /// Interaction of two materials (symmetric). Every pair that can touch must be set.
  void set_interaction(int material_a, int material_b, const InteractionProperties& interaction);
  int add_shape(const BodyShape& shape);
  int add_wall(TriangleMeshWall wall);
  int add_plane(PlaneWall plane);
  /// Called with warnings (e.g. a time step above 20 % of the Rayleigh step).
  void set_logger(std::function<void(const std::string&)> logger) { logger_ = std::move(logger); }

  // ---- bodies ------------------------------------------------------------------------------
  /// Adds a body; returns its global id. Orientation maps the shape's principal frame to world.
  GlobalId add_body(int shape, const Vec3& position_m, const Quat& orientation = Quat::Identity(),
                    const Vec3& velocity_m_s = Vec3::Zero(),
                    const Vec3& angular_velocity_rad_s = Vec3::Zero());
  /// The global id the next body added will get.
  GlobalId next_body_id() const { return next_body_id_; }
  /// Removes the bodies for which `predicate(body index)` is true; returns how many.
  std::size_t remove_bodies_if(const std::function<bool(std::size_t)>& predicate);

  // ---- time stepping -------------------------------------------------------------------------
  void step();
  void run_steps(std::uint64_t steps);
  double time_s() const { return time_s_; }
  std::uint64_t steps_done() const { return steps_; }
  double time_step_s() const { return settings_.time_step_s; }
  const SimulationSettings& settings() const { return settings_; }

  // ---- state, read-only --------------------------------------------------------------------
  std::size_t num_bodies() const { return body_id_.size(); }
  std::size_t num_spheres() const { return sphere_body_.size(); }
  GlobalId body_id(std::size_t b) const { return body_id_[b]; }
  int body_shape(std::size_t b) const { return body_shape_[b]; }
  const Vec3& body_position(std::size_t b) const { return position_[b]; }
  const Vec3& body_velocity(std::size_t b) const { return velocity_[b]; }
  const Vec3& body_angular_velocity(std::size_t b) const { return angular_velocity_[b]; }
  const Vec3& body_angular_momentum(std::size_t b) const { return angular_momentum_[b]; }
  const Quat& body_orientation(std::size_t b) const { return orientation_[b]; }
  double body_mass(std::size_t b) const { return mass_[b]; }
  /// Total force (contacts and gravity) and torque about the centre of mass, last evaluation.
  const Vec3& body_force(std::size_t b) const { return force_[b]; }
  const Vec3& body_torque(std::size_t b) const { return torque_[b]; }

  std::size_t sphere_body(std::size_t s) const { return sphere_body_[s]; }
  const Vec3& sphere_position(std::size_t s) const { return sphere_position_[s]; }
  const Vec3& sphere_velocity(std::size_t s) const { return sphere_velocity_[s]; }
  double sphere_radius(std::size_t s) const { return sphere_radius_[s]; }
  int sphere_material(std::size_t s) const { return sphere_material_[s]; }

  const BodyShape& shape(int i) const { return shapes_[i]; }
  std::size_t num_shapes() const { return shapes_.size(); }
  const MaterialProperties& material(int i) const { return materials_[i]; }
  std::size_t num_walls() const { return walls_.size(); }
  TriangleMeshWall& wall(int i) { return walls_[i]; }
  const TriangleMeshWall& wall(int i) const { return walls_[i]; }
  std::size_t num_planes() const { return planes_.size(); }
  PlaneWall& plane(int i) { return planes_[i]; }
  /// Global wall element index of triangle t of mesh w, and of plane p.
  std::uint32_t wall_element(int w, std::size_t t) const {
    return wall_element_offset_[w] + static_cast<std::uint32_t>(t);
  }
  std::uint32_t plane_element(int p) const { return num_triangles_total_ + p; }
  std::size_t num_wall_elements() const { return num_triangles_total_ + planes_.size(); }

  /// Wall impulses per element since the last reset (see WallImpulse), and the time since then.
  const std::vector<WallImpulse>& wall_impulses() const { return wall_impulse_; }
  double wall_impulse_window_s() const { return impulse_window_s_; }
  void reset_wall_impulses();
  /// Force on each wall element in the last step (N): the instantaneous wall load.
  const std::vector<Vec3>& wall_forces() const { return wall_force_; }

  double translational_kinetic_energy_J() const;
  double rotational_kinetic_energy_J() const;
  double kinetic_energy_J() const { return translational_kinetic_energy_J() + rotational_kinetic_energy_J(); }
  /// Gravitational potential energy -m g . x summed over bodies.
  double potential_energy_J() const;
  /// Elastic energy stored in the Hertz normal springs of touching pairs and wall contacts.
  double elastic_energy_J() const;
  Vec3 linear_momentum() const;
  Vec3 angular_momentum_about_origin() const;
  double total_mass_kg() const;

  /// Visits every touching sphere pair of the last force evaluation with the force on sphere a
  /// (b receives the opposite): what a coarse-graining of the contact stress needs.
  template <typename Visitor>
  void for_each_contact(Visitor&& visit) const {
    for (std::size_t p = 0; p < pair_a_.size(); ++p) {
      const PairLoad& load = pair_load_[pair_reverse_slot_[p]];
      if (load.force.squaredNorm() > 0.0) visit(pair_a_[p], pair_b_[p], load.force);
    }
  }

  const NeighborStatistics& neighbor_statistics() const { return stats_; }
  double skin_m() const { return skin_; }
  /// Largest dt / dt_R over the particle shapes (dt_R of their smallest sphere).
  double rayleigh_fraction() const;
  /// One paragraph for the log: counts, time step against the Rayleigh step, skin, overlaps.
  std::string startup_report() const;
  /// The engine's arrays by group (bodies, spheres, pair list, contact histories, ...), in bytes
  /// of capacity: what the resident set per particle is made of, less the allocator's slack.
  std::vector<MemoryUse> memory_by_structure() const;
  /// Largest overlap between two spheres of different bodies relative to the smaller radius.
  double max_relative_overlap() const;

  /// True when the sphere at `centre` with radius r overlaps no sphere (within `gap`).
  bool is_free(const Vec3& centre, double radius_m, double gap_m = 0.0) const;

  // ---- checkpoints (checkpoint.hpp) ---------------------------------------------------------
  /// Writes everything that changes as the system runs: bodies, spheres, contact histories, the
  /// neighbour lists, the walls' positions and the wall loads.
  void save_state(CheckpointWriter& out) const;
  /// Restores what save_state wrote into a system set up the same way (materials, shapes, walls
  /// and planes added in the same order, the same time step; CheckpointError otherwise). Stepping
  /// on gives bitwise the same trajectory as the system that was saved.
  void load_state(CheckpointReader& in);

private:
  // integrator.cpp
  void kick(double half_dt);
  void drift(double dt);
  // neighbor_search.cpp
  void rebuild_neighbor_lists();
  void save_pair_history();
  void reorder_bodies_by_cell();
  void bin_spheres();
  void build_pair_list();
  void bin_wall_triangles();
  void build_wall_candidates();
  std::int64_t cell_of(const Vec3& x) const;
  void cell_coordinates(const Vec3& x, int& i, int& j, int& k) const;
  // contact_forces.cpp
  void compute_forces(bool accumulate_impulses);
  template <typename Normal, typename Rolling, typename Cohesion>
  void compute_forces_with();
  void accumulate_wall_loads(bool accumulate_impulses);
  void build_pair_table();
  void setup_grid();
  void build_pair_groups();
  void snapshot_body_wall_normals();
  void index_wall_slots();  // wall_slot_start_ from wall_slot_count_

  void check_time_step();
  /// Whether the rolling resistance model keeps a spring per contact (type C).
  bool rolling_has_spring() const { return settings_.rolling_resistance == RollingResistanceModel::epsd; }
  // checkpoint.cpp: what save_state and load_state move, in the stream's order
  template <typename Self, typename Io>
  static void transfer_state(Self& self, Io& io);
  void apply_sphere_permutation(const std::vector<std::uint32_t>& new_to_old_body);

  SimulationSettings settings_;
  std::function<void(const std::string&)> logger_;
  double time_s_ = 0.0;
  std::uint64_t steps_ = 0;
  bool lists_valid_ = false;
  bool forces_valid_ = false;
  bool time_step_checked_ = false;

  std::vector<MaterialProperties> materials_;
  std::vector<InteractionProperties> interactions_;  // n x n, filled by set_interaction
  std::vector<char> interaction_set_;
  PairTable pair_table_;
  std::vector<BodyShape> shapes_;
  std::vector<TriangleMeshWall> walls_;
  std::vector<PlaneWall> planes_;
  std::vector<std::uint32_t> wall_element_offset_;
  std::uint32_t num_triangles_total_ = 0;

  // ---- bodies (structure of arrays) ----
  std::vector<GlobalId> body_id_;
  std::vector<int> body_shape_;
  std::vector<Vec3> position_, velocity_, angular_momentum_, angular_velocity_;
  std::vector<Quat> orientation_;
  std::vector<double> mass_, inverse_mass_;
  std::vector<Vec3> inverse_inertia_;  // principal, 1/I_k
  std::vector<Vec3> force_, torque_;
  std::vector<std::uint32_t> body_first_sphere_, body_num_spheres_;
  GlobalId next_body_id_ = 0;

  // ---- spheres (the contact primitives; contiguous per body) ----
  std::vector<std::uint32_t> sphere_body_;
  std::vector<Vec3> sphere_offset_;  // principal frame of the body
  std::vector<double> sphere_radius_;
  std::vector<int> sphere_material_;
  std::vector<GlobalId> sphere_id_;
  std::vector<Vec3> sphere_position_, sphere_velocity_;
  std::vector<Vec3> sphere_force_, sphere_torque_;  // about the sphere centre
  std::vector<Vec3> sphere_position_at_build_;
  // Wall contacts, compact by sphere: those of sphere s at [wall_slot_start_[s], wall_slot_start_[s + 1])
  // (at most max_wall_contacts_per_sphere; the starts follow from the counts).
  std::vector<WallContactSlot> wall_slots_;
  std::vector<std::uint8_t> wall_slot_count_;
  std::vector<std::uint32_t> wall_slot_start_ = {0};
  std::vector<std::vector<WallContactSlot>> block_wall_slots_;  // per block of spheres, while rewritten
  GlobalId next_sphere_id_ = 0;
  double max_sphere_radius_ = 0.0;

  // ---- neighbour search ----
  double skin_ = 0.0;
  Vec3 cell_size_ = Vec3::Ones();
  Vec3 inverse_cell_size_ = Vec3::Ones();
  int cells_[3] = {1, 1, 1};
  bool grid_ready_ = false;
  bool history_saved_ = false;
  bool pair_table_ready_ = false;
  std::vector<std::uint32_t> cell_start_;    // ncells + 1
  std::vector<std::uint32_t> cell_spheres_;  // sphere indices sorted by cell
  std::vector<std::uint32_t> sphere_cell_;
  std::uint64_t rebuilds_since_reorder_ = 0;
  double wall_displacement_since_build_ = 0.0;

  // Verlet pair list in CSR form by its first sphere a (a < b).
  std::vector<std::uint32_t> pair_start_;  // num_spheres + 1
  std::vector<std::uint32_t> pair_b_;
  std::vector<std::uint32_t> pair_a_;
  // The contact history of each pair, one array per part so that a model without a rolling
  // spring (types A and none) stores none: per pair 24 B instead of 48, the largest single share
  // of the memory per bean (results/bench/README.md).
  std::vector<Vec3> pair_tangential_spring_;  // ContactHistory::tangential_displacement
  std::vector<Vec3> pair_rolling_spring_;     // ContactHistory::rolling_torque; empty without one
  // 1 where a capillary bridge stands between the pair (formed at contact, kept to its rupture
  // gap: contact/capillary_bridge.hpp); all 0 for dry beans. One byte per pair, always kept.
  std::vector<std::uint8_t> pair_bridge_;
  // This step's force of each pair on sphere a and its torque on sphere b, side by side, stored in
  // the order of the reverse index (by b, then pair order): the pair loop scatters its writes, and
  // the gather of each sphere b reads its loads as one run (a's share is summed in the pair loop).
  // Read in pair order, the gather stalled on a cache miss per pair (perf of the settled bed: half
  // of the gather loop's time); in this order the bed steps about 6 % faster on one thread
  // (results/bench/limit_estimate_2026-12-17.md).
  struct PairLoad {
    Vec3 force, torque_b;
  };
  std::vector<PairLoad> pair_load_;
  std::vector<std::uint32_t> reverse_start_;      // num_spheres + 1: the pairs in which a sphere is b
  std::vector<std::uint32_t> pair_reverse_slot_;  // per pair: its place in that order, in pair_load_
  // Clumps only: the pairs between the same two bodies (CSR over groups), and this step's normal
  // of each touching pair (zero when apart), to share the damping among parallel contacts.
  std::vector<std::uint32_t> pair_group_of_, pair_group_start_, pair_group_members_;
  std::vector<Vec3> pair_touch_normal_;
  // Scratch of build_pair_groups: each pair's two bodies, the sort's buckets and order.
  std::vector<std::uint32_t> group_low_, group_high_, group_count_, group_order_;
  // Clumps only: last step's wall-contact normals of each body (CSR by body) with their sphere.
  std::vector<std::uint32_t> body_wall_start_, body_wall_sphere_;
  std::vector<Vec3> body_wall_normal_;
  bool has_clumps_ = false;
  bool has_capillary_bridges_ = false;  // some particle pair of materials has a liquid bridge volume
  // History saved across a rebuild, keyed by sphere global ids (CSR by the smaller id).
  std::vector<std::uint32_t> saved_start_;
  std::vector<GlobalId> saved_partner_;
  std::vector<Vec3> saved_tangential_spring_, saved_rolling_spring_;
  std::vector<std::uint8_t> saved_bridge_;
  // Per block of first spheres while the list is built: the second sphere of each pair found and
  // the slot of its saved history (~0u: none); and per block the wall candidates found.
  std::vector<std::vector<std::uint32_t>> block_pairs_b_, block_pairs_source_, block_candidates_;
  std::vector<std::uint32_t> reverse_fill_;

  // Wall triangles binned on the same grid, and per-sphere candidate triangles.
  std::vector<std::uint32_t> cell_triangle_start_, cell_triangles_;
  // Revision of each mesh when the triangles were binned on this grid. The barrel and hopper
  // never move, so most rebuilds reuse the binning.
  bool walls_binned_ = false;
  std::vector<std::uint64_t> binned_wall_revision_;
  // Which meshes were on when the lists were built: switching one on invalidates them.
  std::vector<char> wall_enabled_at_build_;
  std::vector<std::uint32_t> candidate_start_, candidate_element_;
  std::vector<std::uint32_t> element_wall_;      // mesh index of each triangle element
  std::vector<std::uint32_t> element_triangle_;  // triangle index within its mesh

  std::vector<WallImpulse> wall_impulse_;
  std::vector<Vec3> wall_force_;
  double impulse_window_s_ = 0.0;

  NeighborStatistics stats_;
};

}  // namespace silo::dem
