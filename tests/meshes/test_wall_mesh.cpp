// The generated DEM wall mesh: exact polygonal area and volume, orientation, conformity, regions.
#include "silo/geometry/silo_geometry.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace {

using silo::dem::SurfaceTriangulation;
using silo::geometry::SiloGeometry;
using silo::geometry::WallMeshResolution;
using silo::geometry::WallRegion;

constexpr double pi = 3.14159265358979323846;

SiloGeometry with_orifice(double d_m) {
  SiloGeometry g;
  g.orifice_diameter_m = d_m;
  return g;
}

Eigen::Vector3d area_vector(const SurfaceTriangulation& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  const Eigen::Vector3d& a = m.vertices[tri[0]];
  return 0.5 * (m.vertices[tri[1]] - a).cross(m.vertices[tri[2]] - a);
}

Eigen::Vector3d centroid(const SurfaceTriangulation& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return (m.vertices[tri[0]] + m.vertices[tri[1]] + m.vertices[tri[2]]) / 3.0;
}

double total_area(const SurfaceTriangulation& m) {
  double area = 0.0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) area += area_vector(m, t).norm();
  return area;
}

/// Area of the inscribed polygonal prism (N faces of width 2 R sin(pi/N), height H) plus the polygonal
/// frustum (N isosceles trapezoids, parallel sides 2 r sin(pi/N), height sqrt(h_h^2 + ((R - r_o)
/// cos(pi/N))^2): the distance between the apothems r cos(pi/N) of the two rings).
double polygonal_area(const SiloGeometry& g, unsigned int segments) {
  const double N = segments;
  const double R = g.barrel_radius_m();
  const double r_o = g.orifice_radius_m();
  const double h = g.hopper_height_m();
  const double prism = N * 2.0 * R * std::sin(pi / N) * g.barrel_height_m;
  const double trapezoid_height = std::hypot(h, (R - r_o) * std::cos(pi / N));
  const double frustum = N * (R + r_o) * std::sin(pi / N) * trapezoid_height;
  return prism + frustum;
}

/// Volume of the polygonal prism plus the frustum of a pyramid, V = h / 3 (A1 + A2 + sqrt(A1 A2)),
/// with the regular N-gon's area A = N/2 r^2 sin(2 pi / N).
double polygonal_volume(const SiloGeometry& g, unsigned int segments) {
  const double N = segments;
  const auto polygon_area = [&](double r) { return 0.5 * N * r * r * std::sin(2.0 * pi / N); };
  const double A_R = polygon_area(g.barrel_radius_m());
  const double A_o = polygon_area(g.orifice_radius_m());
  return A_R * g.barrel_height_m + g.hopper_height_m() / 3.0 * (A_R + A_o + std::sqrt(A_R * A_o));
}

/// Volume enclosed by the open wall closed by flat lids at the orifice (z = 0) and the top, by the
/// divergence theorem V = (1/3) closed-integral x . n dA with outward normals. The wall's normals
/// point inwards, hence the minus sign. On the orifice lid x . n = -z = 0; on the top lid
/// x . n = top over the top polygon's area.
double enclosed_volume(const SurfaceTriangulation& m, const SiloGeometry& g, unsigned int segments) {
  double wall = 0.0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    // For a flat triangle, x . n is the same at every point: use a corner.
    wall -= m.vertices[m.triangles[t][0]].dot(area_vector(m, t));
  }
  const double N = segments;
  const double R = g.barrel_radius_m();
  const double top_lid = g.top_z_m() * 0.5 * N * R * R * std::sin(2.0 * pi / N);
  return (wall + top_lid) / 3.0;
}

