// Physics tests of rigid clumps: the mass properties of a union of spheres against closed forms
// and an independent voxel integration, the principal frame, torque-free rotation (the DLM
// splitting) against Euler's equations, and a clump at rest on a plane carrying its weight.
#include "dem_test_support.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace silo::dem {
namespace {

using testing::acrylic;
using testing::floor_plane;
using testing::small_box_settings;

constexpr double density = 1200.0;

double ball_volume(double r) { return 4.0 / 3.0 * pi * r * r * r; }

/// Distance between two tensors, relative to the trace of the reference (a scale every
/// component of an inertia tensor is bounded by: |I_ij| <= tr(I) / 2).
double tensor_error(const Mat3& a, const Mat3& reference) {
  return (a - reference).cwiseAbs().maxCoeff() / reference.trace();
}

/// The inertia tensor of a shape in the frame it was described in: R diag(I_p) R^T.
Mat3 description_inertia(const BodyShape& shape) {
  const Mat3 r = shape.principal_to_description.toRotationMatrix();
  return r * shape.principal_inertia_kg_m2.asDiagonal() * r.transpose();
}

// ---- an independent integration: the voxel midpoint rule ----------------------------------------

struct VoxelMoments {
  double volume_m3 = 0.0;
  Vec3 centre_m = Vec3::Zero();
  Mat3 inertia_kg_m2 = Mat3::Zero();
};

/// Mass properties of the union of spheres by counting the midpoints of cubic voxels of side
/// h = (largest extent) / n that lie inside any sphere. Nothing is exact here, unlike the column
/// integration of `union_mass_properties` (which integrates z exactly): a voxel is in or out.
/// For speed the voxels of one (x, y) column are marked chord by chord, which is the same count.
/// The error is that of lattice-point counting in a smooth body, about (R / h)^-1.5 relative at
/// worst and (R / h)^-2 typically, for a sphere radius R; the tests calibrate it against the
/// closed forms at the same resolution before relying on it.
VoxelMoments voxel_union(const std::vector<ClumpSphere>& spheres, double rho, int n) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre_m - Vec3::Constant(s.radius_m));
    hi = hi.cwiseMax(s.centre_m + Vec3::Constant(s.radius_m));
  }
  const Vec3 mid = 0.5 * (lo + hi);
  const double h = (hi - lo).maxCoeff() / n;
  std::array<int, 3> cells{};
  for (int d = 0; d < 3; ++d)
    cells[static_cast<std::size_t>(d)] = static_cast<int>(std::ceil((hi - lo)[d] / h)) + 2;
  // Coordinates relative to the box centre, to keep the raw second moments free of cancellation.
  const Vec3 origin = -0.5 * h * Vec3(cells[0], cells[1], cells[2]);
  std::vector<char> inside(static_cast<std::size_t>(cells[2]));
  double v = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  for (int i = 0; i < cells[0]; ++i) {
    const double x = origin.x() + (i + 0.5) * h;
    for (int j = 0; j < cells[1]; ++j) {
      const double y = origin.y() + (j + 0.5) * h;
      std::fill(inside.begin(), inside.end(), 0);
      bool any = false;
      for (const auto& s : spheres) {
        const Vec3 c = s.centre_m - mid;
        const double rho2 = (x - c.x()) * (x - c.x()) + (y - c.y()) * (y - c.y());
        const double r2 = s.radius_m * s.radius_m;
        if (rho2 >= r2) continue;
        const double half = std::sqrt(r2 - rho2);
        // Voxels k whose midpoint z_k = origin.z + (k + 1/2) h lies strictly inside the chord.
        const int k_lo = std::max(0, static_cast<int>(std::floor((c.z() - half - origin.z()) / h - 0.5)));
        const int k_hi =
            std::min(cells[2] - 1, static_cast<int>(std::ceil((c.z() + half - origin.z()) / h - 0.5)));
        for (int k = k_lo; k <= k_hi; ++k) {
          const double z = origin.z() + (k + 0.5) * h;
          const double dz = z - c.z();
          if (rho2 + dz * dz < r2) {
            inside[static_cast<std::size_t>(k)] = 1;
            any = true;
          }
        }
      }
      if (!any) continue;
      double m0 = 0, m1 = 0, m2 = 0;
      for (int k = 0; k < cells[2]; ++k) {
        if (!inside[static_cast<std::size_t>(k)]) continue;
        const double z = origin.z() + (k + 0.5) * h;
        m0 += 1.0;
        m1 += z;
        m2 += z * z;
      }
      v += m0;
      sx += x * m0;
      sy += y * m0;
      sz += m1;
      sxx += x * x * m0;
      syy += y * y * m0;
      szz += m2;
      sxy += x * y * m0;
      sxz += x * m1;
      syz += y * m1;
    }
  }
  const double cell = h * h * h;
  VoxelMoments out;
  out.volume_m3 = v * cell;
  const Vec3 c(sx / v, sy / v, sz / v);
  out.centre_m = c + mid;
  // Central second moments (per unit density), each voxel with its own moment h^2 / 12.
  Mat3 s;
  s(0, 0) = (sxx / v - c.x() * c.x() + h * h / 12.0) * out.volume_m3;
  s(1, 1) = (syy / v - c.y() * c.y() + h * h / 12.0) * out.volume_m3;
  s(2, 2) = (szz / v - c.z() * c.z() + h * h / 12.0) * out.volume_m3;
  s(0, 1) = s(1, 0) = (sxy / v - c.x() * c.y()) * out.volume_m3;
  s(0, 2) = s(2, 0) = (sxz / v - c.x() * c.z()) * out.volume_m3;
  s(1, 2) = s(2, 1) = (syz / v - c.y() * c.z()) * out.volume_m3;
  out.inertia_kg_m2 = rho * (s.trace() * Mat3::Identity() - s);
  return out;
}

