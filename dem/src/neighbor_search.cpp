// Neighbour search: a cell grid with a Verlet skin. Spheres are binned by a counting sort, the
// bodies are periodically reordered in cell order (so that neighbours sit close in memory), pair
// and wall-candidate lists are built per sphere, and contact histories carry over by global id.
#include "silo/dem/simulation.hpp"

#include "thread_ranges.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace silo::dem {
void Simulation::setup_grid() {
  skin_ = settings_.skin_m > 0.0 ? settings_.skin_m : 0.4 * 2.0 * max_sphere_radius_;
  // A liquid bridge pulls until its rupture gap: a bridged pair must stay in the list that far
  // apart, so the skin is at least 1.25 times the longest rupture gap (the default is widened;
  // a skin set too short by hand is an error).
  double rupture = 0.0;
  for (std::size_t i = 0; i < interactions_.size(); ++i)
    if (interaction_set_[i]) rupture = std::max(rupture, rupture_distance_m(interactions_[i]));
  if (rupture > 0.0 && skin_ < 1.25 * rupture) {
    if (settings_.skin_m > 0.0)
      throw std::invalid_argument("the Verlet skin " + std::to_string(settings_.skin_m) +
                                  " m is shorter than 1.25 times the liquid bridges' rupture gap " +
                                  std::to_string(rupture) + " m");
    skin_ = 1.25 * rupture;
  }
  const double cutoff = 2.0 * max_sphere_radius_ + skin_;
  for (int d = 0; d < 3; ++d) {
    const double extent = settings_.domain_max_m[d] - settings_.domain_min_m[d];
    cells_[d] = std::max(1, static_cast<int>(std::floor(extent / cutoff)));
  }
  // A dense grid over a large, mostly empty box would cost more than it saves: coarsen it
  // uniformly until it has at most about two million cells.
  constexpr double max_cells = 2.0e6;
  while (static_cast<double>(cells_[0]) * cells_[1] * cells_[2] > max_cells) {
    for (int d = 0; d < 3; ++d) cells_[d] = std::max(1, (cells_[d] + 1) / 2);
  }
  for (int d = 0; d < 3; ++d) {
    const double extent = settings_.domain_max_m[d] - settings_.domain_min_m[d];
    cell_size_[d] = extent / cells_[d];
    inverse_cell_size_[d] = 1.0 / cell_size_[d];
  }
  walls_binned_ = false;
  grid_ready_ = true;
}

void Simulation::cell_coordinates(const Vec3& x, int& i, int& j, int& k) const {
  // Clamping keeps particles outside the box findable: it never separates two points that are
  // closer than a cell, so the 27-cell stencil still holds every neighbour.
  auto coord = [&](int d) {
    const double c = std::floor((x[d] - settings_.domain_min_m[d]) * inverse_cell_size_[d]);
    return static_cast<int>(std::clamp(c, 0.0, static_cast<double>(cells_[d] - 1)));
  };
  i = coord(0);
  j = coord(1);
  k = coord(2);
}

std::int64_t Simulation::cell_of(const Vec3& x) const {
  int i, j, k;
  cell_coordinates(x, i, j, k);
  return (static_cast<std::int64_t>(k) * cells_[1] + j) * cells_[0] + i;
}

void Simulation::rebuild_neighbor_lists() {
  if (!grid_ready_) setup_grid();
  if (!history_saved_) save_pair_history();
  if (settings_.reorder_every_rebuilds > 0 &&
      rebuilds_since_reorder_ % static_cast<std::uint64_t>(settings_.reorder_every_rebuilds) == 0) {
    reorder_bodies_by_cell();
  }
  ++rebuilds_since_reorder_;
  bin_spheres();
  build_pair_list();
  bin_wall_triangles();
  build_wall_candidates();
  sphere_position_at_build_ = sphere_position_;
  wall_displacement_since_build_ = 0.0;
  wall_enabled_at_build_.resize(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) wall_enabled_at_build_[w] = walls_[w].enabled();
  history_saved_ = false;
  lists_valid_ = true;
  ++stats_.rebuilds;
}

