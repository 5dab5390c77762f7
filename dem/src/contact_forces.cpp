// Contact forces: particle-particle pairs from the Verlet list, then per sphere its wall contacts,
// then the sum over the spheres of each body. The laws are template parameters (one switch per
// step in compute_forces, no virtual call per contact).
#include "silo/dem/simulation.hpp"

#include "silo/dem/contact/wall_compliance.hpp"

#include "thread_ranges.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace silo::dem {
namespace {

constexpr std::uint8_t plane_feature = 255;
constexpr int max_touching_triangles = 24;

/// A touching triangle feature found for one sphere, before de-duplication.
struct TriangleTouch {
  std::uint32_t element;
  std::uint32_t feature_key;                      // triangle, edge id or vertex id within the mesh
  std::array<std::uint32_t, 2> feature_vertices;  // the edge's or the vertex's vertex ids
  std::int32_t wall;
  std::uint8_t feature;
  Vec3 point;
  Vec3 normal;
  double distance;
  bool keep;
};

/// Rolling inertia of one partner, I + m r^2, with the sphere value I = 2/5 m r^2.
inline double rolling_inertia_of(double mass, double radius) { return 1.4 * mass * radius * radius; }

}  // namespace

void Simulation::compute_forces(bool accumulate_impulses) {
  // Dry beans take the loops without the bridge code (Cohesion = CapillaryNone compiles it out).
  auto with_cohesion = [&](auto normal, auto rolling) {
    using Normal = decltype(normal);
    using Rolling = decltype(rolling);
    if (has_capillary_bridges_)
      compute_forces_with<Normal, Rolling, CapillaryBridge>();
    else
      compute_forces_with<Normal, Rolling, CapillaryNone>();
  };
  switch (settings_.normal_tangential_law) {
    case NormalTangentialLaw::hertz_mindlin:
      switch (settings_.rolling_resistance) {
        case RollingResistanceModel::none:
          with_cohesion(HertzMindlin{}, RollingNone{});
          break;
        case RollingResistanceModel::constant_torque:
          with_cohesion(HertzMindlin{}, RollingConstantTorque{});
          break;
        case RollingResistanceModel::epsd:
          with_cohesion(HertzMindlin{}, RollingEPSD{});
          break;
      }
      break;
  }
  accumulate_wall_loads(accumulate_impulses);
  forces_valid_ = true;
}

