#include "silo/geometry/wall_mesh.hpp"

#include "silo/dem/types.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace silo::geometry {

namespace {

/// One ring of vertices: its height and radius.
struct Ring {
  double z_m;
  double radius_m;
};

/// Number of intervals that splits `length` into pieces near `target` (at least one).
std::size_t intervals_near(double length, double target) {
  return static_cast<std::size_t>(std::max(1.0, std::round(length / target)));
}

/// Number of intervals that splits `length` into pieces of at most `max_length` (at least one).
std::size_t intervals_at_most(double length, double max_length) {
  // The small relative slack keeps an exact multiple (0.5 m in 0.01 m steps) from gaining an interval.
  return static_cast<std::size_t>(std::max(1.0, std::ceil(length / max_length * (1.0 - 1e-12))));
}

/// The rings from the orifice (first) to the top (last); the transition ring appears once.
std::vector<Ring> ring_positions(const SiloGeometry& g, const WallMeshResolution& resolution) {
  const double N = static_cast<double>(resolution.circumferential_segments);
  const double r_o = g.orifice_radius_m();
  const double R = g.barrel_radius_m();
  const double z_t = g.transition_z_m();
  const double H = g.barrel_height_m;
  const double cos_alpha = std::cos(g.hopper_angle_to_horizontal_rad());
  // Chord of one segment at radius r: 2 r sin(pi / N).
  const double sin_half_segment = std::sin(silo::dem::pi / N);

  std::size_t hopper_intervals = 0;
  std::size_t barrel_intervals = 0;
  bool graded_hopper = false;
  double ratio = 1.0;  // r_{i+1} / r_i on a graded hopper
  if (resolution.max_meridional_edge_m > 0.0) {
    hopper_intervals = intervals_at_most(g.hopper_slant_length_m(), resolution.max_meridional_edge_m);
    barrel_intervals = intervals_at_most(H, resolution.max_meridional_edge_m);
  } else {
    // Meridional leg = chord at the band's mean radius: (r_{i+1} - r_i) / cos(alpha) =
    // sin(pi/N) (r_i + r_{i+1}), which fixes the ratio q = r_{i+1} / r_i =
    // (1 + k cos alpha) / (1 - k cos alpha), k = sin(pi/N). Then round the number of bands and
    // spread them geometrically so that the last ring lands on R exactly.
    const double k = sin_half_segment * cos_alpha;
    const double q = (1.0 + k) / (1.0 - k);
    hopper_intervals = intervals_near(std::log(R / r_o), std::log(q));
    barrel_intervals = intervals_near(H, 2.0 * R * sin_half_segment);
    graded_hopper = true;
    ratio = std::pow(R / r_o, 1.0 / static_cast<double>(hopper_intervals));
  }

  const double ring_count = static_cast<double>(hopper_intervals + barrel_intervals + 1);
  if (ring_count * N > static_cast<double>(std::numeric_limits<std::uint32_t>::max())) {
    throw std::invalid_argument(
        "generate_wall_mesh: too many vertices for 32-bit indices; "
        "raise max_meridional_edge_m or lower circumferential_segments");
  }

  std::vector<Ring> rings;
  rings.reserve(hopper_intervals + barrel_intervals + 1);
  for (std::size_t i = 0; i < hopper_intervals; ++i) {
    const double fraction = static_cast<double>(i) / static_cast<double>(hopper_intervals);
    const double r =
        graded_hopper ? r_o * std::pow(ratio, static_cast<double>(i)) : r_o + fraction * (R - r_o);
    // z from r along the straight meridian, so that each vertex lies on the exact cone.
    rings.push_back({z_t * (r - r_o) / (R - r_o), r});
  }
  for (std::size_t i = 0; i <= barrel_intervals; ++i) {
    const double fraction = static_cast<double>(i) / static_cast<double>(barrel_intervals);
    // The first barrel ring is the transition ring, shared with the cone; the last is the top.
    rings.push_back({i == barrel_intervals ? g.top_z_m() : z_t + fraction * H, R});
  }
  return rings;
}

}  // namespace

