#include "systems/hand/scripted_placement.hpp"

#include <Eigen/Geometry>
#include <algorithm>

#include "components/clip_meta.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/mesh_distance.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

const std::vector<std::string>& scripted_actions() {
  static const std::vector<std::string> a = {"poke", "push", "lift"};
  return a;
}

namespace {

// Bends joint j by `angle` rad about its flexion axis (towards the palm).
void bend(const HandModel& m, ManoParams& p, int j, double angle) {
  const Eigen::Vector3d axis = bone_axis(m, j).cross(bone_palmar_direction(m, j)).normalized();
  for (int c = 0; c < 3; ++c)
    p.hand_pose[static_cast<std::size_t>(3 * (j - 1) + c)] = static_cast<float>(angle * axis[c]);
}

Eigen::Vector3d vertex_normal(const ObjectMesh& o, Eigen::Index v) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  for (Eigen::Index f = 0; f < o.faces.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (o.faces(f, k) == v) {
        const Eigen::Vector3d a = o.vertices.row(o.faces(f, 0)).cast<double>(),
                              b = o.vertices.row(o.faces(f, 1)).cast<double>(),
                              c = o.vertices.row(o.faces(f, 2)).cast<double>();
        n += (b - a).cross(c - a);
      }
  return n.norm() > 0 ? n.normalized() : Eigen::Vector3d(0, 1, 0);
}

void set_rotation(ManoParams& p, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  for (int c = 0; c < 3; ++c) p.global_rot[static_cast<std::size_t>(c)] = static_cast<float>(r[c]);
}

}  // namespace

ManoParams scripted_placement(const HandModel& m, const ObjectMesh& object,
                              const std::string& action, double max_depth_m) {
  if (std::find(scripted_actions().begin(), scripted_actions().end(), action) ==
      scripted_actions().end())
    throw ComponentError(
        "ClipMeta", "no scripted placement for action group '" + action + "' (poke, push, lift)");
  if (object.vertices.rows() == 0) throw ComponentError("ObjectMesh", "has no vertices");
  ManoParams p;
  p.side = static_cast<std::uint8_t>(m.side);
  Eigen::Index target;
  if (action == "push")
    object.vertices.col(0).maxCoeff(&target);
  else
    object.vertices.col(1).maxCoeff(&target);
  const Eigen::Vector3d point = object.vertices.row(target).cast<double>().transpose();
  Eigen::Vector3d normal = vertex_normal(object, target);
  if (action == "push" && normal.x() < 0.3) normal = Eigen::Vector3d::UnitX();
  if (action != "push" && normal.y() < 0.3) normal = Eigen::Vector3d::UnitY();
  const Eigen::Vector3d palmar = palmar_direction(m);
  // Keypoints (21 order): 5 index MCP, 8 index tip; palm centre ~ mean of wrist and MCPs.
  auto palm_centre = [](const HandPose& h) {
    return Eigen::Vector3d(((h.joints.row(0) + h.joints.row(5) + h.joints.row(9) +
                             h.joints.row(13) + h.joints.row(17)) /
                            5.0f)
                               .cast<double>()
                               .transpose());
  };
  Eigen::Vector3d anchor_target;
  if (action == "poke") {
    for (int j : {4, 5, 6, 7, 8, 9, 10, 11, 12}) bend(m, p, j, 1.3);
    for (int j : {14, 15}) bend(m, p, j, 0.6);
    const HandPose local = pose_hand(m, p);
    const Eigen::Vector3d finger =
        (local.joints.row(8) - local.joints.row(5)).cast<double>().transpose().normalized();
    set_rotation(p, Eigen::Quaterniond::FromTwoVectors(finger, -normal).toRotationMatrix());
    anchor_target = point - 1e-3 * normal;
    const HandPose rotated = pose_hand(m, p);
    const Eigen::Vector3d tip = rotated.joints.row(8).cast<double>().transpose();
    for (int c = 0; c < 3; ++c)
      p.transl[static_cast<std::size_t>(c)] = static_cast<float>(anchor_target[c] - tip[c]);
  } else {
    if (action == "lift")
      for (int j = 1; j < 16; ++j)
        if (j != 13) bend(m, p, j, 0.55);
    set_rotation(p, Eigen::Quaterniond::FromTwoVectors(palmar, -normal).toRotationMatrix());
    const HandPose rotated = pose_hand(m, p);
    // The palm's skin is about 1.5 cm in front of the palm's joints.
    anchor_target = point + 0.014 * normal;
    const Eigen::Vector3d c = palm_centre(rotated);
    for (int k = 0; k < 3; ++k)
      p.transl[static_cast<std::size_t>(k)] = static_cast<float>(anchor_target[k] - c[k]);
  }
  // Walk out of the object.
  const ObjectMesh sealed = seal_mesh(object);
  const MeshDistance surface(sealed.vertices.cast<double>(), sealed.faces);
  for (int step = 0; step < 40; ++step) {
    const HandPose h = pose_hand(m, p);
    Eigen::Vector3d push = Eigen::Vector3d::Zero();
    double deepest = 0;
    for (Eigen::Index v = 0; v < h.vertices.rows(); ++v) {
      const ClosestPoint cp = surface.closest(h.vertices.row(v).cast<double>().transpose());
      if (cp.signed_distance < 0) {
        deepest = std::max(deepest, cp.distance);
        push += cp.point - h.vertices.row(v).cast<double>().transpose();
      }
    }
    if (deepest <= max_depth_m || push.norm() == 0) break;
    const Eigen::Vector3d d = 5e-4 * push.normalized();
    for (int c = 0; c < 3; ++c) p.transl[static_cast<std::size_t>(c)] += static_cast<float>(d[c]);
  }
  return p;
}

System make_scripted_placement_system(std::shared_ptr<const HandModel> model) {
  System s = make_system("scripted_placement",
                         [model](const ObjectMesh& object, const ClipMeta& meta, ManoParams& out) {
                           out = scripted_placement(*model, object, meta.action_group);
                         });
  s.settings = {{"model", model->name}, {"max_depth_m", 2e-3}};
  return s;
}

}  // namespace freehoi
