#include "silo/dem/instruments.hpp"

#include "silo/dem/checkpoint.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <unordered_map>
#include <utility>

namespace silo::dem {

WallPatchGauge::WallPatchGauge(std::string name, const Simulation& sim, int wall,
                               std::vector<std::size_t> triangles)
    : name_(std::move(name)), wall_(wall), triangles_(std::move(triangles)) {
  if (triangles_.empty()) throw std::invalid_argument("WallPatchGauge '" + name_ + "': no triangles");
  const TriangleMeshWall& mesh = sim.wall(wall_);
  for (const std::size_t t : triangles_) {
    if (t >= mesh.num_triangles())
      throw std::invalid_argument("WallPatchGauge '" + name_ + "': triangle index out of range");
    area_m2_ += mesh.area(t);
  }
  start(sim);
}

Vec3 WallPatchGauge::summed_impulse(const Simulation& sim, std::vector<Vec3>* per_triangle) const {
  Vec3 sum = Vec3::Zero();
  for (std::size_t k = 0; k < triangles_.size(); ++k) {
    const Vec3& impulse = sim.wall_impulses()[sim.wall_element(wall_, triangles_[k])].impulse_N_s;
    if (per_triangle != nullptr) (*per_triangle)[k] = impulse;
    sum += impulse;
  }
  return sum;
}

void WallPatchGauge::start(const Simulation& sim) {
  last_impulse_.assign(triangles_.size(), Vec3::Zero());
  summed_impulse(sim, &last_impulse_);
  last_time_s_ = sim.time_s();
}

WallPatchGauge::Reading WallPatchGauge::read(const Simulation& sim) {
  // The wall impulses are sums since their last reset: the interval's impulse is the difference, per
  // triangle (a reset between two readings would show as a negative jump, so it is guarded against).
  const TriangleMeshWall& mesh = sim.wall(wall_);
  std::vector<Vec3> now(triangles_.size());
  summed_impulse(sim, &now);
  Reading r;
  r.interval_s = sim.time_s() - last_time_s_;
  if (r.interval_s > 0.0) {
    double normal = 0.0;
    Vec3 tangential = Vec3::Zero();
    for (std::size_t k = 0; k < triangles_.size(); ++k) {
      Vec3 delta = now[k] - last_impulse_[k];
      if (sim.wall_impulse_window_s() < r.interval_s) delta = now[k];  // reset inside the interval
      // The face normal points into the silo, towards the particles: they push along -n.
      const Vec3& n = mesh.face_normal(triangles_[k]);
      const double dn = -delta.dot(n);
      normal += dn;
      tangential += delta + dn * n;
    }
    r.normal_Pa = normal / (r.interval_s * area_m2_);
    r.shear_Pa = tangential.norm() / (r.interval_s * area_m2_);
  }
  last_impulse_ = std::move(now);
  last_time_s_ = sim.time_s();
  return r;
}

WallBandProfile::WallBandProfile(const Simulation& sim, int wall, std::vector<double> band_edges_m)
    : wall_(wall), edges_(std::move(band_edges_m)) {
  if (edges_.size() < 2) throw std::invalid_argument("WallBandProfile: fewer than two band edges");
  for (std::size_t i = 1; i < edges_.size(); ++i)
    if (!(edges_[i] > edges_[i - 1]))
      throw std::invalid_argument("WallBandProfile: band edges must increase");
  const TriangleMeshWall& mesh = sim.wall(wall_);
  band_of_triangle_.assign(mesh.num_triangles(), -1);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const double z = mesh.centroid(t).z();
    if (z < edges_.front() || z >= edges_.back()) continue;
    const auto upper = std::upper_bound(edges_.begin(), edges_.end(), z);
    band_of_triangle_[t] = static_cast<int>(upper - edges_.begin()) - 1;
  }
  start(sim);
}