silo::dem::SurfaceTriangulation generate_wall_mesh(const SiloGeometry& g,
                                                   const WallMeshResolution& resolution) {
  validate(g);
  if (resolution.circumferential_segments < 3) {
    std::ostringstream message;
    message << "generate_wall_mesh: circumferential_segments (" << resolution.circumferential_segments
            << ") must be at least 3";
    throw std::invalid_argument(message.str());
  }
  if (!(std::isfinite(resolution.max_meridional_edge_m) && resolution.max_meridional_edge_m >= 0.0)) {
    std::ostringstream message;
    message << "generate_wall_mesh: max_meridional_edge_m (" << resolution.max_meridional_edge_m
            << " m) must be finite and not negative (0: automatic)";
    throw std::invalid_argument(message.str());
  }

  const std::vector<Ring> rings = ring_positions(g, resolution);
  const std::uint32_t N = resolution.circumferential_segments;
  const std::uint32_t ring_count = static_cast<std::uint32_t>(rings.size());
  const double z_t = g.transition_z_m();

  silo::dem::SurfaceTriangulation mesh;
  mesh.vertices.reserve(std::size_t{ring_count} * N);
  for (const Ring& ring : rings) {
    for (std::uint32_t j = 0; j < N; ++j) {
      const double theta = 2.0 * silo::dem::pi * static_cast<double>(j) / static_cast<double>(N);
      mesh.vertices.emplace_back(ring.radius_m * std::cos(theta), ring.radius_m * std::sin(theta), ring.z_m);
    }
  }

  const std::size_t triangle_count = 2 * std::size_t{ring_count - 1} * N;
  mesh.triangles.reserve(triangle_count);
  mesh.region.reserve(triangle_count);
  for (std::uint32_t band = 0; band + 1 < ring_count; ++band) {
    // Bands whose lower ring is below the transition are on the cone.
    const int region =
        rings[band].z_m < z_t ? static_cast<int>(WallRegion::hopper) : static_cast<int>(WallRegion::barrel);
    for (std::uint32_t j = 0; j < N; ++j) {
      const std::uint32_t j_next = (j + 1) % N;
      const std::uint32_t lower = band * N + j;            // (band, j)
      const std::uint32_t lower_next = band * N + j_next;  // (band, j + 1)
      const std::uint32_t upper = (band + 1) * N + j;      // (band + 1, j)
      const std::uint32_t upper_next = (band + 1) * N + j_next;
      // lower -> lower_next -> upper_next -> upper runs counter-clockwise seen from OUTSIDE (theta
      // grows from +x to +y, then up); the reverse order puts the normal towards the axis.
      mesh.triangles.push_back({lower, upper, upper_next});
      mesh.triangles.push_back({lower, upper_next, lower_next});
      mesh.region.push_back(region);
      mesh.region.push_back(region);
    }
  }
  // The names of the tags, indexed as WallRegion.
  mesh.region_names.resize(2);
  mesh.region_names[static_cast<std::size_t>(WallRegion::barrel)] = "barrel";
  mesh.region_names[static_cast<std::size_t>(WallRegion::hopper)] = "hopper";
  return mesh;
}

silo::dem::SurfaceTriangulation generate_gate_mesh(const SiloGeometry& g, double z_m) {
  validate(g);
  if (!std::isfinite(z_m)) throw std::invalid_argument("generate_gate_mesh: z_m must be finite");
  const double half_side = 0.75 * g.orifice_diameter_m;  // side 1.5 d_o: covers the orifice
  silo::dem::SurfaceTriangulation gate;
  gate.vertices = {{-half_side, -half_side, z_m},
                   {half_side, -half_side, z_m},
                   {half_side, half_side, z_m},
                   {-half_side, half_side, z_m}};
  // Counter-clockwise seen from above: normal +z, towards the material resting on the gate.
  gate.triangles = {{0, 1, 2}, {0, 2, 3}};
  return gate;
}

std::size_t assign_wall_regions(silo::dem::SurfaceTriangulation& surface, const SiloGeometry& geometry) {
  const auto centroid_region = [&](std::size_t t) {
    const auto& tri = surface.triangles[t];
    const Eigen::Vector3d c =
        (surface.vertices[tri[0]] + surface.vertices[tri[1]] + surface.vertices[tri[2]]) / 3.0;
    return static_cast<int>(locate_on_wall(geometry, c).region);
  };
  std::size_t disagreeing = 0;
  if (surface.region.empty()) {
    surface.region.resize(surface.triangles.size());
    for (std::size_t t = 0; t < surface.triangles.size(); ++t) surface.region[t] = centroid_region(t);
  } else {
    // The file's names, in its own order, onto WallRegion.
    std::vector<int> wall_region(surface.region_names.size(), -1);
    for (std::size_t k = 0; k < surface.region_names.size(); ++k) {
      std::string name = surface.region_names[k];
      std::transform(name.begin(), name.end(), name.begin(),
                     [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
      if (name == "barrel") wall_region[k] = static_cast<int>(WallRegion::barrel);
      if (name == "hopper") wall_region[k] = static_cast<int>(WallRegion::hopper);
    }
    for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
      const int tag = surface.region[t];
      if (tag < 0 || static_cast<std::size_t>(tag) >= wall_region.size() ||
          wall_region[static_cast<std::size_t>(tag)] < 0) {
        const std::string name = tag >= 0 && static_cast<std::size_t>(tag) < surface.region_names.size()
                                     ? surface.region_names[static_cast<std::size_t>(tag)]
                                     : std::to_string(tag);
        throw std::invalid_argument("wall region '" + name + "' (triangle " + std::to_string(t + 1) +
                                    ") is neither 'barrel' nor 'hopper': name the wall's regions so");
      }
      surface.region[t] = wall_region[static_cast<std::size_t>(tag)];
      if (surface.region[t] != centroid_region(t)) ++disagreeing;
    }
  }
  surface.region_names = {"barrel", "hopper"};
  return disagreeing;
}

}  // namespace silo::geometry
