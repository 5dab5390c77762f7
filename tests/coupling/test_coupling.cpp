// The coupling's laws: the DEM wall loads reach the shell with their total force and moment kept to
// round-off; a shell of another silo is refused; the envelope picks each cell's worst span; the
// Janssen fit recovers the K and wall friction of a synthetic bed; the L2-projected traction field
// carries the loads' resultant and reads a uniform pressure as itself; a wall zone is rated over its
// own points.
#include "silo/coupling/dem_output.hpp"
#include "silo/coupling/load_cases.hpp"
#include "silo/coupling/traction_projection.hpp"
#include "silo/coupling/wall_assessment.hpp"
#include "silo/coupling/wall_load_transfer.hpp"
#include "silo/fem/silo_shell_model.hpp"
#include "silo/geometry/wall_mesh.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/fe/fe_values.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace {

using silo::coupling::WallElement;
using silo::coupling::WallLoadTransfer;

/// The DEM wall of a geometry as `silo dem` describes it in wall_elements.csv.
std::vector<WallElement> dem_wall_elements(const silo::geometry::SiloGeometry& geometry) {
  const silo::dem::SurfaceTriangulation surface = silo::geometry::generate_wall_mesh(geometry);
  std::vector<WallElement> elements;
  for (std::size_t t = 0; t < surface.triangles.size(); ++t) {
    const auto& tri = surface.triangles[t];
    const auto& a = surface.vertices[tri[0]];
    const auto& b = surface.vertices[tri[1]];
    const auto& c = surface.vertices[tri[2]];
    const auto n = (b - a).cross(c - a);
    const auto centroid = (a + b + c) / 3.0;
    WallElement e;
    e.centroid_m = dealii::Point<3>(centroid.x(), centroid.y(), centroid.z());
    e.normal = dealii::Tensor<1, 3>({n.x(), n.y(), n.z()}) / n.norm();
    e.area_m2 = 0.5 * n.norm();
    e.wall = 0;
    e.region = surface.region[t];
    elements.push_back(e);
  }
  return elements;
}

silo::fem::SiloShellSettings shell_settings(unsigned int degree, unsigned int circumferential) {
  silo::fem::SiloShellSettings s;
  s.shell.degree = degree;
  s.resolution.circumferential_cells = circumferential;
  return s;
}

/// Forces as the beans exert them: a pressure along the outward normal and a friction drag along a
/// random tangent, random in size.
std::vector<dealii::Tensor<1, 3>> random_wall_forces(const std::vector<WallElement>& elements,
                                                     unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pressure(0.0, 2000.0), friction(-0.4, 0.4), angle(0.0, 6.283185307);
  std::vector<dealii::Tensor<1, 3>> forces(elements.size());
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const dealii::Tensor<1, 3> n = elements[e].normal;
    dealii::Tensor<1, 3> t1 = dealii::cross_product_3d(n, dealii::Tensor<1, 3>({0.0, 0.0, 1.0}));
    if (t1.norm() < 1e-9) t1 = dealii::Tensor<1, 3>({1.0, 0.0, 0.0});
    t1 /= t1.norm();
    const dealii::Tensor<1, 3> t2 = dealii::cross_product_3d(n, t1);
    const double p = pressure(rng) * elements[e].area_m2;
    const double phi = angle(rng);
    forces[e] = -p * n + friction(rng) * p * (std::cos(phi) * t1 + std::sin(phi) * t2);
  }
  return forces;
}

/// A uniform pressure p [Pa] on every triangle, outwards (against the triangles' inward normals).
std::vector<dealii::Tensor<1, 3>> uniform_wall_forces(const std::vector<WallElement>& elements, double p) {
  std::vector<dealii::Tensor<1, 3>> forces(elements.size());
  for (std::size_t e = 0; e < elements.size(); ++e) forces[e] = -p * elements[e].area_m2 * elements[e].normal;
  return forces;
}

