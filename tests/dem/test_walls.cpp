// Triangle-mesh walls: closest-point features, one contact per touched surface (no double counting
// where triangles share an edge or a vertex), moving walls, and exact impulse bookkeeping.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

namespace silo::dem {
namespace {

using testing::acrylic;
using testing::floor_plane;
using testing::small_box_settings;

TEST(ClosestPoint, FeatureAndDistanceAgreeWithDenseSampling) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.2, 0.9, 0.1);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 2.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const ClosestPoint cp = closest_point_on_triangle(p, a, b, c);
    // Brute force over barycentric samples: nothing on the triangle is closer.
    double best = 1e300;
    const int n = 200;
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; i + j <= n; ++j) {
        const Vec3 q = a + (b - a) * (double(i) / n) + (c - a) * (double(j) / n);
        best = std::min(best, (q - p).norm());
      }
    }
    const double d = (cp.point - p).norm();
    EXPECT_LE(d, best + 1e-12);
    EXPECT_GT(d, best - 0.02);  // the sampling is 1/200 fine
    // The reported feature holds the point: a vertex is a corner, an edge lies on the segment.
    if (cp.feature == TriangleFeature::vertex) {
      const Vec3 corner = cp.index == 0 ? a : cp.index == 1 ? b : c;
      EXPECT_LT((cp.point - corner).norm(), 1e-12);
    } else if (cp.feature == TriangleFeature::edge) {
      const Vec3 e0 = cp.index == 0 ? a : cp.index == 1 ? b : c;
      const Vec3 e1 = cp.index == 0 ? b : cp.index == 1 ? c : a;
      EXPECT_LT((cp.point - e0).cross(e1 - e0).norm(), 1e-12);
    }
  }
}

/// One sphere with a given overlap on a wall, at rest, no gravity: the force after one tiny step.
Vec3 resting_force(const Vec3& where, double overlap, bool mesh, int segments = 4) {
  auto settings = small_box_settings(1e-9, 0.2);
  settings.gravity_m_s2 = Vec3::Zero();
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  sim.set_interaction(m, w, {0.5, 0.3, 0.0});
  if (mesh) {
    sim.add_wall(TriangleMeshWall("plate", testing::flat_square(0.08, segments), w));
  } else {
    sim.add_plane(floor_plane(w));
  }
  const double r = 0.004;
  sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), where + Vec3(0, 0, r - overlap));
  sim.step();
  return sim.body_force(0);
}

TEST(TriangleMeshWall, FlatMeshPushesLikeAPlaneOnFacesEdgesAndVertices) {
  const double overlap = 4e-5;
  const Vec3 plane = resting_force(Vec3(0.003, 0.001, 0), overlap, false);
  ASSERT_GT(plane.z(), 0.0);
  // The 4 x 4 grid on an 80 mm square has vertices every 20 mm; its diagonals run from (i, j) to
  // (i + 1, j + 1). Face interior, a grid edge, a diagonal edge, a vertex shared by six triangles.
  for (const Vec3& where : {Vec3(0.005, 0.013, 0), Vec3(0.0, 0.007, 0), Vec3(0.01, 0.01, 0),
                            Vec3(0.0, 0.0, 0), Vec3(0.02, 0.0, 0)}) {
    const Vec3 f = resting_force(where, overlap, true);
    EXPECT_NEAR(f.z(), plane.z(), 1e-9 * plane.z()) << "at " << where.transpose();
    EXPECT_NEAR(f.x(), 0.0, 1e-9 * plane.z());
    EXPECT_NEAR(f.y(), 0.0, 1e-9 * plane.z());
  }
}

TEST(TriangleMeshWall, SlidingAndRollingAcrossManyTrianglesFollowsThePlaneTrajectory) {
  auto run = [](bool mesh) {
    auto settings = small_box_settings(2e-5, 0.2);
    Simulation sim(settings);
    const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
    const int w = sim.add_material(acrylic());
    sim.set_interaction(m, m, {0.5, 0.3, 0.05});
    sim.set_interaction(m, w, {0.4, 0.3, 0.05});
    if (mesh) {
      sim.add_wall(TriangleMeshWall("plate", testing::flat_square(0.3, 30), w));
    } else {
      sim.add_plane(floor_plane(w));
    }
    const double r = 0.004;
    sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), Vec3(-0.1, -0.03, r + 0.002),
                 Quat::Identity(), Vec3(0.6, 0.2, 0.0), Vec3(0.0, 0.0, 30.0));
    sim.run_steps(10000);  // 0.2 s: a bounce, sliding, then rolling over about 30 triangles
    return std::make_pair(sim.body_position(0), sim.body_velocity(0));
  };
  const auto [x_plane, v_plane] = run(false);
  const auto [x_mesh, v_mesh] = run(true);
  EXPECT_GT((x_plane - Vec3(-0.1, -0.03, 0)).norm(), 0.05);  // it travelled
  EXPECT_LT((x_mesh - x_plane).norm(), 1e-6);
  EXPECT_LT((v_mesh - v_plane).norm(), 1e-4);
}

