#include "silo/dem/walls.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <utility>

namespace silo::dem {

ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi-region walk of Ericson (2005), section 5.1.5, keeping track of the feature.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a, TriangleFeature::vertex, 0};

  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b, TriangleFeature::vertex, 1};

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return {a + v * ab, TriangleFeature::edge, 0};
  }

  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c, TriangleFeature::vertex, 2};

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return {a + w * ac, TriangleFeature::edge, 2};
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {b + w * (c - b), TriangleFeature::edge, 1};
  }

  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return {a + ab * v + ac * w, TriangleFeature::face, 0};
}

TriangleMeshWall::TriangleMeshWall(std::string name, const SurfaceTriangulation& surface, int material)
    : name_(std::move(name)),
      material_(material),
      vertices_(surface.vertices),
      triangles_(surface.triangles),
      regions_(surface.region) {
  if (!regions_.empty() && regions_.size() != triangles_.size()) {
    throw std::invalid_argument("wall '" + name_ + "': one region tag per triangle expected");
  }
  normals_.reserve(triangles_.size());
  areas_.reserve(triangles_.size());
  for (const auto& t : triangles_) {
    for (const auto v : t) {
      if (v >= vertices_.size()) {
        throw std::invalid_argument("wall '" + name_ + "': triangle refers to a missing vertex");
      }
    }
    const Vec3 cross = (vertices_[t[1]] - vertices_[t[0]]).cross(vertices_[t[2]] - vertices_[t[0]]);
    const double twice_area = cross.norm();
    if (twice_area <= 0.0) throw std::invalid_argument("wall '" + name_ + "': degenerate triangle");
    normals_.push_back(cross / twice_area);
    areas_.push_back(0.5 * twice_area);
  }
  // One id per undirected edge, so that triangles sharing an edge see the same feature.
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> edge_ids;
  triangle_edges_.resize(triangles_.size());
  for (std::size_t t = 0; t < triangles_.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t u = triangles_[t][k], v = triangles_[t][(k + 1) % 3];
      if (u > v) std::swap(u, v);
      const auto [it, inserted] =
          edge_ids.emplace(std::make_pair(u, v), static_cast<std::uint32_t>(edge_ids.size()));
      triangle_edges_[t][k] = it->second;
    }
  }
  num_edges_ = edge_ids.size();
}

Vec3 TriangleMeshWall::centroid(std::size_t t) const {
  const auto& tri = triangles_[t];
  return (vertices_[tri[0]] + vertices_[tri[1]] + vertices_[tri[2]]) / 3.0;
}

void TriangleMeshWall::translate(const Vec3& displacement) {
  for (auto& v : vertices_) v += displacement;
  ++revision_;
}

}  // namespace silo::dem