void Simulation::save_pair_history() {
  // CSR keyed by the smaller sphere id of each pair that carries history.
  const bool rolling = rolling_has_spring();
  auto has_history = [&](std::size_t p) {
    return pair_tangential_spring_[p].squaredNorm() > 0.0 ||
           (rolling && pair_rolling_spring_[p].squaredNorm() > 0.0) || pair_bridge_[p] != 0;
  };
  saved_start_.assign(next_sphere_id_ + 1, 0);
  std::size_t count = 0;
  for (std::size_t p = 0; p < pair_a_.size(); ++p) {
    if (!has_history(p)) continue;
    const GlobalId key = std::min(sphere_id_[pair_a_[p]], sphere_id_[pair_b_[p]]);
    ++saved_start_[key + 1];
    ++count;
  }
  std::partial_sum(saved_start_.begin(), saved_start_.end(), saved_start_.begin());
  saved_partner_.resize(count);
  saved_tangential_spring_.resize(count);
  saved_rolling_spring_.resize(rolling ? count : 0);
  saved_bridge_.resize(count);
  std::vector<std::uint32_t> fill(saved_start_.begin(), saved_start_.end() - 1);
  for (std::size_t p = 0; p < pair_a_.size(); ++p) {
    if (!has_history(p)) continue;
    const GlobalId ga = sphere_id_[pair_a_[p]], gb = sphere_id_[pair_b_[p]];
    const GlobalId key = std::min(ga, gb);
    const std::uint32_t slot = fill[key]++;
    saved_partner_[slot] = std::max(ga, gb);
    saved_tangential_spring_[slot] = pair_tangential_spring_[p];
    if (rolling) saved_rolling_spring_[slot] = pair_rolling_spring_[p];
    saved_bridge_[slot] = pair_bridge_[p];
  }
  history_saved_ = true;
}

void Simulation::reorder_bodies_by_cell() {
  const std::size_t n = num_bodies();
  if (n == 0) return;
  const std::size_t ncells = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  std::vector<std::uint32_t> start(ncells + 1, 0);
  std::vector<std::uint32_t> cell(n);
  for (std::size_t b = 0; b < n; ++b) {
    cell[b] = static_cast<std::uint32_t>(cell_of(position_[b]));
    ++start[cell[b] + 1];
  }
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<std::uint32_t> new_to_old(n);
  for (std::size_t b = 0; b < n; ++b) new_to_old[start[cell[b]]++] = static_cast<std::uint32_t>(b);
  bool identity = true;
  for (std::size_t b = 0; b < n && identity; ++b) identity = new_to_old[b] == b;
  if (!identity) apply_sphere_permutation(new_to_old);
}

void Simulation::bin_spheres() {
  const std::size_t n = num_spheres();
  const std::size_t ncells = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  cell_start_.assign(ncells + 1, 0);
  sphere_cell_.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    sphere_cell_[s] = static_cast<std::uint32_t>(cell_of(sphere_position_[s]));
    ++cell_start_[sphere_cell_[s] + 1];
  }
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  cell_spheres_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t s = 0; s < n; ++s) cell_spheres_[fill[sphere_cell_[s]]++] = static_cast<std::uint32_t>(s);
}