TEST(TriangleMeshWall, CurvedBarrelFacetsGiveOneContactAndCornersTwo) {
  auto settings = small_box_settings(1e-9, 0.2);
  settings.gravity_m_s2 = Vec3::Zero();
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  sim.set_interaction(m, w, {0.5, 0.3, 0.0});
  const double radius = 0.075, r = 0.004, overlap = 3e-5;
  sim.add_wall(TriangleMeshWall("barrel", testing::cylinder_inner_surface(radius, 0.1, 64, 10), w));
  const int s = sim.add_shape(make_sphere_shape(2 * r, 1200.0, m));
  // On the edge between two facets (phi = 0 is a vertex column) and in the middle of a facet
  // (phi = 90 deg + half a facet), both between two rings of vertices.
  const double facet_inradius = radius * std::cos(pi / 64);
  const double phi = 0.5 * pi + pi / 64, rho = facet_inradius - r + overlap;
  sim.add_body(s, Vec3(radius - r + overlap, 0, 0.055));
  sim.add_body(s, Vec3(rho * std::cos(phi), rho * std::sin(phi), 0.055));
  sim.step();
  EXPECT_EQ(sim.neighbor_statistics().wall_contacts, 2u);  // one each
  for (std::size_t b = 0; b < 2; ++b) {
    const Vec3 f = sim.body_force(b);
    const Vec3 radial = Vec3(sim.body_position(b).x(), sim.body_position(b).y(), 0).normalized();
    EXPECT_LT(f.dot(radial), 0.0);  // pushed towards the axis
    EXPECT_LT(f.cross(radial).norm(), 1e-6 * f.norm());
  }
  // In a 90 degree corner of two mesh faces the sphere touches both.
  Simulation corner(settings);
  const int mc = corner.add_material({"bean", 1200.0, 5e7, 0.25});
  const int wc = corner.add_material(acrylic());
  corner.set_interaction(mc, mc, {0.5, 0.3, 0.0});
  corner.set_interaction(mc, wc, {0.5, 0.3, 0.0});
  SurfaceTriangulation l;
  l.vertices = {Vec3(0, -0.05, 0), Vec3(0.05, -0.05, 0), Vec3(0.05, 0.05, 0),
                Vec3(0, 0.05, 0),  Vec3(0, -0.05, 0.05), Vec3(0, 0.05, 0.05)};
  l.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 5}, {0, 5, 4}};  // floor (+z) and wall (+x)
  corner.add_wall(TriangleMeshWall("corner", l, wc));
  corner.add_body(corner.add_shape(make_sphere_shape(2 * r, 1200.0, mc)),
                  Vec3(r - overlap, 0.0, r - overlap));
  corner.step();
  EXPECT_EQ(corner.neighbor_statistics().wall_contacts, 2u);
  const Vec3 f = corner.body_force(0);
  EXPECT_NEAR(f.x(), f.z(), 1e-9 * f.z());
  EXPECT_GT(f.x(), 0.0);
}

TEST(MovingWall, SphereOnABeltEndsRollingAtTwoSeventhsOfTheBeltSpeed) {
  // Friction accelerates and spins the sphere until its bottom moves with the belt; the angular
  // momentum about the contact line gives v = 2 V / 7 (I = 2/5 m r^2).
  auto settings = small_box_settings(2e-5, 0.5);
  settings.rolling_resistance = RollingResistanceModel::none;
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  sim.set_interaction(m, w, {0.5, 0.4, 0.0});
  TriangleMeshWall belt("belt", testing::flat_square(0.8, 8), w);
  const double belt_speed = 0.2;
  belt.set_velocity(Vec3(belt_speed, 0, 0));
  sim.add_wall(std::move(belt));
  const double r = 0.004;
  // Resting overlap m g / k first, so that it does not bounce.
  sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), Vec3(0, 0, r - 2e-6));
  sim.run_steps(15000);  // 0.3 s, ten times the slip time V / (3.5 mu g)
  EXPECT_NEAR(sim.body_velocity(0).x(), 2.0 / 7.0 * belt_speed, 0.01 * 2.0 / 7.0 * belt_speed);
}

