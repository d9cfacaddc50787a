#include "systems/recon/instantmesh_frame.hpp"

#include <cmath>

namespace freehoi {

PinholeCamera instantmesh_camera(double elevation_deg, int width, int height, double azimuth_deg,
                                 double distance, double fov_deg) {
  const double e = elevation_deg * M_PI / 180, a = azimuth_deg * M_PI / 180;
  // Azimuth 0: on -y. Turning by a about z moves the camera towards +x.
  const Eigen::Vector3d eye(distance * std::cos(e) * std::sin(a),
                            -distance * std::cos(e) * std::cos(a), distance * std::sin(e));
  return PinholeCamera::look_at(eye, Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), fov_deg,
                                width, height);
}

Eigen::Matrix3d canonical_from_y_up() {
  Eigen::Matrix3d Q;
  Q << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  return Q;
}

}  // namespace freehoi
