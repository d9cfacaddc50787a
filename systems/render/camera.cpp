#include "systems/render/camera.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

namespace freehoi {

Eigen::Matrix3d PinholeCamera::K() const {
  Eigen::Matrix3d k;
  k << fx, 0, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Eigen::Vector2d PinholeCamera::project(const Eigen::Vector3d& world) const {
  const Eigen::Vector3d c = to_camera(world);
  return {fx * c.x() / c.z() + cx, fy * c.y() / c.z() + cy};
}

PinholeCamera PinholeCamera::look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                     const Eigen::Vector3d& up, double fov_y_deg, int width,
                                     int height) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(up);  // image +y is down: y = z x x = -up
  if (x.norm() < 1e-9) throw std::invalid_argument("look_at: up is parallel to the view direction");
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  PinholeCamera cam;
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = y.transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * eye;
  cam.width = width;
  cam.height = height;
  cam.fy = 0.5 * height / std::tan(0.5 * fov_y_deg * M_PI / 180.0);
  cam.fx = cam.fy;
  cam.cx = 0.5 * (width - 1);
  cam.cy = 0.5 * (height - 1);
  return cam;
}

PinholeCamera PinholeCamera::framing(const PointsXf& points, const Eigen::Vector3d& view_dir,
                                     const Eigen::Vector3d& up, int width, int height,
                                     double fov_y_deg) {
  if (points.rows() == 0) throw std::invalid_argument("framing: no points");
  const Eigen::Vector3d lo = points.colwise().minCoeff().cast<double>().transpose();
  const Eigen::Vector3d hi = points.colwise().maxCoeff().cast<double>().transpose();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 1e-4);
  const double half = 0.5 * fov_y_deg * M_PI / 180.0 * std::min(1.0, double(width) / height);
  const double distance = 1.1 * radius / std::sin(half);
  return look_at(centre - distance * view_dir.normalized(), centre, up, fov_y_deg, width, height);
}

}  // namespace freehoi
