// Shared set-ups for the DEM physics tests.
#pragma once

#include "silo/dem/simulation.hpp"

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::dem::testing {

/// One row of cases/data/soybean_properties.csv (the study's Tables 1 and 2).
struct SoybeanRow {
  int moisture_pct;
  double d_mean_m, length_m, width_m, thickness_m;
  double poisson, youngs_Pa;
  double cor_pp, cor_pw, friction_pw, rolling_pw;
};

inline std::vector<SoybeanRow> soybean_properties() {
  std::ifstream in(std::string(SILO_SOURCE_DIR) + "/cases/data/soybean_properties.csv");
  if (!in) throw std::runtime_error("cannot open cases/data/soybean_properties.csv");
  std::vector<SoybeanRow> rows;
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<double> v;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) v.push_back(std::stod(cell));
    if (v.size() < 23) throw std::runtime_error("short row in soybean_properties.csv");
    // columns: moisture, L, sd, W, sd, T, sd, d_mean, sd, sphericity, sd, poisson, sd, E_MPa, sd,
    //          cor_pp, sd, cor_pw, sd, mu_pw, sd, mu_r_pw, sd
    rows.push_back({static_cast<int>(v[0]), v[7] * 1e-3, v[1] * 1e-3, v[3] * 1e-3, v[5] * 1e-3, v[11],
                    v[13] * 1e6, v[15], v[17], v[19], v[21]});
  }
  return rows;
}

inline MaterialProperties acrylic() { return {"PMMA", 1190.0, 3.3e9, 0.37}; }

/// A horizontal plane at z = 0 with normal +z.
inline PlaneWall floor_plane(int material) {
  PlaneWall p;
  p.name = "floor";
  p.point_m = Vec3::Zero();
  p.normal = Vec3::UnitZ();
  p.material = material;
  return p;
}

/// Flat square of side `side` at height z, split into 2 n^2 triangles, normal +z.
inline SurfaceTriangulation flat_square(double side, int n, double z = 0.0) {
  SurfaceTriangulation s;
  const double h = side / n;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) s.vertices.emplace_back(-0.5 * side + i * h, -0.5 * side + j * h, z);
  }
  auto id = [n](int i, int j) { return static_cast<std::uint32_t>(j * (n + 1) + i); };
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      s.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  }
  return s;
}

/// The inner surface of a vertical cylinder (normals towards the axis), open at both ends.
inline SurfaceTriangulation cylinder_inner_surface(double radius, double height, int segments, int rings) {
  SurfaceTriangulation s;
  for (int k = 0; k <= rings; ++k) {
    for (int i = 0; i < segments; ++i) {
      const double phi = 2.0 * pi * i / segments;
      s.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), height * k / rings);
    }
  }
  auto id = [segments](int i, int k) { return static_cast<std::uint32_t>(k * segments + (i % segments)); };
  for (int k = 0; k < rings; ++k) {
    for (int i = 0; i < segments; ++i) {
      // Counter-clockwise seen from the axis, so the normal points inwards.
      s.triangles.push_back({id(i, k), id(i, k + 1), id(i + 1, k)});
      s.triangles.push_back({id(i + 1, k), id(i, k + 1), id(i + 1, k + 1)});
    }
  }
  return s;
}

inline SimulationSettings small_box_settings(double dt, double half_extent = 0.2) {
  SimulationSettings s;
  s.time_step_s = dt;
  s.domain_min_m = Vec3::Constant(-half_extent);
  s.domain_max_m = Vec3::Constant(half_extent);
  return s;
}

/// Every body's id, position, velocity, angular momentum and angular velocity, then every wall
/// element's impulse and moment impulse: what two runs that claim to be the same must agree on bitwise.
inline std::vector<double> dynamic_state(const Simulation& sim) {
  std::vector<double> s;
  for (std::size_t b = 0; b < sim.num_bodies(); ++b) {
    s.push_back(static_cast<double>(sim.body_id(b)));
    for (const Vec3* v : {&sim.body_position(b), &sim.body_velocity(b), &sim.body_angular_momentum(b),
                          &sim.body_angular_velocity(b)})
      for (int i = 0; i < 3; ++i) s.push_back((*v)[i]);
  }
  for (const auto& e : sim.wall_impulses()) {
    for (int i = 0; i < 3; ++i) s.push_back(e.impulse_N_s[i]);
    for (int i = 0; i < 3; ++i) s.push_back(e.moment_impulse_N_m_s[i]);
  }
  return s;
}

}  // namespace silo::dem::testing
