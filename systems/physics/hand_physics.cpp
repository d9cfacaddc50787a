#include "systems/physics/hand_physics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "systems/hand/hand_parts.hpp"

namespace freehoi {

namespace {

constexpr double kDeg = M_PI / 180.0;

// Distance from x to segment [a, b] and the segment parameter of the closest point.
double segment_distance(const Eigen::Vector3d& x, const Eigen::Vector3d& a,
                        const Eigen::Vector3d& b, double* t_out = nullptr) {
  const Eigen::Vector3d d = b - a;
  const double t = std::clamp((x - a).dot(d) / std::max(d.squaredNorm(), 1e-18), 0.0, 1.0);
  if (t_out) *t_out = t;
  return (x - (a + t * d)).norm();
}

// Position of MANO joint j in the 21-keypoint order.
int keypoint_of_joint(int j) {
  for (int k = 0; k < 21; ++k)
    if (HandModel::kKeypointOrder[static_cast<std::size_t>(k)] == j) return k;
  return -1;
}

}  // namespace

AnatomyLimits anatomy_limits(const HandModel& m) {
  AnatomyLimits a;
  a.frame[0].setIdentity();
  a.limits[0].setZero();
  for (int j = 1; j < 16; ++j) {
    const Eigen::Vector3d twist = bone_axis(m, j), palmar = bone_palmar_direction(m, j);
    const Eigen::Vector3d bend = twist.cross(palmar).normalized();
    a.frame[static_cast<std::size_t>(j)].col(0) = twist;
    a.frame[static_cast<std::size_t>(j)].col(1) = palmar;
    a.frame[static_cast<std::size_t>(j)].col(2) = bend;
    Eigen::Matrix<double, 3, 2> L = Eigen::Matrix<double, 3, 2>::Zero();
    const bool mcp = j == 1 || j == 4 || j == 7 || j == 10;
    if (j == 13)
      L << -45, 45, -15, 45, 0, 45;
    else if (j == 14)
      L << 0, 0, -10, 10, 0, 90;
    else if (j == 15)
      L << 0, 0, 0, 0, 0, 90;
    else if (mcp)
      L << 0, 0, -5, 5, 0, 90;
    else
      L << 0, 0, 0, 0, 0, 90;
    a.limits[static_cast<std::size_t>(j)] = L * kDeg;
  }
  return a;
}

SelfCollisionProxy self_collision_proxy(const HandModel& m) {
  SelfCollisionProxy s;
  // Finger bones: keypoint k -> k + 1 along each finger; palm: wrist -> each MCP.
  for (int f = 0; f < 5; ++f)
    for (int k = 0; k < 3; ++k) s.capsules.push_back({1 + 4 * f + k, 2 + 4 * f + k, 0});
  for (int f = 1; f < 5; ++f) s.capsules.push_back({0, 1 + 4 * f, 0});
  const HandPose rest = pose_hand(m, ManoParams{});
  const PointsXd kp = rest.joints.cast<double>();
  const PointsXd V = m.v_template;
  auto point = [&](int k) { return Eigen::Vector3d(kp.row(k).transpose()); };
  const Eigen::Index nv = m.num_vertices();
  std::vector<int> owner(static_cast<std::size_t>(nv));
  for (Eigen::Index v = 0; v < nv; ++v) {
    Eigen::Index j;
    m.weights.row(v).maxCoeff(&j);
    const Eigen::Vector3d x = V.row(v).transpose();
    if (j != 0) {
      const int k = keypoint_of_joint(static_cast<int>(j));
      for (std::size_t c = 0; c < s.capsules.size(); ++c)
        if (s.capsules[c].a == k) owner[static_cast<std::size_t>(v)] = static_cast<int>(c);
    } else {
      double best = 1e9;
      for (std::size_t c = 15; c < s.capsules.size(); ++c) {
        const double d = segment_distance(x, point(s.capsules[c].a), point(s.capsules[c].b));
        if (d < best) best = d, owner[static_cast<std::size_t>(v)] = static_cast<int>(c);
      }
    }
  }
  // Radius: 0.8 x the 25th percentile of the owned vertices' distances to the axis (a proxy
  // inside the skin, so neighbouring fingers at rest do not touch).
  for (std::size_t c = 0; c < s.capsules.size(); ++c) {
    std::vector<double> d;
    for (Eigen::Index v = 0; v < nv; ++v)
      if (owner[static_cast<std::size_t>(v)] == static_cast<int>(c))
        d.push_back(
            segment_distance(V.row(v).transpose(), point(s.capsules[c].a), point(s.capsules[c].b)));
    std::sort(d.begin(), d.end());
    s.capsules[c].radius = d.empty() ? 0.0 : 0.8 * d[d.size() / 4];
  }
  s.active.assign(static_cast<std::size_t>(nv), 0);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Capsule& own = s.capsules[static_cast<std::size_t>(owner[static_cast<std::size_t>(v)])];
    for (std::size_t c = 0; c < s.capsules.size(); ++c) {
      const Capsule& cap = s.capsules[c];
      const bool adjacent = cap.a == own.a || cap.a == own.b || cap.b == own.a || cap.b == own.b;
      if (adjacent) continue;
      const double d = segment_distance(V.row(v).transpose(), point(cap.a), point(cap.b));
      if (d < cap.radius + 1e-3) continue;  // touching at rest: not a collision
      s.active[static_cast<std::size_t>(v)] |= 1u << c;
    }
  }
  return s;
}

HandPhysics make_hand_physics(const HandModel& model) {
  HandPhysics p;
  p.seal = seal_topology(model.v_template.cast<float>(), model.faces);
  p.anatomy = anatomy_limits(model);
  p.self = self_collision_proxy(model);
  p.sealed_surface = std::make_shared<const MeshDistance>(
      sealed_positions(p.seal, model.v_template.cast<double>()), p.seal.faces);
  return p;
}

}  // namespace freehoi