// ---- closed forms -------------------------------------------------------------------------------

/// Separate spheres, written out component by component: I_xx = sum m (2/5 r^2 + y^2 + z^2),
/// I_xy = -sum m x y, with x, y, z measured from the centre of mass.
VoxelMoments separate_spheres_closed_form(const std::vector<ClumpSphere>& spheres, double rho) {
  VoxelMoments out;
  double mass = 0.0;
  Vec3 first = Vec3::Zero();
  for (const auto& s : spheres) {
    const double m = rho * ball_volume(s.radius_m);
    mass += m;
    first += m * s.centre_m;
  }
  out.volume_m3 = mass / rho;
  out.centre_m = first / mass;
  for (const auto& s : spheres) {
    const double m = rho * ball_volume(s.radius_m);
    const double own = 0.4 * m * s.radius_m * s.radius_m;
    const double x = s.centre_m.x() - out.centre_m.x();
    const double y = s.centre_m.y() - out.centre_m.y();
    const double z = s.centre_m.z() - out.centre_m.z();
    Mat3& i = out.inertia_kg_m2;
    i(0, 0) += own + m * (y * y + z * z);
    i(1, 1) += own + m * (x * x + z * z);
    i(2, 2) += own + m * (x * x + y * y);
    i(0, 1) -= m * x * y;
    i(0, 2) -= m * x * z;
    i(1, 2) -= m * y * z;
  }
  out.inertia_kg_m2(1, 0) = out.inertia_kg_m2(0, 1);
  out.inertia_kg_m2(2, 0) = out.inertia_kg_m2(0, 2);
  out.inertia_kg_m2(2, 1) = out.inertia_kg_m2(1, 2);
  return out;
}

/// The union of two equal spheres of radius r with centres at +-a on a unit axis e, by slices
/// normal to the axis. For u = s - a >= -a (the half s >= 0) the slice is the disc of the upper
/// sphere, of radius^2 r^2 - u^2; the lower half is its mirror image. Per unit density:
///   V      = 2 pi int_{-a}^{r} (r^2 - u^2) du
///   I_axis = 2 int (pi/2) (r^2 - u^2)^2 du               (a disc: pi rho^4 / 2)
///   I_perp = 2 int [ (pi/4) (r^2 - u^2)^2 + pi (u + a)^2 (r^2 - u^2) ] du   (disc + parallel axis)
/// each polynomial integrated by its antiderivative below.
VoxelMoments two_sphere_closed_form(double r, double a, const Vec3& e, const Vec3& centre, double rho) {
  auto between = [&](auto antiderivative) { return antiderivative(r) - antiderivative(-a); };
  const double r2 = r * r, r4 = r2 * r2, a2 = a * a;
  const double area = between([&](double u) { return r2 * u - u * u * u / 3.0; });  // int (r^2 - u^2)
  const double quartic = between([&](double u) {                                    // int (r^2 - u^2)^2
    return r4 * u - 2.0 * r2 * u * u * u / 3.0 + std::pow(u, 5) / 5.0;
  });
  const double shifted = between([&](double u) {  // int (u + a)^2 (r^2 - u^2)
    return r2 * u * u * u / 3.0 - std::pow(u, 5) / 5.0 + a * r2 * u * u - a * std::pow(u, 4) / 2.0 +
           a2 * r2 * u - a2 * u * u * u / 3.0;
  });
  VoxelMoments out;
  out.volume_m3 = 2.0 * pi * area;
  out.centre_m = centre;
  const double i_axis = rho * 2.0 * (pi / 2.0) * quartic;
  const double i_perp = rho * 2.0 * ((pi / 4.0) * quartic + pi * shifted);
  out.inertia_kg_m2 = i_perp * Mat3::Identity() + (i_axis - i_perp) * e * e.transpose();
  return out;
}