template <typename Normal, typename Rolling, typename Cohesion>
void Simulation::compute_forces_with() {
  const double dt = settings_.time_step_s;
  const double rolling_damping = settings_.rolling_damping_ratio;
  const double wall_compliance = settings_.wall_compliance_m_per_N;

  // ---- 1. particle-particle pairs: each pair writes only its own entries ----------------------
  const auto num_pairs = static_cast<std::int64_t>(pair_a_.size());
  // Two clumps touching through n sphere pairs with (nearly) parallel normals act like one contact
  // of n parallel springs: each must damp with m* / n for the pair of bodies to rebound with the
  // input restitution (sum of n dampers 2 sqrt(5/6) beta sqrt(S m* / n) = one damper of n S).
  // The normals of this step come first, in a pass of their own (read-only in the force loop).
  constexpr double parallel_cos = 0.95;
  if (has_clumps_) {
#pragma omp parallel for schedule(dynamic, 1024) if (num_pairs > parallel_threshold)
    for (std::int64_t ip = 0; ip < num_pairs; ++ip) {
      const auto p = static_cast<std::size_t>(ip);
      const Vec3 d = sphere_position_[pair_a_[p]] - sphere_position_[pair_b_[p]];
      const double reach = sphere_radius_[pair_a_[p]] + sphere_radius_[pair_b_[p]];
      const double dist_sq = d.squaredNorm();
      pair_touch_normal_[p] = dist_sq < reach * reach ? Vec3(d / std::sqrt(dist_sq)) : Vec3(Vec3::Zero());
    }
  }
  auto parallel_pair_contacts = [&](std::size_t p, const Vec3& n) {
    const std::uint32_t g = pair_group_of_[p];
    int count = 1;
    for (std::uint32_t i = pair_group_start_[g]; i < pair_group_start_[g + 1]; ++i) {
      const std::uint32_t q = pair_group_members_[i];
      if (q != p && pair_touch_normal_[q].dot(n) > parallel_cos) ++count;
    }
    return count;
  };
  // By first sphere a (the pairs are in CSR form by a): a's own share of its pairs is summed here,
  // in pair order, into sphere_force_ / sphere_torque_; the partners' shares wait in pair_load_
  // for the gather below. Pairs apart add nothing (and adding a zero would change no bit: the sums
  // start at +0 and are never -0).
  const auto num_spheres_i = static_cast<std::int64_t>(num_spheres());
  std::uint64_t contacts = 0;
  // Dynamic chunks: a sphere in the bed has many pairs, one falling onto it few (each sphere's
  // sums are its own, so the split changes no bit).
#pragma omp parallel for schedule(dynamic, 128) reduction(+ : contacts) if (num_pairs > parallel_threshold)
  for (std::int64_t ia = 0; ia < num_spheres_i; ++ia) {
    const auto a = static_cast<std::uint32_t>(ia);
    Vec3 f_a = Vec3::Zero(), t_a = Vec3::Zero();
    for (std::uint32_t p = pair_start_[a]; p < pair_start_[a + 1]; ++p) {
      const std::uint32_t b = pair_b_[p];
      const Vec3 d = sphere_position_[a] - sphere_position_[b];
      const double ra = sphere_radius_[a], rb = sphere_radius_[b];
      const double reach = ra + rb;
      const double dist_sq = d.squaredNorm();
      if (dist_sq >= reach * reach) {
        PairLoad& load = pair_load_[pair_reverse_slot_[p]];
        load.force.setZero();
        load.torque_b.setZero();
        pair_tangential_spring_[p].setZero();
        if constexpr (Rolling::has_history) pair_rolling_spring_[p].setZero();
        if constexpr (Cohesion::enabled) {
          // Apart, a standing bridge pulls along the centre line (no torque) until it ruptures.
          if (pair_bridge_[p] != 0) {
            const PairCoefficients& coeff = pair_table_(sphere_material_[a], sphere_material_[b]);
            const double dist = std::sqrt(dist_sq);
            const double gap = dist - reach;
            if (gap < coeff.rupture_distance_m) {
              const Vec3 f = -Cohesion::force_N(gap, ra * rb / reach, coeff) / dist * d;
              load.force = f;
              f_a += f;
            } else {
              pair_bridge_[p] = 0;
            }
          }
        }
        continue;
      }
      ++contacts;
      const double dist = std::sqrt(dist_sq);
      const Vec3 n = d / dist;
      const double overlap = reach - dist;
      const std::uint32_t body_a = sphere_body_[a], body_b = sphere_body_[b];
      // Contact point in the middle of the overlap.
      const Vec3 arm_a = -(ra - 0.5 * overlap) * n;
      const Vec3 arm_b = (rb - 0.5 * overlap) * n;
      ContactKinematics k;
      k.normal = n;
      k.overlap_m = overlap;
      k.relative_velocity = (sphere_velocity_[a] + angular_velocity_[body_a].cross(arm_a)) -
                            (sphere_velocity_[b] + angular_velocity_[body_b].cross(arm_b));
      k.relative_angular_velocity = angular_velocity_[body_a] - angular_velocity_[body_b];
      k.effective_radius_m = ra * rb / reach;
      const double ma = mass_[body_a], mb = mass_[body_b];
      k.effective_mass_kg = ma * mb / (ma + mb);
      if (has_clumps_) k.effective_mass_kg /= parallel_pair_contacts(p, n);
      const double ia_roll = rolling_inertia_of(ma, ra), ib_roll = rolling_inertia_of(mb, rb);
      k.rolling_inertia_kg_m2 = ia_roll * ib_roll / (ia_roll + ib_roll);

      const PairCoefficients& coeff = pair_table_(sphere_material_[a], sphere_material_[b]);
      double normal_stiffness = 0.0;
      ContactHistory history;
      history.tangential_displacement = pair_tangential_spring_[p];
      if constexpr (Rolling::has_history) history.rolling_torque = pair_rolling_spring_[p];
      ContactResult r = Normal::force(k, coeff, history, dt, normal_stiffness);
      if constexpr (Cohesion::enabled) {
        // Touching wets the contact: a bridge forms (or stands) and pulls with its contact force.
        if (coeff.bridge_volume_m3 > 0.0) {
          pair_bridge_[p] = 1;
          r.force -= Cohesion::force_N(0.0, k.effective_radius_m, coeff) * n;
        }
      }
      const Vec3 rolling = Rolling::torque(k, coeff.rolling_friction, r.normal_force_N, normal_stiffness,
                                           history, dt, rolling_damping);
      pair_tangential_spring_[p] = history.tangential_displacement;
      if constexpr (Rolling::has_history) pair_rolling_spring_[p] = history.rolling_torque;
      PairLoad& load = pair_load_[pair_reverse_slot_[p]];
      load.force = r.force;
      load.torque_b = arm_b.cross(-r.force) - rolling;
      f_a += r.force;
      t_a += arm_a.cross(r.force) + rolling;
    }
    sphere_force_[a] = f_a;
    sphere_torque_[a] = t_a;
  }
  stats_.contacts = contacts;

  // ---- 2. per sphere: gather its pairs in a fixed order, then its wall contacts -------------
  // The same sharing for a clump resting on a wall with several spheres; their normals are taken
  // from the last step (the slots are rewritten in the loop below).
  if (has_clumps_) snapshot_body_wall_normals();
  auto parallel_wall_contacts = [&](std::size_t s, std::uint32_t body, const Vec3& n) {
    int count = 1;
    for (std::uint32_t i = body_wall_start_[body]; i < body_wall_start_[body + 1]; ++i) {
      if (body_wall_sphere_[i] != s && body_wall_normal_[i].dot(n) > parallel_cos) ++count;
    }
    return count;
  };
  constexpr int slots = max_wall_contacts_per_sphere;
  std::uint64_t wall_contacts = 0, dropped = 0;
  // The wall contacts are kept compact, by sphere (most spheres touch no wall): each block of
  // spheres reads their old slots and writes the new ones into a buffer of its own; the buffers,
  // joined in block order, are the new slots in sphere order. The blocks go to the threads as they
  // come free (a sphere at a wall costs many times one inside the bed).
  const int threads = omp_get_max_threads();
  const int blocks = work_blocks(num_spheres(), threads);
  block_wall_slots_.resize(blocks);
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) reduction(+ : wall_contacts, dropped) if (blocks > 1)
  for (int block = 0; block < blocks; ++block) {
    std::vector<WallContactSlot>& new_slots = block_wall_slots_[block];
    new_slots.clear();
    const auto [range_begin, range_end] = block_range(num_spheres(), blocks, block);
    for (std::size_t s = range_begin; s < range_end; ++s) {
      // Its own pairs' share (above), then its partners' in reverse-index order: one run of
      // pair_load_. Summed in locals first, which stay in registers (f and t are captured by the
      // wall-contact lambda below, which keeps them in memory).
      Vec3 f_pairs = sphere_force_[s], t_pairs = sphere_torque_[s];
      for (std::uint32_t q = reverse_start_[s]; q < reverse_start_[s + 1]; ++q) {
        f_pairs -= pair_load_[q].force;
        t_pairs += pair_load_[q].torque_b;
      }
      Vec3 f = f_pairs, t = t_pairs;

      const Vec3 x = sphere_position_[s];
      const double r = sphere_radius_[s];
      const std::uint32_t body = sphere_body_[s];

      // Touching triangle features, then touching planes.
      TriangleTouch touch[max_touching_triangles];
      int touching = 0;
      for (std::uint32_t q = candidate_start_[s]; q < candidate_start_[s + 1]; ++q) {
        const std::uint32_t e = candidate_element_[q];
        const std::uint32_t w = element_wall_[e];
        const TriangleMeshWall& wall = walls_[w];
        if (!wall.enabled()) continue;
        const std::uint32_t tri_index = element_triangle_[e];
        const auto& tri = wall.triangle(tri_index);
        // The triangle is no closer than its plane: most candidates (within the skin) end here.
        // The 1e-12 keeps the decision the closest-point test below would take, to the last bit.
        if (std::abs(wall.plane_distance(tri_index, x)) >= r * (1.0 + 1e-12)) continue;
        const ClosestPoint cp = closest_point_on_triangle(x, wall.vertices()[tri[0]], wall.vertices()[tri[1]],
                                                          wall.vertices()[tri[2]]);
        const double dist_sq = (x - cp.point).squaredNorm();
        if (dist_sq >= r * r) continue;
        if (touching == max_touching_triangles) {
          ++dropped;
          continue;
        }
        TriangleTouch& c = touch[touching++];
        c.element = e;
        c.wall = static_cast<std::int32_t>(w);
        c.feature = static_cast<std::uint8_t>(cp.feature);
        c.point = cp.point;
        c.distance = std::sqrt(dist_sq);
        c.normal = c.distance > 1e-12 * r ? Vec3((x - cp.point) / c.distance) : wall.face_normal(tri_index);
        c.keep = true;
        switch (cp.feature) {
          case TriangleFeature::face:
            c.feature_key = tri_index;
            c.feature_vertices = {tri[0], tri[1]};
            break;
          case TriangleFeature::edge:
            c.feature_key = wall.edge_id(tri_index, cp.index);
            c.feature_vertices = {tri[cp.index], tri[(cp.index + 1) % 3]};
            break;
          case TriangleFeature::vertex:
            c.feature_key = tri[cp.index];
            c.feature_vertices = {tri[cp.index], tri[cp.index]};
            break;
        }
      }
      // Analytic planes (one-sided: they push towards their normal) join the list as features of
      // their own wall id, -1 - plane index, so that every history lookup below happens before any
      // slot of this sphere is rewritten.
      for (std::size_t ip = 0; ip < planes_.size(); ++ip) {
        const PlaneWall& plane = planes_[ip];
        if (!plane.enabled) continue;
        const double distance = (x - plane.point_m).dot(plane.normal);
        if (distance >= r || distance <= -r) continue;
        if (touching == max_touching_triangles) {
          ++dropped;
          continue;
        }
        TriangleTouch& c = touch[touching++];
        c.element = plane_element(static_cast<int>(ip));
        c.wall = static_cast<std::int32_t>(-1 - static_cast<std::int32_t>(ip));
        c.feature = plane_feature;
        c.feature_key = static_cast<std::uint32_t>(ip);
        c.feature_vertices = {0, 0};
        c.point = x - distance * plane.normal;
        c.normal = plane.normal;
        c.distance = distance;
        c.keep = true;
      }
      // Most spheres of a bed touch no wall: they leave here, before the per-contact scratch
      // arrays below are initialised (that set-up cost as much as the whole pair loop).
      if (touching == 0) {
        wall_slot_count_[s] = 0;
        sphere_force_[s] = f;
        sphere_torque_[s] = t;
        continue;
      }
      // One contact per touched surface feature (Hu et al.-style rules):
      //  - an edge touched through two triangles, or a vertex through several, counts once;
      //  - an edge or vertex belonging to a triangle that is touched on its face is dropped (on a
      //    flat or convex mesh it is the same contact seen from a neighbour);
      //  - contacts on one mesh whose normals differ by less than about 15 degrees are one contact
      //    with a faceted smooth surface (the curved barrel) and are merged; contacts in a real
      //    corner (the barrel-hopper crease, 35 degrees) stay separate.
      auto triangle_has_vertex = [&](const TriangleTouch& face, std::uint32_t v) {
        const auto& tri = walls_[face.wall].triangle(element_triangle_[face.element]);
        return tri[0] == v || tri[1] == v || tri[2] == v;
      };
      for (int i = 0; i < touching; ++i) {
        TriangleTouch& c = touch[i];
        if (c.feature == static_cast<std::uint8_t>(TriangleFeature::face)) continue;
        for (int j = 0; j < touching && c.keep; ++j) {
          if (j == i || touch[j].wall != c.wall) continue;
          const TriangleTouch& o = touch[j];
          if (o.feature == static_cast<std::uint8_t>(TriangleFeature::face)) {
            if (triangle_has_vertex(o, c.feature_vertices[0]) &&
                triangle_has_vertex(o, c.feature_vertices[1])) {
              c.keep = false;
            }
          } else if (o.feature == c.feature && o.feature_key == c.feature_key && j < i) {
            c.keep = false;  // the same edge or vertex reached through another triangle
          } else if (c.feature == static_cast<std::uint8_t>(TriangleFeature::vertex) &&
                     o.feature == static_cast<std::uint8_t>(TriangleFeature::edge) &&
                     (o.feature_vertices[0] == c.feature_key || o.feature_vertices[1] == c.feature_key)) {
            c.keep = false;
          }
        }
      }
      constexpr double same_surface_cos = 0.9659;  // cos 15 deg
      for (int i = 0; i < touching; ++i) {
        if (!touch[i].keep) continue;
        for (int j = i + 1; j < touching; ++j) {
          if (!touch[j].keep || touch[j].wall != touch[i].wall) continue;
          if (touch[i].normal.dot(touch[j].normal) <= same_surface_cos) continue;
          // One contact with the smooth surface the facets stand for: the deeper one, with the
          // overlap-weighted mean normal, so that the force turns continuously (radially on a
          // barrel) as a sphere crosses the crease between two facets.
          TriangleTouch& deep = touch[j].distance < touch[i].distance ? touch[j] : touch[i];
          TriangleTouch& shallow = &deep == &touch[i] ? touch[j] : touch[i];
          const Vec3 n =
              ((r - deep.distance) * deep.normal + (r - shallow.distance) * shallow.normal).normalized();
          deep.normal = n;
          deep.point = x - deep.distance * n;
          shallow.keep = false;
          if (!touch[i].keep) break;
        }
      }

      // History of last step's wall contacts of this sphere: exact feature first, then the same
      // mesh with a nearly equal normal (a sphere sliding from one triangle onto the next).
      const int old_count = wall_slot_count_[s];
      const WallContactSlot* old_slots = wall_slots_.data() + wall_slot_start_[s];
      bool old_used[slots] = {};
      auto take_history = [&](std::int32_t wall, std::uint8_t feature, std::uint32_t key, const Vec3& n,
                              bool exact) -> ContactHistory {
        for (int j = 0; j < old_count; ++j) {
          if (old_used[j] || old_slots[j].wall != wall) continue;
          const bool match = exact ? (old_slots[j].feature == feature && old_slots[j].feature_key == key)
                                   : old_slots[j].normal.dot(n) > same_surface_cos;
          if (match) {
            old_used[j] = true;
            return old_slots[j].history;
          }
        }
        return ContactHistory{};
      };

      int count = 0;
      auto add_wall_contact = [&](std::uint32_t element, std::int32_t wall, std::uint8_t feature,
                                  std::uint32_t key, const Vec3& n, double distance, const Vec3& point,
                                  const Vec3& wall_velocity, int material, const ContactHistory& history_in) {
        const double overlap = r - distance;
        const Vec3 arm = -(r - 0.5 * overlap) * n;
        const PairCoefficients& coeff = pair_table_(sphere_material_[s], material);
        ContactKinematics k;
        k.normal = n;
        k.relative_velocity = sphere_velocity_[s] + angular_velocity_[body].cross(arm) - wall_velocity;
        // A compliant wall takes part of the penetration (contact/wall_compliance.hpp, eq. 1).
        const CompliantWallOverlap split =
            hertz_overlap_behind_compliant_wall(overlap, coeff.effective_youngs_Pa, r, wall_compliance);
        k.overlap_m = split.hertz_overlap_m;
        if (split.rate_factor != 1.0)
          k.relative_velocity -= (1.0 - split.rate_factor) * k.relative_velocity.dot(n) * n;
        k.relative_angular_velocity = angular_velocity_[body];
        k.effective_radius_m = r;
        k.effective_mass_kg = mass_[body];
        if (has_clumps_ && body_num_spheres_[body] > 1)
          k.effective_mass_kg /= parallel_wall_contacts(s, body, n);
        k.rolling_inertia_kg_m2 = rolling_inertia_of(mass_[body], r);
        ContactHistory history = history_in;
        double normal_stiffness = 0.0;
        const ContactResult res = Normal::force(k, coeff, history, dt, normal_stiffness);
        const Vec3 rolling = Rolling::torque(k, coeff.rolling_friction, res.normal_force_N, normal_stiffness,
                                             history, dt, rolling_damping);
        f += res.force;
        t += arm.cross(res.force) + rolling;
        ++wall_contacts;
        if (count == slots) {
          ++dropped;  // applied to the sphere, but neither remembered nor booked on the wall
          return;
        }
        ++count;
        WallContactSlot& slot = new_slots.emplace_back();
        slot.element = element;
        slot.wall = wall;
        slot.feature = feature;
        slot.feature_key = key;
        slot.normal = n;
        slot.history = history;
        slot.force_on_wall_N = -res.force;
        slot.contact_point_m = point;
        // (2/5) k_n delta_c^2 in the Hertz spring, and C F_e^2 / 2 in the wall's.
        const double delta_c = split.hertz_overlap_m;
        const double k_n = (4.0 / 3.0) * coeff.effective_youngs_Pa * std::sqrt(r * delta_c);
        slot.elastic_energy_J =
            0.4 * k_n * delta_c * delta_c + 0.5 * wall_compliance * (k_n * delta_c) * (k_n * delta_c);
      };

      ContactHistory touch_history[max_touching_triangles];
      bool matched[max_touching_triangles] = {};
      for (int i = 0; i < touching; ++i) {
        if (!touch[i].keep) continue;
        const int before = static_cast<int>(std::count(old_used, old_used + slots, true));
        touch_history[i] =
            take_history(touch[i].wall, touch[i].feature, touch[i].feature_key, touch[i].normal, true);
        matched[i] = static_cast<int>(std::count(old_used, old_used + slots, true)) > before;
      }
      for (int i = 0; i < touching; ++i) {
        if (!touch[i].keep || matched[i]) continue;
        touch_history[i] =
            take_history(touch[i].wall, touch[i].feature, touch[i].feature_key, touch[i].normal, false);
      }
      for (int i = 0; i < touching; ++i) {
        if (!touch[i].keep) continue;
        Vec3 wall_velocity;
        int wall_material;
        if (touch[i].wall >= 0) {
          wall_velocity = walls_[touch[i].wall].velocity();
          wall_material = walls_[touch[i].wall].material();
        } else {
          const PlaneWall& plane = planes_[-1 - touch[i].wall];
          wall_velocity = plane.velocity;
          wall_material = plane.material;
        }
        add_wall_contact(touch[i].element, touch[i].wall, touch[i].feature, touch[i].feature_key,
                         touch[i].normal, touch[i].distance, touch[i].point, wall_velocity, wall_material,
                         touch_history[i]);
      }

      wall_slot_count_[s] = static_cast<std::uint8_t>(count);
      sphere_force_[s] = f;
      sphere_torque_[s] = t;
    }
  }
  join_blocks(block_wall_slots_, wall_slots_);
  index_wall_slots();
  stats_.wall_contacts = wall_contacts;
  stats_.dropped_wall_contacts += dropped;

  // ---- 3. per body: gravity, the sum of its spheres and their moments about the centre -------
  const auto num_bodies_i = static_cast<std::int64_t>(num_bodies());
  const Vec3 g = settings_.gravity_m_s2;