TEST(WallMesh, AreaIsTheInscribedPolygonalPrismPlusFrustum) {
  for (const double d : {0.040, 0.050, 0.060}) {
    const SiloGeometry g = with_orifice(d);
    for (const unsigned int N : {3u, 8u, 64u, 201u}) {
      for (const double max_edge : {0.0, 0.004, 0.05}) {
        const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {N, max_edge});
        const double exact = polygonal_area(g, N);
        EXPECT_NEAR(total_area(m), exact, 1e-10 * exact) << "d " << d << " N " << N << " edge " << max_edge;
      }
    }
  }
}

TEST(WallMesh, AreaConvergesToTheSmoothSurfaceAtSecondOrder) {
  const SiloGeometry g;
  const double R = g.barrel_radius_m();
  const double r_o = g.orifice_radius_m();
  const double slant = std::hypot(R - r_o, g.hopper_height_m());
  const double smooth = 2.0 * pi * R * g.barrel_height_m + pi * (R + r_o) * slant;
  std::vector<double> errors;
  for (const unsigned int N : {16u, 32u, 64u, 128u, 256u}) {
    const double error = (smooth - total_area(silo::geometry::generate_wall_mesh(g, {N, 0.0}))) / smooth;
    // Inscribed polygons lose area: 1 - sin(x)/x <= x^2/6 on the barrel, and the frustum's trapezoid
    // height adds at most x^2/2, with x = pi / N.
    const double x = pi / N;
    EXPECT_GT(error, 0.0) << N;
    EXPECT_LT(error, 2.0 / 3.0 * x * x) << N;
    errors.push_back(error);
  }
  for (std::size_t i = 0; i + 1 < errors.size(); ++i) {
    EXPECT_NEAR(errors[i] / errors[i + 1], 4.0, 0.05) << "not second order at step " << i;
  }
}

TEST(WallMesh, EnclosedVolumeByTheDivergenceTheorem) {
  for (const double d : {0.040, 0.050, 0.060}) {
    const SiloGeometry g = with_orifice(d);
    for (const unsigned int N : {5u, 64u, 150u}) {
      const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {N, 0.0});
      const double exact = polygonal_volume(g, N);
      EXPECT_NEAR(enclosed_volume(m, g, N), exact, 1e-10 * exact) << "d " << d << " N " << N;
    }
    // Every polygon inscribed in a circle of radius r has c pi r^2 of its area, c = N sin(2 pi/N) /
    // (2 pi), so the polygonal silo holds exactly c times the smooth silo's inner_volume_below(top).
    const unsigned int N = 64;
    const double c = N * std::sin(2.0 * pi / N) / (2.0 * pi);
    const double smooth = g.inner_volume_below(g.top_z_m());
    const double polygonal = enclosed_volume(silo::geometry::generate_wall_mesh(g, {N, 0.0}), g, N);
    EXPECT_NEAR(polygonal / smooth, c, 1e-10);
  }
}

TEST(WallMesh, VerticesLieOnTheExactCircles) {
  const SiloGeometry g = with_orifice(0.050);
  const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {64, 0.0});
  for (const Eigen::Vector3d& v : m.vertices) {
    ASSERT_GE(v.z(), 0.0);
    ASSERT_LE(v.z(), g.top_z_m());
    EXPECT_NEAR(std::hypot(v.x(), v.y()), g.inner_radius_at(v.z()), 1e-15);
  }
}

TEST(WallMesh, NormalsPointIntoTheSilo) {
  for (const double d : {0.040, 0.060}) {
    const SiloGeometry g = with_orifice(d);
    const unsigned int N = 48;
    const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {N, 0.0});
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const Eigen::Vector3d n = area_vector(m, t).normalized();
      const Eigen::Vector3d c = centroid(m, t);
      ASSERT_LT(n.dot(Eigen::Vector3d(c.x(), c.y(), 0.0)), 0.0) << "triangle " << t << " faces outwards";
      // Within the polygon's facet tilt (half a segment) of the smooth wall's inward normal.
      const Eigen::Vector3d smooth = silo::geometry::inward_normal(g, silo::geometry::locate_on_wall(g, c));
      EXPECT_GT(n.dot(smooth), std::cos(pi / N) - 1e-12) << "triangle " << t;
      if (m.region[t] == static_cast<int>(WallRegion::hopper)) {
        EXPECT_GT(n.z(), 0.0);
      }
    }
  }
}

