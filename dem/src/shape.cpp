#include "silo/dem/shape.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace silo::dem {
namespace {

bool spheres_overlap(const std::vector<ClumpSphere>& spheres) {
  for (std::size_t i = 0; i < spheres.size(); ++i) {
    for (std::size_t j = i + 1; j < spheres.size(); ++j) {
      const double reach = spheres[i].radius_m + spheres[j].radius_m;
      if ((spheres[i].centre_m - spheres[j].centre_m).squaredNorm() < reach * reach) return true;
    }
  }
  return false;
}

/// Exact mass properties of separate spheres: sum of 2/5 m r^2 plus the parallel-axis terms.
MassProperties separate_spheres(const std::vector<ClumpSphere>& spheres, double density) {
  MassProperties mp;
  for (const auto& s : spheres) {
    const double v = 4.0 / 3.0 * pi * s.radius_m * s.radius_m * s.radius_m;
    mp.volume_m3 += v;
    mp.centre_of_mass_m += v * s.centre_m;
  }
  mp.centre_of_mass_m /= mp.volume_m3;
  mp.mass_kg = density * mp.volume_m3;
  for (const auto& s : spheres) {
    const double m = density * 4.0 / 3.0 * pi * s.radius_m * s.radius_m * s.radius_m;
    const Vec3 d = s.centre_m - mp.centre_of_mass_m;
    mp.inertia_kg_m2 += 0.4 * m * s.radius_m * s.radius_m * Mat3::Identity() +
                        m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }
  return mp;
}

}  // namespace

MassProperties union_mass_properties(const std::vector<ClumpSphere>& spheres, double density_kg_m3,
                                     int resolution) {
  if (spheres.empty()) throw std::invalid_argument("a clump needs at least one sphere");
  for (const auto& s : spheres) {
    if (!(s.radius_m > 0.0)) throw std::invalid_argument("clump sphere radius must be positive");
  }
  if (!spheres_overlap(spheres)) return separate_spheres(spheres, density_kg_m3);

  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& s : spheres) {
    lo = lo.cwiseMin(s.centre_m - Vec3::Constant(s.radius_m));
    hi = hi.cwiseMax(s.centre_m + Vec3::Constant(s.radius_m));
  }
  const int n = std::max(resolution, 8);
  const double hx = (hi.x() - lo.x()) / n, hy = (hi.y() - lo.y()) / n;
  const double cell_area = hx * hy;

  // Raw moments of the union about the origin (per unit density).
  double v = 0, sx = 0, sy = 0, sz = 0, sxx = 0, syy = 0, szz = 0, sxy = 0, sxz = 0, syz = 0;
  std::vector<std::pair<double, double>> chords;
  chords.reserve(spheres.size());
  for (int i = 0; i < n; ++i) {
    const double x = lo.x() + (i + 0.5) * hx;
    for (int j = 0; j < n; ++j) {
      const double y = lo.y() + (j + 0.5) * hy;
      chords.clear();
      for (const auto& s : spheres) {
        const double rho2 =
            (x - s.centre_m.x()) * (x - s.centre_m.x()) + (y - s.centre_m.y()) * (y - s.centre_m.y());
        const double r2 = s.radius_m * s.radius_m;
        if (rho2 < r2) {
          const double half = std::sqrt(r2 - rho2);
          chords.emplace_back(s.centre_m.z() - half, s.centre_m.z() + half);
        }
      }
      if (chords.empty()) continue;
      std::sort(chords.begin(), chords.end());
      // Merge overlapping chords and take the exact z-moments of their union.
      double m0 = 0, m1 = 0, m2 = 0;
      double z0 = chords[0].first, z1 = chords[0].second;
      auto close_interval = [&](double a, double b) {
        m0 += b - a;
        m1 += 0.5 * (b * b - a * a);
        m2 += (b * b * b - a * a * a) / 3.0;
      };
      for (std::size_t k = 1; k < chords.size(); ++k) {
        if (chords[k].first <= z1) {
          z1 = std::max(z1, chords[k].second);
        } else {
          close_interval(z0, z1);
          z0 = chords[k].first;
          z1 = chords[k].second;
        }
      }
      close_interval(z0, z1);
      v += cell_area * m0;
      sx += cell_area * x * m0;
      sy += cell_area * y * m0;
      sz += cell_area * m1;
      // Exact cell moments: the mean of x^2 over a cell of width h is x_c^2 + h^2 / 12.
      sxx += cell_area * (x * x + hx * hx / 12.0) * m0;
      syy += cell_area * (y * y + hy * hy / 12.0) * m0;
      szz += cell_area * m2;
      sxy += cell_area * x * y * m0;
      sxz += cell_area * x * m1;
      syz += cell_area * y * m1;
    }
  }
  MassProperties mp;
  mp.volume_m3 = v;
  mp.mass_kg = density_kg_m3 * v;
  const Vec3 c(sx / v, sy / v, sz / v);
  mp.centre_of_mass_m = c;
  // Central second moments, then the inertia tensor I = rho * (tr(S) 1 - S).
  Mat3 s;
  s(0, 0) = sxx - v * c.x() * c.x();
  s(1, 1) = syy - v * c.y() * c.y();
  s(2, 2) = szz - v * c.z() * c.z();
  s(0, 1) = s(1, 0) = sxy - v * c.x() * c.y();
  s(0, 2) = s(2, 0) = sxz - v * c.x() * c.z();
  s(1, 2) = s(2, 1) = syz - v * c.y() * c.z();
  mp.inertia_kg_m2 = density_kg_m3 * (s.trace() * Mat3::Identity() - s);
  return mp;
}