void WallBandProfile::start(const Simulation& sim) {
  const TriangleMeshWall& mesh = sim.wall(wall_);
  start_impulse_.resize(mesh.num_triangles());
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t)
    start_impulse_[t] = sim.wall_impulses()[sim.wall_element(wall_, t)].impulse_N_s;
  start_time_s_ = sim.time_s();
}

std::vector<WallBandProfile::Band> WallBandProfile::read(const Simulation& sim) const {
  const TriangleMeshWall& mesh = sim.wall(wall_);
  std::vector<Band> bands(edges_.size() - 1);
  for (std::size_t k = 0; k < bands.size(); ++k) {
    bands[k].z_bottom_m = edges_[k];
    bands[k].z_top_m = edges_[k + 1];
  }
  const double interval = sim.time_s() - start_time_s_;
  std::vector<double> normal(bands.size(), 0.0), shear(bands.size(), 0.0), force_z(bands.size(), 0.0);
  for (std::size_t t = 0; t < mesh.num_triangles(); ++t) {
    const int k = band_of_triangle_[t];
    if (k < 0) continue;
    const auto band = static_cast<std::size_t>(k);
    bands[band].area_m2 += mesh.area(t);
    if (!(interval > 0.0)) continue;
    const Vec3 force =
        (sim.wall_impulses()[sim.wall_element(wall_, t)].impulse_N_s - start_impulse_[t]) / interval;
    // The face normal points towards the particles: they push along -n.
    const Vec3& n = mesh.face_normal(t);
    normal[band] += -force.dot(n);
    // The downward meridian: -z projected onto the wall's tangent plane (on a vertical or conical
    // wall of revolution this is the meridian; a horizontal triangle has none and adds no shear).
    const Vec3 down = -Vec3::UnitZ() + n.z() * n;
    const double length = down.norm();
    if (length > 1e-12) shear[band] += force.dot(down / length);
    force_z[band] += force.z();
  }
  for (std::size_t k = 0; k < bands.size(); ++k) {
    if (bands[k].area_m2 > 0.0) {
      bands[k].normal_Pa = normal[k] / bands[k].area_m2;
      bands[k].shear_down_Pa = shear[k] / bands[k].area_m2;
    }
    bands[k].force_z_N = force_z[k];
  }
  return bands;
}

double bed_surface_height_m(const Simulation& sim, double cell_m, double z_min_m) {
  if (!(cell_m > 0.0)) throw std::invalid_argument("bed_surface_height_m: the cell must be positive");
  std::map<std::pair<long, long>, double> highest;
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) {
    const Vec3& x = sim.body_position(b);
    if (x.z() < z_min_m) continue;
    const double top = x.z() + sim.shape(sim.body_shape(b)).bounding_radius_m;
    const std::pair<long, long> cell{std::lround(std::floor(x.x() / cell_m)),
                                     std::lround(std::floor(x.y() / cell_m))};
    const auto [it, inserted] = highest.emplace(cell, top);
    if (!inserted) it->second = std::max(it->second, top);
  }
  if (highest.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [cell, top] : highest) sum += top;
  return sum / static_cast<double>(highest.size());
}

MarkerLayer::MarkerLayer(const Simulation& sim, const Settings& settings) : settings_(settings) {
  if (!(settings.z_max_m > settings.z_min_m) || !(settings.diameter_m > 0.0) ||
      !(settings.wall_radius_m > 0.0))
    throw std::invalid_argument("MarkerLayer: empty band or non-positive size");
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) {
    const Vec3& x = sim.body_position(b);
    if (x.z() < settings.z_min_m || x.z() > settings.z_max_m) continue;
    const double r = std::hypot(x.x(), x.y());
    if (r >= settings.wall_radius_m - settings.diameter_m)
      markers_.push_back({sim.body_id(b), x.z(), true});
    else if (r <= settings.diameter_m)
      markers_.push_back({sim.body_id(b), x.z(), false});
    ++result_.n_tagged;
  }
  t0_ = sim.time_s();
}

