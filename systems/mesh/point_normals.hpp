// Normals of a point cloud that has no faces (the contact zone, a scan), with PCL.
//
// Each point's normal is the least-variance direction of its k nearest neighbours' covariance
// (PCL's NormalEstimation: the eigenvector of the smallest eigenvalue), turned to face
// `viewpoint` (n . (viewpoint - p) >= 0). Units: points and viewpoint in the same frame, any
// length unit; normals unit length, NaN rows where a point has fewer than 3 neighbours.
#pragma once

#include <Eigen/Core>

#include "engine/field.hpp"

namespace freehoi {

// points (N, 3); k >= 3. Pure; nothing is kept.
PointsXd estimate_normals(const PointsXd& points, const Eigen::Vector3d& viewpoint, int k = 12);

}  // namespace freehoi
