// Basic vocabulary types of the DEM core. Everything is SI: m, kg, s, N, Pa, rad.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>

/// For the contact laws, called once per contact in the force loops: GCC otherwise keeps them
/// out of line (two call sites each) and passes the kinematics through memory; inlined, the quick
/// preset runs about 5 % faster.
#if defined(__GNUC__)
#define SILO_DEM_FORCE_INLINE inline __attribute__((always_inline))
#else
#define SILO_DEM_FORCE_INLINE inline
#endif

namespace silo::dem {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Quat = Eigen::Quaterniond;

/// Global, never reused identifier of a body (sphere or clump) or of one of its spheres.
using GlobalId = std::uint64_t;

inline constexpr double pi = 3.14159265358979323846;

}  // namespace silo::dem