void Simulation::build_pair_list() {
  const std::size_t n = num_spheres();
  const int threads = omp_get_max_threads();
  const int blocks = work_blocks(n, threads);
  block_pairs_b_.resize(blocks);
  block_pairs_source_.resize(blocks);
  pair_start_.assign(n + 1, 0);
  constexpr std::uint32_t no_history = ~std::uint32_t{0};

  // Each block of first spheres a lists its pairs, in order; the counts go straight into
  // pair_start_[a + 1] (each a has one owner). The history of a pair is carried over from the
  // previous list by global id: here only its slot there is noted.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (blocks > 1)
  for (int block = 0; block < blocks; ++block) {
    const auto [begin, end] = block_range(n, blocks, block);
    auto& list_b = block_pairs_b_[block];
    auto& list_source = block_pairs_source_[block];
    list_b.clear();
    list_source.clear();
    for (std::size_t a = begin; a < end; ++a) {
      int ci, cj, ck;
      cell_coordinates(sphere_position_[a], ci, cj, ck);
      const Vec3 xa = sphere_position_[a];
      const double ra = sphere_radius_[a];
      const std::uint32_t body_a = sphere_body_[a];
      const GlobalId ga = sphere_id_[a];
      const std::size_t listed_before = list_b.size();
      for (int dk = -1; dk <= 1; ++dk) {
        const int k = ck + dk;
        if (k < 0 || k >= cells_[2]) continue;
        for (int dj = -1; dj <= 1; ++dj) {
          const int j = cj + dj;
          if (j < 0 || j >= cells_[1]) continue;
          // The three cells of a row along x are neighbours in the cell numbering, so their
          // spheres lie side by side in cell_spheres_: one run, in the same order as cell by cell.
          const std::size_t row = (static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0];
          const std::size_t c_first = row + static_cast<std::size_t>(std::max(ci - 1, 0));
          const std::size_t c_last = row + static_cast<std::size_t>(std::min(ci + 1, cells_[0] - 1));
          for (std::uint32_t q = cell_start_[c_first]; q < cell_start_[c_last + 1]; ++q) {
            const std::uint32_t b = cell_spheres_[q];
            if (b <= a || sphere_body_[b] == body_a) continue;
            const double reach = ra + sphere_radius_[b] + skin_;
            if ((sphere_position_[b] - xa).squaredNorm() >= reach * reach) continue;
            std::uint32_t source = no_history;
            const GlobalId gb = sphere_id_[b];
            const GlobalId key = std::min(ga, gb), partner = std::max(ga, gb);
            if (key + 1 < saved_start_.size()) {
              for (std::uint32_t o = saved_start_[key]; o < saved_start_[key + 1]; ++o) {
                if (saved_partner_[o] == partner) {
                  source = o;
                  break;
                }
              }
            }
            list_b.push_back(b);
            list_source.push_back(source);
          }
        }
      }
      pair_start_[a + 1] = static_cast<std::uint32_t>(list_b.size() - listed_before);
    }
  }
  std::partial_sum(pair_start_.begin(), pair_start_.end(), pair_start_.begin());
  const std::size_t total = pair_start_[n];
  pair_a_.resize(total);
  pair_b_.resize(total);
  const bool rolling = rolling_has_spring();
  pair_tangential_spring_.resize(total);
  pair_rolling_spring_.resize(rolling ? total : 0);
  pair_bridge_.resize(total);
  pair_load_.resize(total);
  // Each block writes its pairs at their place in the merged list.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (blocks > 1)
  for (int block = 0; block < blocks; ++block) {
    const auto [begin, end] = block_range(n, blocks, block);
    const auto& list_b = block_pairs_b_[block];
    const auto& list_source = block_pairs_source_[block];
    const std::size_t offset = pair_start_[begin];
    for (std::size_t a = begin; a < end; ++a) {
      for (std::uint32_t p = pair_start_[a]; p < pair_start_[a + 1]; ++p)
        pair_a_[p] = static_cast<std::uint32_t>(a);
    }
    for (std::size_t i = 0; i < list_b.size(); ++i) {
      pair_b_[offset + i] = list_b[i];
      const std::uint32_t source = list_source[i];
      pair_tangential_spring_[offset + i] =
          source == no_history ? Vec3(Vec3::Zero()) : saved_tangential_spring_[source];
      if (rolling)
        pair_rolling_spring_[offset + i] =
            source == no_history ? Vec3(Vec3::Zero()) : saved_rolling_spring_[source];
      pair_bridge_[offset + i] = source == no_history ? std::uint8_t{0} : saved_bridge_[source];
    }
  }

  // Reverse index (the pairs in which a sphere is b, in pair order): a counting sort by b, which
  // gives each pair its slot in pair_load_.
  reverse_start_.assign(n + 1, 0);
  for (std::size_t p = 0; p < total; ++p) ++reverse_start_[pair_b_[p] + 1];
  std::partial_sum(reverse_start_.begin(), reverse_start_.end(), reverse_start_.begin());
  pair_reverse_slot_.resize(total);
  reverse_fill_.assign(reverse_start_.begin(), reverse_start_.end() - 1);
  for (std::size_t p = 0; p < total; ++p) pair_reverse_slot_[p] = reverse_fill_[pair_b_[p]]++;

  stats_.pairs = total;
  if (has_clumps_) build_pair_groups();
}