double MarkerLayer::Result::mfi_standard_error() const {
  if (n_wall < 2 || n_center < 2 || !(v_center_m_s > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  const double index = mfi();
  return std::sqrt(v_wall_sd_m_s * v_wall_sd_m_s / static_cast<double>(n_wall) +
                   index * index * v_center_sd_m_s * v_center_sd_m_s / static_cast<double>(n_center)) /
         v_center_m_s;
}

void MarkerLayer::update(const Simulation& sim) {
  if (result_.window_closed) return;
  const double t = sim.time_s() - t0_;
  if (!(t > 0.0)) return;
  std::unordered_map<GlobalId, std::size_t> index;
  index.reserve(sim.num_bodies());
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) index.emplace(sim.body_id(b), b);
  double descent_wall = 0.0, descent_center = 0.0;
  double squares_wall = 0.0, squares_center = 0.0;  // of the descents, for the classes' spread
  std::size_t n_wall = 0, n_center = 0;
  bool reached_end = false;
  for (const Marker& m : markers_) {
    const auto it = index.find(m.id);
    if (it == index.end()) {
      reached_end = true;  // already discharged
      continue;
    }
    const double z = sim.body_position(it->second).z();
    if (z < settings_.end_z_m) reached_end = true;
    const double descent = m.z0 - z;
    (m.at_wall ? descent_wall : descent_center) += descent;
    (m.at_wall ? squares_wall : squares_center) += descent * descent;
    ++(m.at_wall ? n_wall : n_center);
  }
  // Sample sd of the markers' mean velocities (descent / t), from the sums of the descents.
  const auto sample_sd = [t](double sum, double squares, std::size_t n) {
    if (n < 2) return std::numeric_limits<double>::quiet_NaN();
    const double k = static_cast<double>(n);
    return std::sqrt(std::max(0.0, (squares - sum * sum / k) / (k - 1.0))) / t;
  };
  result_.n_wall = n_wall;
  result_.n_center = n_center;
  result_.v_wall_m_s = n_wall > 0 ? descent_wall / static_cast<double>(n_wall) / t : 0.0;
  result_.v_center_m_s = n_center > 0 ? descent_center / static_cast<double>(n_center) / t : 0.0;
  result_.v_wall_sd_m_s = sample_sd(descent_wall, squares_wall, n_wall);
  result_.v_center_sd_m_s = sample_sd(descent_center, squares_center, n_center);
  result_.window_s = t;
  result_.window_closed = reached_end;
}

// ---- checkpoints -------------------------------------------------------------------------------

void WallPatchGauge::save_state(CheckpointWriter& out) const {
  out.section("wall gauge " + name_);
  out.array(last_impulse_);
  out.value(last_time_s_);
}

void WallPatchGauge::load_state(CheckpointReader& in) {
  in.section("wall gauge " + name_);
  std::vector<Vec3> last;
  in.array(last);
  in.expect(last.size() == last_impulse_.size(), "gauge " + name_ + " covers another patch");
  last_impulse_ = std::move(last);
  in.value(last_time_s_);
}

void WallBandProfile::save_state(CheckpointWriter& out) const {
  out.section("wall band profile");
  out.array(start_impulse_);
  out.value(start_time_s_);
}

void WallBandProfile::load_state(CheckpointReader& in) {
  in.section("wall band profile");
  std::vector<Vec3> start;
  in.array(start);
  in.expect(start.size() == start_impulse_.size(), "the profile covers another wall");
  start_impulse_ = std::move(start);
  in.value(start_time_s_);
}

void MarkerLayer::save_state(CheckpointWriter& out) const {
  out.section("marker layer");
  out.value(settings_);
  out.array(markers_);
  out.value(t0_);
  out.value(result_);
}

MarkerLayer MarkerLayer::load(CheckpointReader& in) {
  in.section("marker layer");
  MarkerLayer layer;
  in.value(layer.settings_);
  in.array(layer.markers_);
  in.value(layer.t0_);
  in.value(layer.result_);
  return layer;
}

}  // namespace silo::dem