BodyShape make_sphere_shape(double diameter_m, double density_kg_m3, int material, const std::string& name) {
  if (!(diameter_m > 0.0)) throw std::invalid_argument("sphere diameter must be positive");
  if (!(density_kg_m3 > 0.0)) throw std::invalid_argument("density must be positive");
  BodyShape shape;
  shape.name = name;
  shape.material = material;
  const double r = 0.5 * diameter_m;
  shape.spheres = {ClumpSphere{Vec3::Zero(), r}};
  shape.volume_m3 = 4.0 / 3.0 * pi * r * r * r;
  shape.mass_kg = density_kg_m3 * shape.volume_m3;
  shape.principal_inertia_kg_m2 = Vec3::Constant(0.4 * shape.mass_kg * r * r);
  shape.bounding_radius_m = r;
  return shape;
}

BodyShape make_clump_shape(const std::vector<ClumpSphere>& spheres, double density_kg_m3, int material,
                           const std::string& name) {
  if (!(density_kg_m3 > 0.0)) throw std::invalid_argument("density must be positive");
  const MassProperties mp = union_mass_properties(spheres, density_kg_m3);
  Eigen::SelfAdjointEigenSolver<Mat3> eigen(mp.inertia_kg_m2);
  Mat3 axes = eigen.eigenvectors();  // columns: principal axes in the description frame
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);

  BodyShape shape;
  shape.name = name;
  shape.material = material;
  shape.mass_kg = mp.mass_kg;
  shape.volume_m3 = mp.volume_m3;
  shape.principal_inertia_kg_m2 = eigen.eigenvalues();
  shape.principal_to_description = Quat(axes);
  shape.centre_of_mass_in_description_m = mp.centre_of_mass_m;
  for (const auto& s : spheres) {
    const Vec3 local = axes.transpose() * (s.centre_m - mp.centre_of_mass_m);
    shape.spheres.push_back({local, s.radius_m});
    shape.bounding_radius_m = std::max(shape.bounding_radius_m, local.norm() + s.radius_m);
  }
  return shape;
}

BodyShape make_three_sphere_bean(double length_m, double width_m, double thickness_m, double density_kg_m3,
                                 int material) {
  const double d = std::sqrt(width_m * thickness_m);
  if (!(length_m >= d)) {
    throw std::invalid_argument("three-sphere bean: length must be at least sqrt(width thickness)");
  }
  const double r = 0.5 * d;
  const double a = 0.5 * (length_m - d);
  return make_clump_shape({{Vec3(-a, 0, 0), r}, {Vec3(0, 0, 0), r}, {Vec3(a, 0, 0), r}}, density_kg_m3,
                          material, "three-sphere bean");
}

std::vector<double> size_class_factors(double relative_sd, int classes) {
  if (!(relative_sd >= 0.0 && relative_sd <= 0.3))
    throw std::invalid_argument("size distribution: the relative sd must lie in [0, 0.3]");
  if (classes < 1 || classes % 2 == 0)
    throw std::invalid_argument("size distribution: the number of classes must be odd and positive");
  // The standard normal quantile of p, by bisection on Phi(z) = erfc(-z / sqrt 2) / 2 (to 1e-12:
  // a handful of classes, once per run).
  auto quantile = [](double p) {
    double lo = -10.0, hi = 10.0;
    while (hi - lo > 1e-12) {
      const double mid = 0.5 * (lo + hi);
      (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  std::vector<double> z(static_cast<std::size_t>(classes));
  double sum_sq = 0.0;
  for (int k = 0; k < classes; ++k) {
    z[std::size_t(k)] = k == classes / 2 ? 0.0 : quantile((k + 0.5) / classes);  // symmetric: mean 0
    sum_sq += z[std::size_t(k)] * z[std::size_t(k)];
  }
  const double z_rms = classes > 1 ? std::sqrt(sum_sq / classes) : 1.0;
  std::vector<double> factors;
  for (int k = 0; k < classes; ++k) factors.push_back(1.0 + relative_sd * z[std::size_t(k)] / z_rms);
  // Symmetric pairs cancel only to round-off: make the mean exactly 1.
  if (classes > 1)
    for (int k = 0; k < classes / 2; ++k)
      factors[std::size_t(classes - 1 - k)] = 2.0 - factors[std::size_t(k)];
  return factors;
}

}  // namespace silo::dem