void Simulation::build_pair_groups() {
  // Group the sphere pairs by the pair of bodies they join (two clumps can touch through several
  // sphere pairs at once), ordered by (smaller body, larger body, pair index): deterministic. Two
  // stable counting sorts, by the larger body and then by the smaller (least significant key
  // first), give that order in O(pairs + bodies), where a comparison sort took a tenth of a clump
  // deck's step.
  const std::size_t total = pair_a_.size();
  const std::size_t bodies = num_bodies();
  group_low_.resize(total);
  group_high_.resize(total);
  for (std::size_t p = 0; p < total; ++p) {
    const std::uint32_t ba = sphere_body_[pair_a_[p]], bb = sphere_body_[pair_b_[p]];
    group_low_[p] = std::min(ba, bb);
    group_high_[p] = std::max(ba, bb);
  }
  auto stable_counting_sort = [&](const std::vector<std::uint32_t>& key, const std::vector<std::uint32_t>& in,
                                  std::vector<std::uint32_t>& out) {
    group_count_.assign(bodies + 1, 0);
    for (const std::uint32_t p : in) ++group_count_[key[p] + 1];
    std::partial_sum(group_count_.begin(), group_count_.end(), group_count_.begin());
    out.resize(in.size());
    for (const std::uint32_t p : in) out[group_count_[key[p]]++] = p;
  };
  group_order_.resize(total);
  std::iota(group_order_.begin(), group_order_.end(), 0u);
  stable_counting_sort(group_high_, group_order_, pair_group_members_);
  stable_counting_sort(group_low_, pair_group_members_, group_order_);
  pair_group_members_.swap(group_order_);

  pair_group_of_.resize(total);
  pair_group_start_.clear();
  for (std::size_t i = 0; i < total; ++i) {
    const std::uint32_t p = pair_group_members_[i];
    if (i == 0 || group_low_[p] != group_low_[pair_group_members_[i - 1]] ||
        group_high_[p] != group_high_[pair_group_members_[i - 1]])
      pair_group_start_.push_back(static_cast<std::uint32_t>(i));
    pair_group_of_[p] = static_cast<std::uint32_t>(pair_group_start_.size() - 1);
  }
  pair_group_start_.push_back(static_cast<std::uint32_t>(total));
  pair_touch_normal_.assign(total, Vec3::Zero());
}

