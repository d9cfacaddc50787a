// A pinhole camera in OpenCV's convention: x_cam = R x_world + t (metres), +z forward, +y down
// in the image; pixel (u, v) = (fx x/z + cx, fy y/z + cy), pixel centres at integer (u, v).
#pragma once

#include <Eigen/Core>

#include "engine/field.hpp"

namespace freehoi {

struct PinholeCamera {
  double fx = 500, fy = 500;                        // focal lengths, pixels
  double cx = 0, cy = 0;                            // principal point, pixels
  int width = 0, height = 0;                        // image size, pixels
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // world -> camera rotation
  Eigen::Vector3d t = Eigen::Vector3d::Zero();      // world -> camera translation, metres

  Eigen::Matrix3d K() const;
  Eigen::Vector3d to_camera(const Eigen::Vector3d& world) const { return R * world + t; }
  Eigen::Vector2d project(const Eigen::Vector3d& world) const;

  // A camera at `eye` looking at `target` with `up` pointing up in the image; vertical field
  // of view in degrees.
  static PinholeCamera look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up, double fov_y_deg, int width, int height);
  // A camera looking along `view_dir` that frames all `points` (their bounding sphere) with a
  // margin.
  static PinholeCamera framing(const PointsXf& points, const Eigen::Vector3d& view_dir,
                               const Eigen::Vector3d& up, int width, int height,
                               double fov_y_deg = 30);
};

}  // namespace freehoi