void expect_conservative(unsigned int degree, unsigned int circumferential) {
  const silo::fem::SiloShellSettings settings = shell_settings(degree, circumferential);
  const silo::fem::SiloShellModel model(settings, MPI_COMM_SELF);
  const std::vector<WallElement> elements = dem_wall_elements(settings.geometry);
  const WallLoadTransfer transfer(model, elements, 1e-3);
  EXPECT_EQ(transfer.n_transferred(), elements.size());
  const std::vector<dealii::Tensor<1, 3>> forces = random_wall_forces(elements, 7 + degree);
  const dealii::Vector<double> nodal = transfer.nodal_loads(forces);
  const silo::coupling::LoadResultant dem = transfer.element_resultant(forces);
  const silo::coupling::LoadResultant shell = transfer.nodal_resultant(nodal);
  // The scale: the sum of the force magnitudes (the resultant itself nearly cancels around the ring).
  double scale = 0.0;
  for (const auto& f : forces) scale += f.norm();
  const double R = settings.geometry.barrel_radius_m();
  const double force_error = (dem.force_N - shell.force_N).norm() / scale;
  const double moment_error = (dem.moment_N_m - shell.moment_N_m).norm() / (scale * R);
  std::printf(
      "degree %u, %u cells around: %zu triangles, sum |f| %.4g N, resultant (%.4g, %.4g, %.4g) N; "
      "force error %.2e, moment error %.2e (of sum |f| and sum |f| R); farthest centroid %.3f mm "
      "from the inner face\n",
      degree, circumferential, elements.size(), scale, dem.force_N[0], dem.force_N[1], dem.force_N[2],
      force_error, moment_error, transfer.largest_distance_m() * 1e3);
  EXPECT_LT(force_error, 1e-13);
  EXPECT_LT(moment_error, 1e-12);
}

TEST(WallLoadTransfer, KeepsTotalForceAndMomentToRoundOffDegree2) { expect_conservative(2, 16); }
TEST(WallLoadTransfer, KeepsTotalForceAndMomentToRoundOffDegree4) { expect_conservative(4, 32); }

TEST(WallLoadTransfer, AUniformPressureOnTheDemTrianglesGivesTheBarrelsHoopForce) {
  // The DEM triangles' share of a uniform internal pressure p, transferred as nodal loads, must load
  // the barrel as the pressure does: hoop force p R (R the inner radius) away from the ends.
  const silo::fem::SiloShellSettings settings = shell_settings(2, 16);
  silo::fem::SiloShellModel model(settings, MPI_COMM_SELF);
  const std::vector<WallElement> elements = dem_wall_elements(settings.geometry);
  const WallLoadTransfer transfer(model, elements, 1e-3);
  const double p = 1000.0;
  const std::vector<dealii::Tensor<1, 3>> forces = uniform_wall_forces(elements, p);
  const silo::coupling::LoadResultant dem = transfer.element_resultant(forces);
  // No horizontal resultant; the vertical one is p on the cone's ring (inscribed 64-gon: 0.16 % less).
  const double R = settings.geometry.barrel_radius_m(), r = settings.geometry.orifice_radius_m();
  EXPECT_LT(std::hypot(dem.force_N[0], dem.force_N[1]), 1e-9 * std::abs(dem.force_N[2]));
  EXPECT_NEAR(-dem.force_N[2] / (p * M_PI * (R * R - r * r)), 1.0, 2.5e-3);

  model.nodal_loads() = transfer.nodal_loads(forces);
  silo::fem::SiloLoadCase load;
  load.name = "dem pressure";
  model.solve(load);
  const silo::fem::ShellForceBalance& balance = model.shell().force_balance();
  EXPECT_LT((balance.applied_force_N + balance.support_reaction_N).norm(), 1e-8 * dem.force_N.norm());
  const double z_mid = settings.geometry.transition_z_m() + 0.5 * settings.geometry.barrel_height_m;
  double N_hoop = 0.0, best = 1e9;
  for (const silo::fem::WallPointResult& w : model.meridian(8))
    if (std::abs(w.midsurface_point[2] - z_mid) < best) {
      best = std::abs(w.midsurface_point[2] - z_mid);
      N_hoop = w.N_hoop_N_m;
    }
  std::printf("mid-barrel hoop force %.4f N/m against p R = %.4f N/m\n", N_hoop, p * R);
  EXPECT_NEAR(N_hoop / (p * R), 1.0, 0.01);
}

TEST(WallLoadTransfer, RefusesTheShellOfAnotherSilo) {
  silo::fem::SiloShellSettings settings = shell_settings(2, 16);
  const std::vector<WallElement> elements = dem_wall_elements(settings.geometry);  // 150 mm barrel
  settings.geometry.barrel_inner_diameter_m = 0.160;
  const silo::fem::SiloShellModel model(settings, MPI_COMM_SELF);
  try {
    const WallLoadTransfer transfer(model, elements, 1e-3);
    FAIL() << "a 160 mm shell took the loads of a 150 mm DEM wall";
  } catch (const silo::coupling::GeometryMismatchError& e) {
    const std::string what = e.what();
    std::printf("refused: %s\n", what.c_str());
    EXPECT_NE(what.find("not the DEM wall's silo"), std::string::npos);
    EXPECT_NE(what.find("mm from the shell's inner face"), std::string::npos);
  }
}