std::vector<ClumpSphere> two_spheres(double r, double a, const Vec3& e, const Vec3& centre) {
  return {{centre + a * e, r}, {centre - a * e, r}};
}

/// Three separated spheres of different radii at general positions (mm scale, like a bean).
std::vector<ClumpSphere> separated_trio() {
  return {{Vec3(0.0011, -0.0004, 0.0007), 0.003},
          {Vec3(0.0085, 0.0021, -0.0013), 0.0022},
          {Vec3(-0.0023, 0.0071, 0.0042), 0.0017}};
}

/// Four overlapping spheres of different radii, no symmetry: every off-diagonal term is non-zero.
std::vector<ClumpSphere> asymmetric_overlapping_clump() {
  return {{Vec3(0.0, 0.0, 0.0), 0.004},
          {Vec3(0.0052, 0.0011, -0.0006), 0.003},
          {Vec3(-0.0009, 0.0047, 0.0018), 0.0025},
          {Vec3(-0.0031, -0.0012, 0.0035), 0.0028}};
}

// ---- 1. separate spheres: exact closed forms ------------------------------------------------------

TEST(ClumpMassProperties, SeparateSpheresMatchTheClosedFormTo1e12) {
  // The non-overlapping path is closed-form arithmetic: only round-off (~1e-16 per operation)
  // separates it from the independent expression, so 1e-12 leaves a factor 1e3 for it.
  const auto spheres = separated_trio();
  const VoxelMoments exact = separate_spheres_closed_form(spheres, density);
  const MassProperties mp = union_mass_properties(spheres, density);
  EXPECT_NEAR(mp.volume_m3, exact.volume_m3, 1e-12 * exact.volume_m3);
  EXPECT_NEAR(mp.mass_kg, density * exact.volume_m3, 1e-12 * density * exact.volume_m3);
  EXPECT_LT((mp.centre_of_mass_m - exact.centre_m).norm(), 1e-12 * 0.01);  // 1e-12 of the 1 cm size
  EXPECT_LT(tensor_error(mp.inertia_kg_m2, exact.inertia_kg_m2), 1e-12);
  // Off-diagonal terms are really present (the test would not see a missing product term else):
  // each is at least 1e-3 of the trace, nine orders above the tolerance.
  for (const auto& [i, j] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{1, 2}}) {
    EXPECT_GT(std::abs(exact.inertia_kg_m2(i, j)), 1e-3 * exact.inertia_kg_m2.trace()) << i << j;
  }

  // And through the shape: the principal moments are the eigenvalues of the closed form.
  const BodyShape shape = make_clump_shape(spheres, density, 0);
  Eigen::SelfAdjointEigenSolver<Mat3> eigen(exact.inertia_kg_m2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(shape.principal_inertia_kg_m2[k], eigen.eigenvalues()[k],
                1e-12 * exact.inertia_kg_m2.trace());
  }
  EXPECT_LT(tensor_error(description_inertia(shape), exact.inertia_kg_m2), 1e-12);
  EXPECT_NEAR(shape.mass_kg, density * exact.volume_m3, 1e-12 * density * exact.volume_m3);
}

// ---- 2. two equal overlapping spheres: the lens ------------------------------------------------

TEST(ClumpMassProperties, TwoOverlappingSpheresMatchTheLensClosedForm) {
  // union_mass_properties documents ~1e-5 relative at its default resolution (its error falls as
  // resolution^-1.5 from the columns cutting a rim); 1e-4 leaves a factor 10 and still fails if
  // the lens were counted twice (2e-1 here) or a moment term were missing.
  const double r = 0.0046;
  for (const double d : {0.4 * r, 1.0 * r, 1.7 * r}) {
    const double a = 0.5 * d;
    const double lens = pi * (4.0 * r + d) * (2.0 * r - d) * (2.0 * r - d) / 12.0;
    const double v_lens_form = 2.0 * ball_volume(r) - lens;
    // The axis along z (the direction the code integrates exactly), along x, and oblique.
    for (const Vec3& e : {Vec3(0, 0, 1), Vec3(1, 0, 0), Vec3(1, 2, 2).normalized()}) {
      const Vec3 centre(0.0013, -0.0021, 0.0007);
      const VoxelMoments exact = two_sphere_closed_form(r, a, e, centre, density);
      // The slice integral and the lens formula are two derivations of one volume.
      ASSERT_NEAR(exact.volume_m3, v_lens_form, 1e-13 * v_lens_form);
      const MassProperties mp = union_mass_properties(two_spheres(r, a, e, centre), density);
      SCOPED_TRACE(::testing::Message() << "d = " << d / r << " r, axis " << e.transpose());
      EXPECT_NEAR(mp.volume_m3, v_lens_form, 1e-4 * v_lens_form);
      EXPECT_LT((mp.centre_of_mass_m - centre).norm(), 1e-4 * r);
      const double i_axis = e.dot(mp.inertia_kg_m2 * e);
      const double i_axis_exact = e.dot(exact.inertia_kg_m2 * e);
      EXPECT_NEAR(i_axis, i_axis_exact, 1e-4 * i_axis_exact);
      EXPECT_LT(tensor_error(mp.inertia_kg_m2, exact.inertia_kg_m2), 1e-4);
    }
  }
}