#pragma omp parallel for schedule(dynamic, 256) if (num_bodies_i > parallel_threshold)
  for (std::int64_t ib = 0; ib < num_bodies_i; ++ib) {
    const auto b = static_cast<std::size_t>(ib);
    const std::uint32_t first = body_first_sphere_[b];
    const std::uint32_t end = first + body_num_spheres_[b];
    Vec3 f = mass_[b] * g, t = Vec3::Zero();
    for (std::uint32_t s = first; s < end; ++s) {
      f += sphere_force_[s];
      t += sphere_torque_[s] + (sphere_position_[s] - position_[b]).cross(sphere_force_[s]);
    }
    force_[b] = f;
    torque_[b] = t;
  }
}

void Simulation::snapshot_body_wall_normals() {
  const std::size_t bodies = num_bodies();
  body_wall_start_.assign(bodies + 1, 0);
  for (std::size_t s = 0; s < num_spheres(); ++s)
    body_wall_start_[sphere_body_[s] + 1] += wall_slot_count_[s];
  std::partial_sum(body_wall_start_.begin(), body_wall_start_.end(), body_wall_start_.begin());
  body_wall_sphere_.resize(body_wall_start_.back());
  body_wall_normal_.resize(body_wall_start_.back());
  // Spheres are contiguous per body, so the slots in sphere order are in body order too.
  for (std::size_t s = 0; s < num_spheres(); ++s) {
    for (std::uint32_t i = wall_slot_start_[s]; i < wall_slot_start_[s + 1]; ++i) {
      body_wall_sphere_[i] = static_cast<std::uint32_t>(s);
      body_wall_normal_[i] = wall_slots_[i].normal;
    }
  }
}

void Simulation::accumulate_wall_loads(bool accumulate_impulses) {
  // Serial on purpose: the sums are then the same for any number of threads.
  std::fill(wall_force_.begin(), wall_force_.end(), Vec3::Zero());
  const double dt = settings_.time_step_s;
  for (const WallContactSlot& slot : wall_slots_) {  // in sphere order
    wall_force_[slot.element] += slot.force_on_wall_N;
    if (accumulate_impulses) {
      wall_impulse_[slot.element].impulse_N_s += dt * slot.force_on_wall_N;
      wall_impulse_[slot.element].moment_impulse_N_m_s +=
          dt * slot.contact_point_m.cross(slot.force_on_wall_N);
    }
  }
  if (accumulate_impulses) impulse_window_s_ += dt;
}

void Simulation::index_wall_slots() {
  wall_slot_start_.resize(wall_slot_count_.size() + 1);
  wall_slot_start_[0] = 0;
  for (std::size_t s = 0; s < wall_slot_count_.size(); ++s)
    wall_slot_start_[s + 1] = wall_slot_start_[s] + wall_slot_count_[s];
}

}  // namespace silo::dem