TEST(LoadCases, TheEnvelopeTakesEachCellsWorstSpan) {
  // Two elements on two cells, windows of 0.1 s from 0 to 2 s; element 0 peaks at 0.5-1.0 s, element
  // 1 at 1.2-1.7 s; a 0.5 s envelope must take exactly those spans for each.
  std::vector<WallElement> elements(2);
  for (auto& e : elements) {
    e.normal = dealii::Tensor<1, 3>({-1.0, 0.0, 0.0});
    e.area_m2 = 1e-4;
    e.region = 0;
  }
  std::vector<silo::coupling::ImpulseWindow> windows;
  std::vector<std::uint32_t> element;
  std::vector<dealii::Tensor<1, 3>> impulse;
  for (int w = 0; w < 20; ++w) {
    const double t0 = 0.1 * w, t1 = 0.1 * (w + 1);
    const std::size_t first = element.size();
    for (std::uint32_t e = 0; e < 2; ++e) {
      const bool peak = e == 0 ? (w >= 5 && w < 10) : (w >= 12 && w < 17);
      const double force_N = peak ? 3.0 : 1.0;  // outwards: against the inward normal
      element.push_back(e);
      impulse.push_back(dealii::Tensor<1, 3>({force_N * 0.1, 0.0, -0.2 * force_N * 0.1}));
    }
    windows.push_back({t0, t1, first, element.size()});
  }
  const silo::coupling::WallLoadHistory history(elements, windows, element, impulse);
  const silo::coupling::DemLoadCase env =
      silo::coupling::envelope_load_case(history, {0, 1}, 2, 0.0, 2.0, 0.5);
  EXPECT_NEAR(env.cell_span_start_s[0], 0.5, 1e-12);
  EXPECT_NEAR(env.cell_span_start_s[1], 1.2, 1e-12);
  EXPECT_NEAR(env.element_force_N[0][0], 3.0, 1e-12);
  EXPECT_NEAR(env.element_force_N[1][0], 3.0, 1e-12);
  EXPECT_NEAR(env.element_force_N[1][2], -0.6, 1e-12);  // the friction of the same span
  const silo::coupling::DemLoadCase mean = silo::coupling::mean_load_case(history, "mean", 0.0, 2.0, "");
  EXPECT_NEAR(mean.element_force_N[0][0], (5 * 3.0 + 15 * 1.0) / 20.0, 1e-12);
}

TEST(LoadCases, TheJanssenFitRecoversTheBedsKAndWallFriction) {
  // A synthetic rest profile: Janssen pressures of K = 0.55, mu = 0.25, gamma from the bed's weight.
  const silo::geometry::SiloGeometry geometry;
  silo::coupling::DemRunRecord run;
  run.bed_surface_z_m = geometry.transition_z_m() + 0.40;
  const double volume = geometry.inner_volume_below(run.bed_surface_z_m);
  const double gamma = 7200.0;
  run.bed_weight_N = gamma * volume;
  const double K = 0.55, mu = 0.25, R = geometry.barrel_radius_m();
  silo::coupling::NumericTable profile;
  profile.columns = {"z_bottom_m", "z_top_m", "region_1", "area_m2", "normal_Pa", "shear_down_Pa"};
  profile.values.resize(6);
  const auto add = [&](double z0, double z1, int region, double p, double tau) {
    const std::vector<double> row{z0, z1, static_cast<double>(region), 0.01, p, tau};
    for (std::size_t c = 0; c < 6; ++c) profile.values[c].push_back(row[c]);
    profile.line_of_row.push_back(profile.line_of_row.size() + 2);
  };
  add(0.0, geometry.transition_z_m(), 1, 2000.0, 500.0);  // the hopper: mu_h = 0.25
  for (double z = geometry.transition_z_m(); z + 0.02 <= geometry.top_z_m(); z += 0.02) {
    const double depth = run.bed_surface_z_m - (z + 0.01);
    const double p = depth > 0.0 ? gamma * R / (2.0 * mu) * (1.0 - std::exp(-depth * 2.0 * K * mu / R)) : 0.0;
    add(z, z + 0.02, 0, p, mu * p);
  }
  const silo::fem::loads::BulkSolid fallback{7000.0, 0.6, 0.3, 0.3, 25.0};
  const silo::coupling::DerivedSolid d = silo::coupling::derive_solid(profile, run, geometry, fallback, 9.81);
  std::printf("derived: gamma %.1f N/m3, K %.3f, mu_w %.4f, mu_h %.4f over %u bands\n",
              d.solid.unit_weight_N_m3, d.solid.lateral_pressure_ratio_K, d.solid.wall_friction_barrel_mu,
              d.solid.wall_friction_hopper_mu, d.bands_used);
  EXPECT_NEAR(d.solid.unit_weight_N_m3, gamma, 1e-9 * gamma);
  EXPECT_NEAR(d.solid.lateral_pressure_ratio_K, K, 1.5e-3);
  EXPECT_NEAR(d.solid.wall_friction_barrel_mu, mu, 1e-12);
  EXPECT_NEAR(d.solid.wall_friction_hopper_mu, 0.25, 1e-12);
  EXPECT_GE(d.bands_used, 10u);
}