// ---- 3. the bean and an asymmetric clump against the voxel integration ------------------------

void expect_matches_voxels(const BodyShape& shape, const std::vector<ClumpSphere>& described,
                           const VoxelMoments& voxels, double tolerance) {
  const double size = std::cbrt(voxels.volume_m3);
  EXPECT_NEAR(shape.volume_m3, voxels.volume_m3, tolerance * voxels.volume_m3);
  EXPECT_NEAR(shape.mass_kg, density * voxels.volume_m3, tolerance * density * voxels.volume_m3);
  EXPECT_LT((shape.centre_of_mass_in_description_m - voxels.centre_m).norm(), tolerance * size);
  EXPECT_LT(tensor_error(description_inertia(shape), voxels.inertia_kg_m2), tolerance);
  Eigen::SelfAdjointEigenSolver<Mat3> eigen(voxels.inertia_kg_m2);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(shape.principal_inertia_kg_m2[k], eigen.eigenvalues()[k], tolerance * eigen.eigenvalues()[k]);
  }
  // The principal-frame spheres map back onto the described ones.
  ASSERT_EQ(shape.spheres.size(), described.size());
  for (std::size_t i = 0; i < described.size(); ++i) {
    const Vec3 back =
        shape.principal_to_description * shape.spheres[i].centre_m + shape.centre_of_mass_in_description_m;
    EXPECT_LT((back - described[i].centre_m).norm(), 1e-12 * size);
  }
}

TEST(ClumpMassProperties, BeanAndAsymmetricClumpMatchAVoxelIntegration) {
  // 400 voxels along the largest extent puts ~120-200 voxels across each sphere radius: the
  // lattice-point error of counting is then ~(R/h)^-1.5 < 1e-3 at worst, ~1e-4 typically. The
  // calibration below measures it on shapes with closed forms at the same resolution, and must
  // come out below a quarter of the 2e-3 tolerance used for the shapes that have none.
  const int n = 400;
  const double tolerance = 2e-3;
  {
    const auto trio = separated_trio();
    const VoxelMoments vox = voxel_union(trio, density, n);
    const VoxelMoments exact = separate_spheres_closed_form(trio, density);
    EXPECT_NEAR(vox.volume_m3, exact.volume_m3, 0.25 * tolerance * exact.volume_m3);
    EXPECT_LT((vox.centre_m - exact.centre_m).norm(), 0.25 * tolerance * std::cbrt(exact.volume_m3));
    EXPECT_LT(tensor_error(vox.inertia_kg_m2, exact.inertia_kg_m2), 0.25 * tolerance);
    const double r = 0.0046, a = 0.4 * r;
    const Vec3 e = Vec3(1, 2, 2).normalized();
    const VoxelMoments vox2 = voxel_union(two_spheres(r, a, e, Vec3::Zero()), density, n);
    const VoxelMoments exact2 = two_sphere_closed_form(r, a, e, Vec3::Zero(), density);
    EXPECT_NEAR(vox2.volume_m3, exact2.volume_m3, 0.25 * tolerance * exact2.volume_m3);
    EXPECT_LT(vox2.centre_m.norm(), 0.25 * tolerance * std::cbrt(exact2.volume_m3));
    EXPECT_LT(tensor_error(vox2.inertia_kg_m2, exact2.inertia_kg_m2), 0.25 * tolerance);
  }
  {
    SCOPED_TRACE("three-sphere bean, 60 %");
    const double length = 14.61e-3, width = 8.74e-3, thickness = 9.69e-3;
    const BodyShape bean = make_three_sphere_bean(length, width, thickness, density, 0);
    // The documented construction, rebuilt here: diameter sqrt(W T), centres 0 and +-(L - D) / 2.
    const double dia = std::sqrt(width * thickness);
    const double a = 0.5 * (length - dia);
    const std::vector<ClumpSphere> described = {
        {Vec3(-a, 0, 0), 0.5 * dia}, {Vec3(0, 0, 0), 0.5 * dia}, {Vec3(a, 0, 0), 0.5 * dia}};
    for (const auto& s : bean.spheres) EXPECT_DOUBLE_EQ(s.radius_m, 0.5 * dia);
    expect_matches_voxels(bean, described, voxel_union(described, density, n), tolerance);
    // It fits its bounding sphere, which is half the length.
    EXPECT_NEAR(bean.bounding_radius_m, 0.5 * length, 1e-12 * length);
  }
  {
    SCOPED_TRACE("asymmetric overlapping clump");
    const auto spheres = asymmetric_overlapping_clump();
    const BodyShape shape = make_clump_shape(spheres, density, 0);
    const VoxelMoments vox = voxel_union(spheres, density, n);
    expect_matches_voxels(shape, spheres, vox, tolerance);
    // The overlaps matter: summing the balls would be off by over 5 %, 25 x the tolerance (the
    // comparison is not vacuous).
    double summed = 0.0;
    for (const auto& s : spheres) summed += ball_volume(s.radius_m);
    EXPECT_GT(summed, 1.05 * vox.volume_m3);
  }
}