void Simulation::bin_wall_triangles() {
  std::vector<std::uint64_t> revision(walls_.size());
  for (std::size_t w = 0; w < walls_.size(); ++w) revision[w] = walls_[w].revision();
  if (walls_binned_ && revision == binned_wall_revision_) return;
  walls_binned_ = true;
  binned_wall_revision_ = std::move(revision);
  const std::size_t ncells = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];
  cell_triangle_start_.assign(ncells + 1, 0);
  cell_triangles_.clear();
  if (num_triangles_total_ == 0) return;
  const double margin = max_sphere_radius_ + skin_;
  // Two passes over the triangles' bounding boxes (grown by the reach of a sphere): count, fill.
  auto for_each_cell = [&](std::uint32_t e, auto&& visit) {
    const TriangleMeshWall& w = walls_[element_wall_[e]];
    const auto& tri = w.triangle(element_triangle_[e]);
    Vec3 lo = w.vertices()[tri[0]], hi = lo;
    for (int k = 1; k < 3; ++k) {
      lo = lo.cwiseMin(w.vertices()[tri[k]]);
      hi = hi.cwiseMax(w.vertices()[tri[k]]);
    }
    int i0, j0, k0, i1, j1, k1;
    cell_coordinates(lo - Vec3::Constant(margin), i0, j0, k0);
    cell_coordinates(hi + Vec3::Constant(margin), i1, j1, k1);
    for (int k = k0; k <= k1; ++k) {
      for (int j = j0; j <= j1; ++j) {
        for (int i = i0; i <= i1; ++i) {
          visit((static_cast<std::size_t>(k) * cells_[1] + j) * cells_[0] + i);
        }
      }
    }
  };
  for (std::uint32_t e = 0; e < num_triangles_total_; ++e) {
    if (!walls_[element_wall_[e]].enabled()) continue;
    for_each_cell(e, [&](std::size_t c) { ++cell_triangle_start_[c + 1]; });
  }
  std::partial_sum(cell_triangle_start_.begin(), cell_triangle_start_.end(), cell_triangle_start_.begin());
  cell_triangles_.resize(cell_triangle_start_.back());
  std::vector<std::uint32_t> fill(cell_triangle_start_.begin(), cell_triangle_start_.end() - 1);
  for (std::uint32_t e = 0; e < num_triangles_total_; ++e) {
    if (!walls_[element_wall_[e]].enabled()) continue;
    for_each_cell(e, [&](std::size_t c) { cell_triangles_[fill[c]++] = e; });
  }
}

void Simulation::build_wall_candidates() {
  const std::size_t n = num_spheres();
  candidate_start_.assign(n + 1, 0);
  candidate_element_.clear();
  if (cell_triangles_.empty()) {
    stats_.wall_candidates = 0;
    return;
  }
  const int threads = omp_get_max_threads();
  const int blocks = work_blocks(n, threads);
  block_candidates_.resize(blocks);
  // Blocks of spheres handed out as threads come free: the spheres at a wall cost the most.
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (blocks > 1)
  for (int block = 0; block < blocks; ++block) {
    const auto [begin, end] = block_range(n, blocks, block);
    auto& list = block_candidates_[block];
    list.clear();
    for (std::size_t s = begin; s < end; ++s) {
      const std::size_t c = sphere_cell_[s];
      const Vec3& x = sphere_position_[s];
      const double reach = sphere_radius_[s] + skin_;
      std::uint32_t count = 0;
      for (std::uint32_t q = cell_triangle_start_[c]; q < cell_triangle_start_[c + 1]; ++q) {
        const std::uint32_t e = cell_triangles_[q];
        const TriangleMeshWall& w = walls_[element_wall_[e]];
        const auto& tri = w.triangle(element_triangle_[e]);
        // Its plane out of reach: the triangle is too (the 1e-12 keeps the exact decision).
        if (std::abs(w.plane_distance(element_triangle_[e], x)) >= reach * (1.0 + 1e-12)) continue;
        const ClosestPoint cp =
            closest_point_on_triangle(x, w.vertices()[tri[0]], w.vertices()[tri[1]], w.vertices()[tri[2]]);
        if ((cp.point - x).squaredNorm() < reach * reach) {
          list.push_back(e);
          ++count;
        }
      }
      candidate_start_[s + 1] = count;
    }
  }
  std::partial_sum(candidate_start_.begin(), candidate_start_.end(), candidate_start_.begin());
  join_blocks(block_candidates_, candidate_element_);
  stats_.wall_candidates = candidate_element_.size();
}

}  // namespace silo::dem