/// The reference silo's shell (degree 3, 16 cells around), its DEM wall and their transfer, for the
/// projection's tests.
class TractionProjectionTest : public ::testing::Test {
protected:
  const silo::fem::SiloShellSettings settings = shell_settings(3, 16);
  const silo::fem::SiloShellModel model{settings, MPI_COMM_SELF};
  const std::vector<WallElement> elements = dem_wall_elements(settings.geometry);
  const WallLoadTransfer transfer{model, elements, 1e-3};
  const silo::coupling::TractionProjection projection{model};
};

TEST_F(TractionProjectionTest, TheProjectedTractionCarriesTheTrianglesTotalForce) {
  // int t_h dA = 1^T M t = 1^T F: the field of random bean forces (pressure and friction) integrates
  // to the triangles' resultant, to the CG tolerance.
  const std::vector<dealii::Tensor<1, 3>> forces = random_wall_forces(elements, 11);
  const silo::coupling::TractionField field = projection.project(transfer.nodal_loads(forces));
  const dealii::Tensor<1, 3> dem = transfer.element_resultant(forces).force_N;
  const dealii::Tensor<1, 3> projected = projection.resultant_N(field.traction_Pa);
  const double error = (projected - dem).norm() / dem.norm();
  std::printf(
      "projected traction: resultant (%.6g, %.6g, %.6g) N against (%.6g, %.6g, %.6g) N, relative "
      "error %.2e, %u CG iterations\n",
      projected[0], projected[1], projected[2], dem[0], dem[1], dem[2], error, field.cg_iterations);
  EXPECT_LT(error, 1e-9);
  EXPECT_GT(field.cg_iterations, 0u);
}

TEST_F(TractionProjectionTest, AUniformPressureReadsAsItselfPerMidsurfaceArea) {
  // A uniform pressure p on the DEM triangles: mid-barrel, the projected normal traction per unit
  // midsurface area is p R / (R + t/2) (the inner face's load spread over the larger midsurface)
  // and the tangential part vanishes. Not to round-off: the load vector is the triangles' centroid
  // rule on the hat functions, exact around (64 facets on 16 cells: the kinks fall on facet edges)
  // but not along the wall, where the rows of triangles (about 6.5 mm) and the cells (about 8 mm)
  // do not line up: the sampling beats over several cells (+1.2 % over the mid-barrel here, made
  // up for elsewhere: the whole barrel's triangles and area give p R / (R + t/2) to 0.2 %). The
  // facets of the inscribed 64-gon carry 0.16 % less. The worst node and the mean are printed.
  const double p = 1000.0;
  const std::vector<dealii::Tensor<1, 3>> forces = uniform_wall_forces(elements, p);
  const silo::coupling::TractionField field = projection.project(transfer.nodal_loads(forces));
  const double R = settings.geometry.barrel_radius_m(), t = settings.geometry.barrel_wall_thickness_m;
  const double expected = p * R / (R + 0.5 * t);
  const double z_t = settings.geometry.transition_z_m(), H = settings.geometry.barrel_height_m;
  const std::vector<dealii::Point<2>> unit =
      projection.scalar_dof_handler().get_fe().get_unit_support_points();
  dealii::FEValues<2, 3> fv(model.shell().mapping(), projection.scalar_dof_handler().get_fe(),
                            dealii::Quadrature<2>(unit), dealii::update_quadrature_points);
  std::vector<dealii::types::global_dof_index> dofs(unit.size());
  double worst = 0.0, worst_shear = 0.0, mean = 0.0;
  unsigned int nodes = 0;
  for (const auto& cell : projection.scalar_dof_handler().active_cell_iterators()) {
    fv.reinit(cell);
    cell->get_dof_indices(dofs);
    for (unsigned int k = 0; k < unit.size(); ++k) {
      const double z = fv.quadrature_point(k)[2];
      if (z < z_t + 0.3 * H || z > z_t + 0.7 * H) continue;
      worst = std::max(worst, std::abs(field.normal_pressure_Pa[dofs[k]] / expected - 1.0));
      mean += field.normal_pressure_Pa[dofs[k]] / expected;
      worst_shear = std::max(worst_shear, field.shear_traction_Pa[dofs[k]] / expected);
      ++nodes;
    }
  }
  std::printf(
      "mid-barrel projected pressure: worst relative deviation %.2e from p R / (R + t/2) = %.2f Pa, "
      "mean %.5f of it, worst shear %.2e of it, over %u nodes\n",
      worst, expected, mean / nodes, worst_shear, nodes);
  EXPECT_GT(nodes, 100u);
  EXPECT_LT(worst, 2e-2);
  EXPECT_LT(worst_shear, 1e-2);
}

