// Closest points and signed distances to a triangle mesh, for the physical losses and metrics.
//
// Closest triangle: a bounding-volume hierarchy over the triangles (Eigen's KdBVH, searched
// best-first with BVMinimize), bounded from the start by a face of the nearest vertex (a
// nanoflann k-d tree over the vertices). Sign: the angle-weighted pseudonormal of the closest
// feature (face, edge or vertex; Baerentzen & Aanaes 2005), which is exact for closed,
// consistently oriented (outward) meshes; vertices at identical positions are welded first so
// seams do not break it. Negative inside.
#pragma once

#include <array>
#include <memory>

#include "engine/field.hpp"

namespace freehoi {

struct ClosestPoint {
  double distance = 0;         // metres, >= 0
  double signed_distance = 0;  // metres, < 0 inside
  int face = -1;
  std::array<double, 3> barycentric{};  // of the closest point in the face's three vertices
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
};

class MeshDistance {
 public:
  // Copies what it needs. Throws std::invalid_argument for an empty mesh or bad face indices.
  MeshDistance(const PointsXd& vertices, const FacesXi& faces);
  ~MeshDistance();
  MeshDistance(MeshDistance&&) noexcept;
  MeshDistance& operator=(MeshDistance&&) noexcept;

  // The same mesh with its vertices at new positions (a posed hand; `vertices` (V, 3) metres,
  // the same V): keeps the faces and the welding of this one (vertices welded here stay
  // welded), recomputes normals and the hierarchy, without the nearest-vertex bound (for a few
  // queries per pose; the answers are the same). Cheaper than constructing anew. Throws
  // std::invalid_argument for another vertex count.
  MeshDistance moved_to(const PointsXd& vertices) const;

  ClosestPoint closest(const Eigen::Vector3d& p) const;
  double signed_distance(const Eigen::Vector3d& p) const { return closest(p).signed_distance; }
  const FacesXi& faces() const;

 private:
  struct Impl;
  explicit MeshDistance(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Closest point on triangle (a, b, c) to p, with barycentric coordinates (Ericson, Real-Time
// Collision Detection, 5.1.5).
Eigen::Vector3d closest_point_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                          const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                          std::array<double, 3>* barycentric = nullptr);

}  // namespace freehoi