TEST(WallMesh, ConformingWithOpenOrificeAndTopRings) {
  const SiloGeometry g = with_orifice(0.040);
  const unsigned int N = 32;
  const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {N, 0.0});
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& t : m.triangles) {
    for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
  }
  std::size_t boundary_edges = 0;
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "directed edge used twice: inconsistent orientation";
    const bool has_twin = directed.count({edge.second, edge.first}) == 1;
    if (has_twin) continue;  // interior: shared with opposite orientation by exactly two triangles
    ++boundary_edges;
    const double z0 = m.vertices[edge.first].z();
    const double z1 = m.vertices[edge.second].z();
    const bool on_orifice = z0 == 0.0 && z1 == 0.0;
    const bool on_top = z0 == g.top_z_m() && z1 == g.top_z_m();
    EXPECT_TRUE(on_orifice || on_top) << "boundary edge at z " << z0 << ", " << z1;
  }
  EXPECT_EQ(boundary_edges, 2u * N);  // the orifice ring and the top ring, nothing else

  // Every vertex is used; the two boundary rings hold N vertices each.
  std::vector<int> used(m.vertices.size(), 0);
  for (const auto& t : m.triangles) {
    for (const std::uint32_t v : t) used[v] = 1;
  }
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0);
  EXPECT_EQ(std::count_if(m.vertices.begin(), m.vertices.end(), [](const auto& v) { return v.z() == 0.0; }),
            static_cast<std::ptrdiff_t>(N));
}

TEST(WallMesh, TransitionRingIsSharedAndRegionsMatchHeights) {
  for (const double d : {0.040, 0.050, 0.060}) {
    const SiloGeometry g = with_orifice(d);
    const unsigned int N = 64;
    const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {N, 0.0});
    const double z_t = g.transition_z_m();
    ASSERT_EQ(m.region.size(), m.triangles.size());
    // The names follow WallRegion: region_names[region[t]] is the triangle's region.
    ASSERT_EQ(m.region_names.size(), 2u);
    EXPECT_EQ(m.region_names[static_cast<std::size_t>(WallRegion::barrel)], "barrel");
    EXPECT_EQ(m.region_names[static_cast<std::size_t>(WallRegion::hopper)], "hopper");

    std::set<std::uint32_t> ring;
    for (std::uint32_t v = 0; v < m.vertices.size(); ++v) {
      if (std::abs(m.vertices[v].z() - z_t) < 1e-15) ring.insert(v);
    }
    EXPECT_EQ(ring.size(), N);
    std::set<std::uint32_t> touched_by_hopper;
    std::set<std::uint32_t> touched_by_barrel;
    std::size_t hopper_triangles = 0;
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const bool hopper = m.region[t] == static_cast<int>(WallRegion::hopper);
      ASSERT_TRUE(hopper || m.region[t] == static_cast<int>(WallRegion::barrel));
      hopper_triangles += hopper ? 1 : 0;
      for (const std::uint32_t v : m.triangles[t]) {
        const double z = m.vertices[v].z();
        if (hopper) {
          EXPECT_LE(z, z_t + 1e-15);
        } else {
          EXPECT_GE(z, z_t - 1e-15);
        }
        if (ring.count(v) != 0) (hopper ? touched_by_hopper : touched_by_barrel).insert(v);
      }
      // The tag agrees with the purely geometric wall identity of the triangle's centroid.
      const auto location = silo::geometry::locate_on_wall(g, centroid(m, t));
      EXPECT_EQ(static_cast<int>(location.region), m.region[t]) << "triangle " << t;
    }
    EXPECT_EQ(touched_by_hopper, ring);
    EXPECT_EQ(touched_by_barrel, ring);
    EXPECT_GT(hopper_triangles, 0u);
    EXPECT_EQ(hopper_triangles % (2 * N), 0u);  // whole bands of 2 N triangles
  }
}

