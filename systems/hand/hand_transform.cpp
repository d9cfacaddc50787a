#include "systems/hand/hand_transform.hpp"

#include <Eigen/Geometry>

namespace freehoi {

ManoParams transform_hand(const HandModel& model, const ManoParams& h, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& t) {
  ManoParams out = h;
  const Eigen::Vector3d g(h.global_rot[0], h.global_rot[1], h.global_rot[2]);
  const Eigen::Matrix3d G = g.norm() > 0
                                ? Eigen::AngleAxisd(g.norm(), g.normalized()).toRotationMatrix()
                                : Eigen::Matrix3d::Identity();
  const Eigen::AngleAxisd moved(R * G);
  const Eigen::Vector3d rot = moved.angle() * moved.axis();
  // The shaped rest root joint: joint_template + joint_shape_dirs beta, row 0.
  Eigen::Vector3d j0 = model.joint_template.row(0).transpose();
  for (int c = 0; c < 3; ++c)
    for (int i = 0; i < 10; ++i)
      j0[c] += model.joint_shape_dirs(c, i) * h.beta[static_cast<std::size_t>(i)];
  const Eigen::Vector3d tr(h.transl[0], h.transl[1], h.transl[2]);
  const Eigen::Vector3d moved_t = R * (j0 + tr) + t - j0;
  for (int c = 0; c < 3; ++c) {
    out.global_rot[static_cast<std::size_t>(c)] = static_cast<float>(rot[c]);
    out.transl[static_cast<std::size_t>(c)] = static_cast<float>(moved_t[c]);
  }
  return out;
}

}  // namespace freehoi
