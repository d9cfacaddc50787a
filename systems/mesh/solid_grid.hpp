// Inside tests for closed triangle meshes by ray parity along grid columns.
//
// For a regular grid of points, every column of points parallel to x is one ray: its crossings
// with the mesh (triangles bucketed by their y-z bounding box) are sorted, and a point is
// inside when an odd number of crossings lie below its x. One ray per column instead of one
// per point is what makes a 1 mm grid cheap. A ray that passes exactly through an edge or a
// vertex is moved sideways by 1e-9 of the bucket size and cast again, so shared edges are
// never counted twice or not at all. The mesh must be closed (seal_mesh closes a hand).
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "engine/field.hpp"

namespace freehoi {

// Axis-aligned box in metres.
struct Box3 {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  void extend(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  bool empty() const { return (hi.array() <= lo.array()).any(); }
  Box3 intersect(const Box3& o) const {
    Box3 b;
    b.lo = lo.cwiseMax(o.lo);
    b.hi = hi.cwiseMin(o.hi);
    return b;
  }
};

Box3 bounding_box(const PointsXf& vertices);

// A regular grid of cell centres: x = lo.x + (i + 0.5) * pitch, same for y and z.
struct GridSpec {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  double pitch_m = 1e-3;
  int nx = 0, ny = 0, nz = 0;
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny * nz; }
};

// The grid of cells of side pitch_m covering `box` (whole cells, starting at box.lo).
GridSpec grid_over(const Box3& box, double pitch_m);

// 1 for every grid point inside the closed mesh, index (i * ny + j) * nz + k.
std::vector<std::uint8_t> inside_grid(const PointsXf& vertices, const FacesXi& faces,
                                      const GridSpec& grid);

// 1 for every point inside the mesh: InsideTest's vote of three rays per point.
std::vector<std::uint8_t> inside_points(const PointsXf& vertices, const FacesXi& faces,
                                        const PointsXf& points);

// The parity test for many single points against one mesh: the faces are bucketed once.
// Parity does not depend on how the triangles are oriented, so it stays right on the sealed,
// unevenly oriented real meshes where a pseudonormal sign (mesh_distance.hpp) can be wrong.
// A point is inside when its rays along x, y and z (each counting the crossings below the
// point) vote so, two of three (the third ray is cast only when the first two disagree); points
// outside the mesh's bounding box are outside. On a closed mesh every ray agrees; on one that
// sealing left with a hole or a stray flap, one ray's parity is wrong near it, and the vote
// outweighs it. On the reconstructions of 24 synthetic clips, a single x ray put a
// hand 1.4 cm deep in an object that the generalized winding number (|w| > 1/2) said it did not
// enter.
class InsideTest {
 public:
  // Copies the mesh (metres).
  InsideTest(const PointsXf& vertices, const FacesXi& faces);
  ~InsideTest();
  InsideTest(InsideTest&&) noexcept;
  bool inside(const Eigen::Vector3d& p) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace freehoi
