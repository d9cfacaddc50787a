#include "systems/hand/scripted_placement.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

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

nlohmann::json PlacementVariation::to_json() const {
  return {{"approach", {approach.x(), approach.y(), approach.z()}},
          {"contact_part", contact_part},
          {"press_m", press_m},
          {"roll_rad", roll_rad},
          {"curl", curl}};
}

namespace {

Eigen::Vector3d script_direction(const std::string& action) {
  return action == "push" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
}

void check_action(const std::string& action) {
  if (std::find(scripted_actions().begin(), scripted_actions().end(), action) ==
      scripted_actions().end())
    throw ComponentError(
        "ClipMeta", "no scripted placement for action group '" + action + "' (poke, push, lift)");
}

}  // namespace

PlacementVariation random_placement_variation(const std::string& action, std::uint64_t seed) {
  check_action(action);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr double kPi = 3.14159265358979323846;
  PlacementVariation v;
  // Uniform over the spherical cap: cos(theta) uniform in [cos 60 deg, 1].
  const Eigen::Vector3d axis = script_direction(action);
  const double cos_t = 1.0 - u(rng) * (1.0 - std::cos(kPi / 3)), phi = 2 * kPi * u(rng);
  const double sin_t = std::sqrt(std::max(0.0, 1.0 - cos_t * cos_t));
  const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
  v.approach = cos_t * axis + sin_t * (std::cos(phi) * e1 + std::sin(phi) * e2);
  const double part = u(rng);
  v.contact_part = action == "poke" ? (part < 0.7 ? "index" : "middle") : "palm";
  v.press_m = 3e-3 * u(rng);
  const double roll = action == "lift" ? kPi : kPi / 4;
  v.roll_rad = roll * (2 * u(rng) - 1);
  const double c = u(rng);
  v.curl = action == "poke" ? 0.8 + 0.4 * c : action == "push" ? 0.3 * c : 0.6 + 0.9 * c;
  return v;
}

ManoParams scripted_placement(const HandModel& m, const ObjectMesh& object,
                              const std::string& action, double max_depth_m) {
  PlacementVariation v;
  if (action == "push") v.curl = 0;  // the script's push is a flat hand
  return scripted_placement(m, object, action, v, max_depth_m);
}

ManoParams scripted_placement(const HandModel& m, const ObjectMesh& object,
                              const std::string& action, const PlacementVariation& variation,
                              double max_depth_m) {
  check_action(action);
  if (object.vertices.rows() == 0) throw ComponentError("ObjectMesh", "has no vertices");
  const ObjectMesh sealed = seal_mesh(object);
  const MeshDistance surface(sealed.vertices.cast<double>(), sealed.faces);
  return scripted_placement(m, object, action, variation, surface, max_depth_m);
}

ManoParams scripted_placement(const HandModel& m, const ObjectMesh& object,
                              const std::string& action, const PlacementVariation& variation,
                              const MeshDistance& surface, double max_depth_m) {
  check_action(action);
  if (object.vertices.rows() == 0) throw ComponentError("ObjectMesh", "has no vertices");
  const std::string part = variation.contact_part.empty() ? (action == "poke" ? "index" : "palm")
                                                          : variation.contact_part;
  if (action == "poke" ? (part != "index" && part != "middle") : part != "palm")
    throw std::invalid_argument("scripted_placement: contact part '" + part + "' for action '" +
                                action + "' (poke: index or middle; push, lift: palm)");
  ManoParams p;
  p.side = static_cast<std::uint8_t>(m.side);
  const Eigen::Vector3d direction =
      variation.approach.norm() > 0 ? variation.approach.normalized() : script_direction(action);
  Eigen::Index target = 0;
  double furthest = -std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < object.vertices.rows(); ++v) {
    const double d = object.vertices.row(v).cast<double>().dot(direction.transpose());
    if (d > furthest) furthest = d, target = v;
  }
  const Eigen::Vector3d point = object.vertices.row(target).cast<double>().transpose();
  Eigen::Vector3d normal = vertex_normal(object, target);
  if (normal.dot(direction) < 0.3) normal = direction;
  const Eigen::Vector3d palmar = palmar_direction(m);
  // Keypoints (21 order): 5 index MCP, 8 index tip, 9 middle MCP, 12 middle tip; palm centre ~
  // mean of wrist and MCPs.
  auto palm_centre = [](const HandPose& h) {
    return Eigen::Vector3d(((h.joints.row(0) + h.joints.row(5) + h.joints.row(9) +
                             h.joints.row(13) + h.joints.row(17)) /
                            5.0f)
                               .cast<double>()
                               .transpose());
  };
  const Eigen::Matrix3d roll(Eigen::AngleAxisd(variation.roll_rad, normal));
  const double k = variation.curl;
  Eigen::Vector3d anchor_target;
  if (action == "poke") {
    // Joints (16 order): 1-3 index, 4-6 middle, 7-9 little, 10-12 ring, 13-15 thumb.
    const bool index = part == "index";
    for (int j : {7, 8, 9, 10, 11, 12}) bend(m, p, j, 1.3 * k);
    for (int j : {1, 2, 3, 4, 5, 6})
      if ((j <= 3) != index) bend(m, p, j, 1.3 * k);
    for (int j : {14, 15}) bend(m, p, j, 0.6 * k);
    const int mcp = index ? 5 : 9, tip_joint = index ? 8 : 12;
    const HandPose local = pose_hand(m, p);
    const Eigen::Vector3d finger = (local.joints.row(tip_joint) - local.joints.row(mcp))
                                       .cast<double>()
                                       .transpose()
                                       .normalized();
    set_rotation(p, roll * Eigen::Quaterniond::FromTwoVectors(finger, -normal).toRotationMatrix());
    anchor_target = point - variation.press_m * normal;
    const HandPose rotated = pose_hand(m, p);
    const Eigen::Vector3d tip = rotated.joints.row(tip_joint).cast<double>().transpose();
    for (int c = 0; c < 3; ++c)
      p.transl[static_cast<std::size_t>(c)] = static_cast<float>(anchor_target[c] - tip[c]);
  } else {
    const double angle = action == "lift" ? 0.55 : 0.35;
    if (k != 0)
      for (int j = 1; j < 16; ++j)
        if (j != 13) bend(m, p, j, angle * k);
    set_rotation(p, roll * Eigen::Quaterniond::FromTwoVectors(palmar, -normal).toRotationMatrix());
    const HandPose rotated = pose_hand(m, p);
    // The palm's skin is about 1.5 cm in front of the palm's joints (the script: 1 mm pressed).
    anchor_target = point + (0.014 + (1e-3 - variation.press_m)) * normal;
    const Eigen::Vector3d c = palm_centre(rotated);
    for (int i = 0; i < 3; ++i)
      p.transl[static_cast<std::size_t>(i)] = static_cast<float>(anchor_target[i] - c[i]);
  }
  // Walk out of the object.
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

System make_varied_placement_system(std::shared_ptr<const HandModel> model, std::uint64_t seed) {
  System s = make_system("varied_placement", [model, seed](EntityId id, const ObjectMesh& object,
                                                           const ClipMeta& meta, ManoParams& out) {
    out = scripted_placement(*model, object, meta.action_group,
                             random_placement_variation(meta.action_group, id ^ seed));
  });
  s.settings = {{"model", model->name}, {"max_depth_m", 2e-3}, {"seed", seed}};
  return s;
}

}  // namespace freehoi
