// Walls: triangle meshes (with face, edge and vertex contacts) and analytic planes, optionally
// moving with a prescribed velocity (a sliding gate). Every triangle and plane accumulates the
// impulse of the contacts it carries, for a later time-averaged traction.
#pragma once

#include "silo/dem/surface_triangulation.hpp"
#include "silo/dem/types.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace silo::dem {

class CheckpointWriter;
class CheckpointReader;

/// Which feature of a triangle is closest to a point.
enum class TriangleFeature : std::uint8_t { face, edge, vertex };

struct ClosestPoint {
  Vec3 point;
  TriangleFeature feature;
  std::uint8_t index;  ///< edge (0: v0-v1, 1: v1-v2, 2: v2-v0) or vertex (0, 1, 2)
};

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5),
/// with the feature it lies on.
ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// A triangle mesh wall with its topology: shared edges and vertices have one identity each, so a
/// sphere touching two triangles along their common edge feels one contact, not two.
class TriangleMeshWall {
public:
  TriangleMeshWall(std::string name, const SurfaceTriangulation& surface, int material);

  const std::string& name() const { return name_; }
  int material() const { return material_; }
  std::size_t num_triangles() const { return triangles_.size(); }
  std::size_t num_vertices() const { return vertices_.size(); }
  std::size_t num_edges() const { return num_edges_; }

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::array<std::uint32_t, 3>& triangle(std::size_t t) const { return triangles_[t]; }
  /// Global edge id of edge k of triangle t.
  std::uint32_t edge_id(std::size_t t, int k) const { return triangle_edges_[t][k]; }
  const Vec3& face_normal(std::size_t t) const { return normals_[t]; }
  /// Signed distance of x from the plane of triangle t: no point of the triangle is nearer.
  double plane_distance(std::size_t t, const Vec3& x) const {
    return (x - vertices_[triangles_[t][0]]).dot(normals_[t]);
  }
  double area(std::size_t t) const { return areas_[t]; }
  int region(std::size_t t) const { return regions_.empty() ? -1 : regions_[t]; }
  Vec3 centroid(std::size_t t) const;

  /// Prescribed translation velocity (m/s); the mesh moves rigidly by velocity * dt every step.
  const Vec3& velocity() const { return velocity_; }
  void set_velocity(const Vec3& v) { velocity_ = v; }
  void translate(const Vec3& displacement);

  bool enabled() const { return enabled_; }
  void set_enabled(bool on) {
    if (on != enabled_) ++revision_;
    enabled_ = on;
  }
  /// Changes whenever the wall moves or is switched on or off: what the neighbour search binned
  /// is still valid while the revision is the same.
  std::uint64_t revision() const { return revision_; }

  /// Where the mesh is, how it moves and whether it is on (checkpoint.hpp); the topology is the
  /// set-up, checked on loading.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);
  /// A hash of the mesh's shape (topology, normals, areas, regions): what moving it leaves alone.
  std::uint64_t shape_fingerprint() const;

private:
  std::string name_;
  int material_;
  std::vector<Vec3> vertices_;
  std::vector<std::array<std::uint32_t, 3>> triangles_;
  std::vector<std::array<std::uint32_t, 3>> triangle_edges_;
  std::vector<Vec3> normals_;
  std::vector<double> areas_;
  std::vector<int> regions_;
  std::size_t num_edges_ = 0;
  Vec3 velocity_ = Vec3::Zero();
  bool enabled_ = true;
  std::uint64_t revision_ = 0;
};

/// An infinite plane wall; particles on the side the normal points to are in contact when their
/// centre is closer than their radius.
struct PlaneWall {
  std::string name;
  Vec3 point_m;
  Vec3 normal;  ///< unit
  int material = 0;
  Vec3 velocity = Vec3::Zero();
  bool enabled = true;
};

/// Impulse carried by one wall element (a triangle or a plane) since the last reset: the time
/// integral of the force the particles exert on it, and of that force's moment about the origin.
/// Divided by the window length it is the mean force, so the total is kept exactly.
struct WallImpulse {
  Vec3 impulse_N_s = Vec3::Zero();
  Vec3 moment_impulse_N_m_s = Vec3::Zero();
};

}  // namespace silo::dem