TEST(WallMesh, TrianglesAreWellShaped) {
  for (const double d : {0.040, 0.060}) {
    const SiloGeometry g = with_orifice(d);
    const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {64, 0.0});
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      std::vector<double> edges;
      for (int e = 0; e < 3; ++e) {
        edges.push_back((m.vertices[tri[(e + 1) % 3]] - m.vertices[tri[e]]).norm());
      }
      std::sort(edges.begin(), edges.end());
      // Two legs (meridional and circumferential) of near-equal length; the hypotenuse ~ sqrt(2).
      EXPECT_LT(edges[1] / edges[0], 1.25) << "triangle " << t;
      EXPECT_LT(edges[2] / edges[0], 1.8) << "triangle " << t;
    }
  }
}

TEST(WallMesh, MaxMeridionalEdgeIsHonoured) {
  const SiloGeometry g;
  const double max_edge = 0.005;
  const unsigned int N = 16;  // coarse circumferentially: the cap, not the chord, sets the spacing
  const SurfaceTriangulation m = silo::geometry::generate_wall_mesh(g, {N, max_edge});
  // Ring k holds vertices k N .. k N + N - 1: meridional edges join vertex v and v + N.
  const std::size_t rings = m.vertices.size() / N;
  EXPECT_GE(rings - 1,
            static_cast<std::size_t>(std::ceil((g.barrel_height_m + g.hopper_slant_length_m()) / max_edge)));
  for (std::size_t v = 0; v + N < m.vertices.size(); ++v) {
    EXPECT_LE((m.vertices[v + N] - m.vertices[v]).norm(), max_edge * (1 + 1e-12)) << v;
  }
}

TEST(WallMesh, RejectsBadInput) {
  EXPECT_THROW(silo::geometry::generate_wall_mesh(SiloGeometry{}, {2, 0.0}), std::invalid_argument);
  EXPECT_THROW(silo::geometry::generate_wall_mesh(SiloGeometry{}, {64, -0.01}), std::invalid_argument);
  EXPECT_THROW(silo::geometry::generate_wall_mesh(with_orifice(0.2), {64, 0.0}), std::invalid_argument);
}

TEST(GateMesh, SquarePlateUnderTheOrificeFacingUp) {
  const SiloGeometry g = with_orifice(0.050);
  const double z = -0.002;
  const SurfaceTriangulation gate = silo::geometry::generate_gate_mesh(g, z);
  ASSERT_GE(gate.triangles.size(), 2u);
  double area = 0.0;
  Eigen::Vector3d weighted_centre = Eigen::Vector3d::Zero();
  for (std::size_t t = 0; t < gate.triangles.size(); ++t) {
    const Eigen::Vector3d a = area_vector(gate, t);
    EXPECT_GT(a.z(), 0.0);
    EXPECT_NEAR(a.normalized().z(), 1.0, 1e-15);
    area += a.norm();
    weighted_centre += a.norm() * centroid(gate, t);
  }
  EXPECT_NEAR(area, std::pow(1.5 * 0.050, 2), 1e-15);
  EXPECT_NEAR((weighted_centre / area - Eigen::Vector3d(0, 0, z)).norm(), 0.0, 1e-15);
  for (const Eigen::Vector3d& v : gate.vertices) {
    EXPECT_DOUBLE_EQ(v.z(), z);
    EXPECT_NEAR(std::max(std::abs(v.x()), std::abs(v.y())), 0.75 * 0.050, 1e-15);
  }
  // The plate covers the orifice: its inscribed circle is wider than the orifice.
  EXPECT_GT(0.75 * 0.050, g.orifice_radius_m());
}

}  // namespace