// ---- 4. the principal frame ------------------------------------------------------------------------

void expect_principal_frame(const std::vector<ClumpSphere>& spheres, double tolerance) {
  const BodyShape shape = make_clump_shape(spheres, density, 0);
  const MassProperties again = union_mass_properties(shape.spheres, density);
  const double trace = again.inertia_kg_m2.trace();
  EXPECT_LT(again.centre_of_mass_m.norm(), tolerance * shape.bounding_radius_m);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      if (i != j) {
        EXPECT_LT(std::abs(again.inertia_kg_m2(i, j)), tolerance * trace) << i << j;
      }
    }
    EXPECT_NEAR(again.inertia_kg_m2(i, i), shape.principal_inertia_kg_m2[i], tolerance * trace) << i;
  }
  // A proper rotation (a reflection would mirror a chiral clump).
  EXPECT_NEAR(shape.principal_to_description.norm(), 1.0, 1e-12);
  EXPECT_NEAR(shape.principal_to_description.toRotationMatrix().determinant(), 1.0, 1e-12);
}

TEST(ClumpPrincipalFrame, ReturnedSpheresHaveADiagonalInertiaTensor) {
  {
    // An L of separate spheres in a tilted plane: the exact path, so round-off only; 1e-6 of the
    // trace is far above it and far below the off-diagonal terms of the description (~0.1).
    SCOPED_TRACE("separate L");
    const Quat tilt(Eigen::AngleAxisd(0.7, Vec3(1, -2, 0.5).normalized()));
    std::vector<ClumpSphere> l_shape;
    for (const auto& [x, y, r] : std::vector<std::array<double, 3>>{
             {0.0, 0.0, 0.002}, {0.0045, 0.0, 0.0021}, {0.009, 0.0, 0.0019}, {0.0, 0.0046, 0.0018}}) {
      l_shape.push_back({tilt * Vec3(x, y, 0.0) + Vec3(0.001, 0.002, -0.003), r});
    }
    expect_principal_frame(l_shape, 1e-6);
  }
  {
    // An overlapping triangle of unequal spheres: recomputed on a grid in the rotated frame, so
    // the grid error of union_mass_properties (~1e-5 of the trace, documented) is in the result;
    // 1e-4 is a factor 10 above it.
    SCOPED_TRACE("overlapping triangle");
    std::vector<ClumpSphere> triangle = {{Vec3(0.0, 0.0, 0.0), 0.003},
                                         {Vec3(0.0048, 0.0007, 0.0002), 0.0026},
                                         {Vec3(0.0019, 0.0043, -0.0011), 0.0022}};
    expect_principal_frame(triangle, 1e-4);
  }
}

// ---- 5. and 6. torque-free rotation ------------------------------------------------------------

/// A single body in empty space: no gravity, no walls.
struct FreeBody {
  Simulation sim;
  BodyShape shape;
  FreeBody(const BodyShape& body_shape, const Vec3& omega_body, double dt)
      : sim([dt] {
          auto s = small_box_settings(dt, 0.1);
          s.gravity_m_s2 = Vec3::Zero();
          return s;
        }()),
        shape(body_shape) {
    const int m = sim.add_material({"bean", density, 5e7, 0.25});
    sim.set_interaction(m, m, {0.5, 0.3, 0.0});
    shape.material = m;
    // Identity orientation: at t = 0 the principal frame is the world frame.
    sim.add_body(sim.add_shape(shape), Vec3::Zero(), Quat::Identity(), Vec3::Zero(), omega_body);
  }
  Vec3 body_frame_momentum() const {
    return sim.body_orientation(0).conjugate() * sim.body_angular_momentum(0);
  }
};