TEST(WallAssessment, AZoneIsRatedOverItsOwnPointsOnly) {
  // Uniform pressure: the zone of sensor C's band mid-barrel takes the maxima of its own points
  // (within the band, no larger than the whole wall's) and matches the axisymmetric meridian there.
  const silo::fem::SiloShellSettings settings = shell_settings(2, 16);
  silo::fem::SiloShellModel model(settings, MPI_COMM_SELF);
  const std::vector<WallElement> elements = dem_wall_elements(settings.geometry);
  const WallLoadTransfer transfer(model, elements, 1e-3);
  const std::vector<dealii::Tensor<1, 3>> forces = uniform_wall_forces(elements, 2000.0);
  const dealii::Vector<double> nodal = transfer.nodal_loads(forces);
  silo::fem::SiloLoadCase load;
  load.name = "uniform";
  silo::coupling::AssessmentLimits limits;
  limits.buckling_analysis = false;
  const silo::geometry::SiloGeometry& g = settings.geometry;
  silo::coupling::WallZone zone;
  for (const silo::geometry::WallSensor& sensor : silo::geometry::default_sensors(g))
    if (sensor.name == "C") {
      const double s = silo::geometry::sensor_centre_position_m(g, sensor);
      zone = {"sensor C", s - 0.5 * sensor.side_m, s + 0.5 * sensor.side_m};
    }
  const silo::coupling::CaseAssessment a =
      silo::coupling::assess_load_case(model, load, &nodal, limits, &zone);
  ASSERT_TRUE(a.zone.has_value());
  const silo::coupling::ZoneRating& r = *a.zone;
  const double s_at = silo::geometry::meridional_position_m(g, r.governing_at.region, r.governing_at.z_m);
  EXPECT_GE(s_at, zone.s_min_m);
  EXPECT_LE(s_at, zone.s_max_m);
  EXPECT_GT(r.shell.points_rated, 0u);
  EXPECT_LT(r.shell.points_rated, a.shell.points_rated);
  EXPECT_LE(r.shell.max_von_mises_Pa.value, a.shell.max_von_mises_Pa.value);
  EXPECT_LE(r.utilization, a.utilization);
  double meridian_vm = 0.0;
  for (const silo::fem::WallPointResult& w : a.meridian) {
    const double s = silo::geometry::meridional_position_m(g, w.location.region, w.location.z_m);
    if (s >= zone.s_min_m && s <= zone.s_max_m)
      meridian_vm = std::max({meridian_vm, w.sigma_vm_inner_Pa, w.sigma_vm_outer_Pa});
  }
  std::printf("sensor C's band: %u points, max von Mises %.1f Pa (meridian %.1f Pa, whole wall %.1f Pa)\n",
              r.shell.points_rated, r.shell.max_von_mises_Pa.value, meridian_vm,
              a.shell.max_von_mises_Pa.value);
  EXPECT_NEAR(r.shell.max_von_mises_Pa.value / meridian_vm, 1.0, 0.01);
  silo::coupling::WallZone outside{"above the top", 10.0, 11.0};
  EXPECT_THROW(silo::coupling::rate_zone(model, outside, limits), std::invalid_argument);
}

}  // namespace