TEST(MovingWall, AMeshIsFoundWhereItHasMovedToAndOnceItIsSwitchedOn) {
  // The neighbour search bins a mesh's triangles once and reuses the binning while the mesh
  // neither moves nor is switched on or off: a plate rising into a sphere far above its first
  // place (several cells) must push it, and a plate switched on under a sphere must hold it.
  const double r = 0.004;
  auto make = [&](Vec3 gravity, bool plate_on, Vec3 plate_velocity) {
    auto settings = small_box_settings(2e-5, 0.2);
    settings.gravity_m_s2 = gravity;
    auto sim = std::make_unique<Simulation>(settings);
    const int m = sim->add_material({"bean", 1200.0, 5e7, 0.25});
    const int w = sim->add_material(acrylic());
    sim->set_interaction(m, m, {0.5, 0.3, 0.0});
    sim->set_interaction(m, w, {0.5, 0.3, 0.0});
    TriangleMeshWall plate("plate", testing::flat_square(0.08, 4), w);
    plate.set_velocity(plate_velocity);
    plate.set_enabled(plate_on);
    sim->add_wall(std::move(plate));
    return sim;
  };
  {
    auto sim = make(Vec3::Zero(), true, Vec3(0, 0, 0.5));
    sim->add_body(sim->add_shape(make_sphere_shape(2 * r, 1200.0, 0)), Vec3(0, 0, 0.06));
    sim->run_steps(6000);                       // 0.12 s: the plate reaches the sphere's bottom after 0.112 s
    EXPECT_GT(sim->body_velocity(0).z(), 0.4);  // pushed up ahead of the plate
    EXPECT_GT(sim->body_position(0).z(), 0.06 - 1e-9);
  }
  {
    // At its resting overlap on a plate that is off: it falls (0.2 um in 10 steps, far less than
    // the skin, so nothing else would rebuild the lists), then the plate is switched on and must
    // catch it at once; found only after a fall of half the skin (1.6 mm), it would be shot up.
    auto sim = make(Vec3(0, 0, -9.81), false, Vec3::Zero());
    sim->add_body(sim->add_shape(make_sphere_shape(2 * r, 1200.0, 0)), Vec3(0, 0, r - 2e-6));
    sim->run_steps(10);
    sim->wall(0).set_enabled(true);
    sim->run_steps(5000);
    EXPECT_NEAR(sim->body_position(0).z(), r, 1e-4);
    EXPECT_LT(std::abs(sim->body_velocity(0).z()), 0.01);
  }
}

TEST(WallImpulse, RestingSphereBooksItsWeightAndMomentOnTheTriangles) {
  auto settings = small_box_settings(2e-5, 0.2);
  Simulation sim(settings);
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  const int w = sim.add_material(acrylic());
  sim.set_interaction(m, m, {0.5, 0.3, 0.0});
  sim.set_interaction(m, w, {0.3, 0.3, 0.05});
  sim.add_wall(TriangleMeshWall("plate", testing::flat_square(0.08, 4), w));
  const double r = 0.004;
  const Vec3 where(0.013, -0.007, r);
  sim.add_body(sim.add_shape(make_sphere_shape(2 * r, 1200.0, m)), where);
  sim.run_steps(20000);  // settle
  sim.reset_wall_impulses();
  Vec3 mean_position = Vec3::Zero();
  for (int i = 0; i < 5000; ++i) {
    sim.step();
    mean_position += sim.body_position(0) / 5000.0;
  }
  Vec3 impulse = Vec3::Zero(), moment = Vec3::Zero();
  for (const auto& e : sim.wall_impulses()) {
    impulse += e.impulse_N_s;
    moment += e.moment_impulse_N_m_s;
  }
  const double window = sim.wall_impulse_window_s();
  EXPECT_NEAR(window, 5000 * 2e-5, 1e-12);
  const Vec3 weight(0, 0, -sim.body_mass(0) * 9.81);
  EXPECT_LT((impulse / window - weight).norm(), 1e-6 * weight.norm());
  // The load acts at the contact point under the sphere (where it stood on average): x_c x F.
  const Vec3 contact(mean_position.x(), mean_position.y(), 0.0);
  EXPECT_LT((moment / window - contact.cross(weight)).norm(), 1e-6 * contact.norm() * weight.norm());
}

}  // namespace
}  // namespace silo::dem