/// Euler's equations of the free rigid body in the body frame, dL/dt = L x (L / I), by RK4.
Vec3 euler_rk4(Vec3 l, const Vec3& inertia, double h, long steps) {
  auto f = [&](const Vec3& x) -> Vec3 { return x.cross(x.cwiseQuotient(inertia)); };
  for (long i = 0; i < steps; ++i) {
    const Vec3 k1 = f(l), k2 = f(l + 0.5 * h * k1), k3 = f(l + 0.5 * h * k2), k4 = f(l + h * k3);
    l += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return l;
}

TEST(ClumpFreeRotation, TumblingAboutTheIntermediateAxisKeepsMomentumAndEnergy) {
  const BodyShape shape = make_clump_shape(asymmetric_overlapping_clump(), density, 0);
  const Vec3 inertia = shape.principal_inertia_kg_m2;  // ascending: index 1 is the intermediate axis
  ASSERT_GT(inertia[1], 1.1 * inertia[0]);
  ASSERT_GT(inertia[2], 1.1 * inertia[1]);

  // Mostly about the intermediate axis, 5 % off it: unstable, it flips with the growth rate
  // lambda = omega sqrt((I2 - I1)(I3 - I2) / (I1 I3)) (tens per second), many times in 1 s.
  const double dt = 1e-5, omega = 100.0;  // |omega| dt = 1e-3
  const Vec3 omega_body = omega * Vec3(0.05, 1.0, 0.05).normalized();
  FreeBody body(shape, omega_body, dt);
  Simulation& sim = body.sim;
  const Vec3 l0 = sim.body_angular_momentum(0);
  const double e0 = sim.rotational_kinetic_energy_J();
  ASSERT_NEAR(e0, 0.5 * omega_body.dot(inertia.cwiseProduct(omega_body)), 1e-14 * e0);

  // Energy: DLM is a symmetric second-order splitting, so it conserves a modified Hamiltonian
  // H + h^2 H_2 and the energy error stays bounded by ~ c (|omega| h)^2 with c of the order of
  // the nested Poisson brackets' 1/12-1/24 times inertia ratios (< 3 here): ~1e-7. The bound
  // 1e-5 = 10 (|omega| h)^2 is two orders above that and far below a first-order drift (which
  // would be ~|omega| h per radian, i.e. 1e-1 after 10^5 steps).
  // World-frame L: torque-free, so only round-off may change it (1e-10 leaves 1e5 x eps).
  // Tumbling: the intermediate component of the body-frame L changes sign.
  // Trajectory: the body-frame L against RK4 of Euler's equations at h / 4 (error ~1e-13). The
  // DLM phase error is ~ (|omega| h)^2 / 12 per radian of motion, amplified by the flips; 1e-3
  // of |L| after 100 rad of motion leaves more than a factor 10.
  const long steps = 100000, sample = 5000;
  double worst_energy = 0.0, worst_l = 0.0, worst_path = 0.0;
  int sign_changes = 0;
  double previous_l2 = body.body_frame_momentum()[1];
  Vec3 reference = inertia.cwiseProduct(omega_body);
  for (long i = 1; i <= steps; ++i) {
    sim.step();
    worst_energy = std::max(worst_energy, std::abs(sim.rotational_kinetic_energy_J() - e0) / e0);
    worst_l = std::max(worst_l, (sim.body_angular_momentum(0) - l0).norm() / l0.norm());
    const double l2 = body.body_frame_momentum()[1];
    if ((l2 > 0.0) != (previous_l2 > 0.0)) ++sign_changes;
    previous_l2 = l2;
    if (i % sample == 0) {
      reference = euler_rk4(reference, inertia, 0.25 * dt, 4 * sample);
      worst_path = std::max(worst_path, (body.body_frame_momentum() - reference).norm() / l0.norm());
    }
  }
  EXPECT_LT(worst_l, 1e-10);
  EXPECT_LT((sim.angular_momentum_about_origin() - l0).norm(), 1e-10 * l0.norm());
  // The angular velocity the body reports is the one of its L: omega = R I^-1 R^T L.
  const Quat& q = sim.body_orientation(0);
  const Vec3 l_from_omega = q * inertia.cwiseProduct(q.conjugate() * sim.body_angular_velocity(0));
  EXPECT_LT((l_from_omega - l0).norm(), 1e-10 * l0.norm());
  EXPECT_LT(worst_energy, 1e-5);
  EXPECT_GE(sign_changes, 1);
  EXPECT_LT(worst_path, 1e-3);
  RecordProperty("worst_energy_error", std::to_string(worst_energy));
  RecordProperty("worst_path_error", std::to_string(worst_path));
  RecordProperty("flips", sign_changes);
}

/// Index of the symmetry axis of a symmetric top: the moment farthest from the other two.
int symmetry_axis(const Vec3& inertia) {
  int best = 0;
  double gap = -1.0;
  for (int k = 0; k < 3; ++k) {
    const double others = inertia.sum() - inertia[k];
    const double g = std::abs(inertia[k] - 0.5 * others);
    if (g > gap) {
      gap = g;
      best = k;
    }
  }
  return best;
}

/// Spins a symmetric top about its symmetry axis (plus a 10 % transverse part) for `time` and
/// returns the measured and the closed-form angle by which the body-frame omega precessed.
std::pair<double, double> precession(const BodyShape& shape, double time) {
  const Vec3 inertia = shape.principal_inertia_kg_m2;
  const int k3 = symmetry_axis(inertia), k1 = (k3 + 1) % 3, k2 = (k3 + 2) % 3;  // right-handed
  const double i1 = 0.5 * (inertia[k1] + inertia[k2]);
  EXPECT_NEAR(inertia[k1], inertia[k2], 1e-4 * i1);  // it is a symmetric top
  const double dt = 1e-5, omega3 = 100.0;
  Vec3 omega_body = Vec3::Zero();
  omega_body[k3] = omega3;
  omega_body[k1] = 0.1 * omega3;
  FreeBody body(shape, omega_body, dt);
  auto transverse_angle = [&] {
    const Vec3 w = body.sim.body_orientation(0).conjugate() * body.sim.body_angular_velocity(0);
    return std::atan2(w[k2], w[k1]);
  };
  const auto steps = static_cast<long>(std::llround(time / dt));
  double unwrapped = 0.0, last = transverse_angle();
  for (long i = 0; i < steps; ++i) {
    body.sim.step();
    const double now = transverse_angle();
    double delta = now - last;
    if (delta > pi) delta -= 2.0 * pi;
    if (delta < -pi) delta += 2.0 * pi;
    unwrapped += delta;  // |Omega| dt < 1e-3 rad per step: no ambiguity
    last = now;
  }
  // Euler: I1 w1' = (I1 - I3) w2 w3, I1 w2' = (I3 - I1) w3 w1, so (w1, w2) turns at
  // Omega = (I3 - I1) / I1 w3 (w3 is constant).
  const double omega_precession = (inertia[k3] - i1) / i1 * omega3;
  return {unwrapped, omega_precession * body.sim.time_s()};
}

TEST(ClumpFreeRotation, SymmetricTopPrecessesAtTheEulerRate) {
  // The DLM rate error is O((|omega| h)^2) ~ 1e-6 relative; 0.5 % catches a wrong rate, sign or
  // axis while leaving room for the 1e-5 asymmetry of the grid-integrated bean.
  {
    // Oblate: an equilateral triangle of separate equal spheres (exact path; I3 > I1, Omega > 0).
    SCOPED_TRACE("oblate triangle");
    const double r = 0.003, a = 1.1 * 2.0 * r / std::sqrt(3.0);
    std::vector<ClumpSphere> spheres;
    for (int k = 0; k < 3; ++k) {
      const double phi = 2.0 * pi * k / 3.0;
      spheres.push_back({Vec3(a * std::cos(phi), a * std::sin(phi), 0.0), r});
    }
    const auto [measured, expected] = precession(make_clump_shape(spheres, density, 0), 0.2);
    EXPECT_GT(std::abs(expected), 2.0 * pi);  // at least one full turn
    EXPECT_NEAR(measured, expected, 5e-3 * std::abs(expected));
  }
  {
    // Prolate: the 60 % bean (I3 < I1, Omega < 0: it precesses the other way).
    SCOPED_TRACE("prolate bean");
    const auto [measured, expected] =
        precession(make_three_sphere_bean(14.61e-3, 8.74e-3, 9.69e-3, density, 0), 0.2);
    EXPECT_LT(expected, -2.0 * pi);
    EXPECT_NEAR(measured, expected, 5e-3 * std::abs(expected));
  }
}

// ---- 7. at rest on a plane ------------------------------------------------------------------------

TEST(ClumpResting, FlatClumpOnAPlaneCarriesItsWeight) {
  // Dropped flat from 1 mm, it bounces (e = 0.5), rocks and settles: the contact springs ring at
  // ~5e3 rad/s with ~20 % damping, decaying in milliseconds, and the bounces are over in ~0.05 s.
  // After 0.4 s the residual motion is far below 0.5 % of the weight, the tolerance.
  const double g = 9.81, r = 0.004;
  const double a = 1.05 * 2.0 * r / std::sqrt(3.0);
  std::vector<ClumpSphere> triangle;
  for (int k = 0; k < 3; ++k) {
    const double phi = 2.0 * pi * k / 3.0 + 0.3;
    triangle.push_back({Vec3(a * std::cos(phi), a * std::sin(phi), 0.0), r * (1.0 - 0.05 * k)});
  }
  struct Case {
    const char* name;
    BodyShape shape;
  };
  for (const Case& c :
       {Case{"unequal triangle", make_clump_shape(triangle, density, 0)},
        Case{"bean on its side", make_three_sphere_bean(14.61e-3, 8.74e-3, 9.69e-3, density, 0)}}) {
    SCOPED_TRACE(c.name);
    Simulation sim(small_box_settings(1e-5, 0.1));
    const int m = sim.add_material({"bean", density, 5e7, 0.25});
    const int w = sim.add_material(acrylic());
    sim.set_interaction(m, m, {0.5, 0.3, 0.05});
    sim.set_interaction(m, w, {0.5, 0.3, 0.05});
    sim.add_plane(floor_plane(w));
    BodyShape shape = c.shape;
    shape.material = m;
    const int s = sim.add_shape(shape);
    // Orient the principal frame back to the description, where the centres lie in z = 0 (the
    // triangle's radii differ, so it lands on its largest sphere and tilts onto the others).
    double largest = 0.0;
    for (const auto& sphere : shape.spheres) largest = std::max(largest, sphere.radius_m);
    const Vec3 lift(0, 0, 0.001 + largest);
    sim.add_body(s, shape.centre_of_mass_in_description_m + lift, shape.principal_to_description);
    sim.run_steps(40000);
    const double weight = sim.body_mass(0) * g;
    const Vec3 on_wall = sim.wall_forces()[sim.plane_element(0)];
    // The force the particles exert on the floor points down and equals the weight.
    EXPECT_NEAR(-on_wall.z(), weight, 5e-3 * weight);
    EXPECT_LT(on_wall.head<2>().norm(), 5e-3 * weight);
    EXPECT_LT(sim.body_velocity(0).norm(), 1e-4);
    // Every sphere carries some of it (it lies flat on all three).
    EXPECT_EQ(sim.neighbor_statistics().wall_contacts, 3u);
  }
}

/// A flat triangle of three touching spheres, face down (normal along z in the world).
BodyShape flat_triangle_clump(double r, int material) {
  const double a = 2.0 * r / std::sqrt(3.0);
  std::vector<ClumpSphere> spheres;
  for (int k = 0; k < 3; ++k) {
    const double phi = 2.0 * pi * k / 3.0;
    spheres.push_back({Vec3(a * std::cos(phi), a * std::sin(phi), 0.0), r});
  }
  return make_clump_shape(spheres, 1200.0, material);
}

/// No gravity, no rolling resistance, a step of 1e-6 s (about 100 steps per contact).
SimulationSettings collision_settings() {
  SimulationSettings settings;
  settings.time_step_s = 1e-6;
  settings.gravity_m_s2 = Vec3::Zero();
  settings.rolling_resistance = RollingResistanceModel::none;
  settings.domain_min_m = Vec3::Constant(-0.05);
  settings.domain_max_m = Vec3::Constant(0.05);
  return settings;
}

TEST(ClumpRestitution, FlatClumpLandingOnThreeSpheresReboundsWithTheInputRestitution) {
  // Three simultaneous parallel contacts share the damping (m* / 3 each): the body rebounds with
  // the input e, as a single sphere does. Without the sharing it came back with 0.28 for 0.5.
  for (const double e : {0.3, 0.5, 0.8}) {
    Simulation sim(collision_settings());
    const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
    const int w = sim.add_material(testing::acrylic());
    sim.set_interaction(m, m, {e, 0.3, 0.0});
    sim.set_interaction(m, w, {e, 0.3, 0.0});
    sim.add_plane(testing::floor_plane(w));
    const double r = 0.004, v = 0.5;
    const BodyShape shape = flat_triangle_clump(r, m);
    sim.add_body(sim.add_shape(shape), Vec3(0, 0, r + 1e-5), shape.principal_to_description, Vec3(0, 0, -v));
    while (sim.body_velocity(0).z() < 0.0 || sim.body_position(0).z() < r) sim.step();
    EXPECT_NEAR(sim.body_velocity(0).z() / v, e, 0.02 * e) << "input e = " << e;
  }
}

TEST(ClumpRestitution, TwoFlatClumpsMeetingFaceToFaceReboundWithTheInputRestitution) {
  const double e = 0.5;
  Simulation sim(collision_settings());
  const int m = sim.add_material({"bean", 1200.0, 5e7, 0.25});
  sim.set_interaction(m, m, {e, 0.3, 0.0});
  const double r = 0.004, v = 0.5;
  const BodyShape shape = flat_triangle_clump(r, m);
  const int s = sim.add_shape(shape);
  // Stacked along z, sphere over sphere, closing at 2 v.
  sim.add_body(s, Vec3(0, 0, -r - 1e-5), shape.principal_to_description, Vec3(0, 0, v));
  sim.add_body(s, Vec3(0, 0, r + 1e-5), shape.principal_to_description, Vec3(0, 0, -v));
  auto gap_rate = [&] {
    const std::size_t top = sim.body_position(0).z() > sim.body_position(1).z() ? 0 : 1;
    return sim.body_velocity(top).z() - sim.body_velocity(1 - top).z();
  };
  while (gap_rate() < 0.0 || std::abs(sim.body_position(0).z() - sim.body_position(1).z()) < 2 * r)
    sim.step();
  EXPECT_NEAR(gap_rate() / (2 * v), e, 0.02 * e);
}

}  // namespace
}  // namespace silo::dem
