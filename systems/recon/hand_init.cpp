#include "systems/recon/hand_init.hpp"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "systems/hand/hand_forward.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/physics/hand_physics.hpp"

namespace freehoi {

namespace {

// The 21 keypoints of the hand model (joints and the five fingertip vertices) for the
// parameters, skinning only the fingertips.
template <class T>
void keypoints21(const HandModel& m, const double* beta, const T* pose, const T* rot,
                 const T* transl, T* out) {
  std::array<T, 10> b;
  for (int i = 0; i < 10; ++i) b[static_cast<std::size_t>(i)] = T(beta[i]);
  hand_detail::Kinematics<T> k;
  hand_detail::kinematics(m, b.data(), pose, rot, transl, k);
  const bool pose_blend = m.pose_dirs.rows() > 0;
  for (int i = 0; i < 21; ++i) {
    const int j = HandModel::kKeypointOrder[static_cast<std::size_t>(i)];
    if (j < 16) {
      for (int c = 0; c < 3; ++c) out[3 * i + c] = k.joints[static_cast<std::size_t>(j)][c];
      continue;
    }
    const Eigen::Index v = m.tip_vertices[static_cast<std::size_t>(j - 16)];
    Eigen::Matrix<T, 3, 1> x;
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index row = 3 * v + c;
      T s = T(m.v_template(v, c));
      for (int q = 0; q < 10; ++q) s += m.shape_dirs(row, q) * beta[q];
      if (pose_blend)
        for (int q = 0; q < 135; ++q)
          s += m.pose_dirs(row, q) * k.features[static_cast<std::size_t>(q)];
      x[c] = s;
    }
    hand_detail::skin_vertex(m, k, v, x, out + 3 * i);
  }
}

struct ReprojectionCost {
  const HandModel& model;
  const double* beta;
  double fx, fy, cx, cy;
  Keypoints2d target;
  std::array<double, 21> weight;
  template <class T>
  bool operator()(const T* pose, const T* rot, const T* transl, T* residual) const {
    T kp[63];
    keypoints21(model, beta, pose, rot, transl, kp);
    for (int i = 0; i < 21; ++i) {
      const T z = kp[3 * i + 2];
      if (!(z > T(1e-4))) {  // behind the camera: a large, smooth penalty
        residual[2 * i] = T(1e3) * (T(1e-4) - z) * T(weight[static_cast<std::size_t>(i)]);
        residual[2 * i + 1] = T(0);
        continue;
      }
      residual[2 * i] = T(weight[static_cast<std::size_t>(i)]) *
                        (T(fx) * kp[3 * i] / z + T(cx) - T(target(i, 0)));
      residual[2 * i + 1] = T(weight[static_cast<std::size_t>(i)]) *
                            (T(fy) * kp[3 * i + 1] / z + T(cy) - T(target(i, 1)));
    }
    return true;
  }
};

struct PosePriorCost {
  double w;
  std::array<double, 45> prior;
  template <class T>
  bool operator()(const T* pose, T* residual) const {
    for (int i = 0; i < 45; ++i)
      residual[i] = T(w) * (pose[i] - T(prior[static_cast<std::size_t>(i)]));
    return true;
  }
};

// The anatomy limits of L_phy's anatomy term (hand_physics.hpp) as residuals in pixels: w times
// each angle's excess beyond its limit (radians), 0 inside.
struct AnatomyCost {
  AnatomyLimits limits;
  double w;  // pixels per radian beyond a limit
  template <class T>
  bool operator()(const T* pose, T* residual) const {
    for (int j = 1; j < 16; ++j) {
      const Eigen::Matrix3d& F = limits.frame[static_cast<std::size_t>(j)];
      for (int c = 0; c < 3; ++c) {
        T a = T(F(0, c)) * pose[3 * (j - 1)] + T(F(1, c)) * pose[3 * (j - 1) + 1] +
              T(F(2, c)) * pose[3 * (j - 1) + 2];
        const double lo = limits.limits[static_cast<std::size_t>(j)](c, 0),
                     hi = limits.limits[static_cast<std::size_t>(j)](c, 1);
        T r = T(0);
        if (a > T(hi)) r = a - T(hi);
        if (a < T(lo)) r = T(lo) - a;
        residual[3 * (j - 1) + c] = T(w) * r;
      }
    }
    return true;
  }
};

// Each joint's axis-angle as the same rotation with an angle in [0, pi]: the solver walks in
// axis-angle space, where a joint can wind several turns and still land on its keypoint.
void wrap_axis_angles(std::array<double, 45>& pose) {
  for (int j = 0; j < 15; ++j) {
    Eigen::Map<Eigen::Vector3d> v(pose.data() + 3 * j);
    const double a = v.norm();
    if (a <= M_PI) continue;
    double w = std::fmod(a, 2 * M_PI);
    if (w > M_PI) w -= 2 * M_PI;  // the opposite axis
    v *= w / a;
  }
}

double rms_px(const HandModel& m, const PinholeCamera& cam, const HandObservation& o,
              double min_conf) {
  const HandPose p = pose_hand(m, o.hand);
  double sum = 0;
  int n = 0;
  for (int i = 0; i < 21; ++i) {
    if (o.confidence[static_cast<std::size_t>(i)] < min_conf) continue;
    const Eigen::Vector3d x = p.joints.row(i).cast<double>().transpose();
    const Eigen::Vector2d u(cam.fx * x.x() / x.z() + cam.cx, cam.fy * x.y() / x.z() + cam.cy);
    sum += (u - o.keypoints.row(i).transpose()).squaredNorm();
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0;
}

// The flat hand with the keypoints' wrist -> middle-knuckle direction, palm towards the camera
// (-z) or away from it, at the depth where that length has the image's length.
ManoParams flat_hand_facing(const HandModel& model, const PinholeCamera& cam,
                            const HandObservation& obs, bool palm_towards_camera) {
  ManoParams h;
  h.beta = obs.hand.beta;
  h.side = static_cast<std::uint8_t>(HandSide::kRight);
  const HandPose rest = pose_hand(model, h);
  const Eigen::Vector3d wrist = rest.joints.row(0).cast<double>().transpose();
  const Eigen::Vector3d knuckle = rest.joints.row(9).cast<double>().transpose();
  const double length = (knuckle - wrist).norm();
  const Eigen::Vector2d d2 = obs.keypoints.row(9).transpose() - obs.keypoints.row(0).transpose();
  const double pixels = std::max(d2.norm(), 1.0);
  const double z = cam.fx * length / pixels;
  Eigen::Vector3d up3(d2.x(), d2.y(), 0);
  up3.normalize();
  const Eigen::Vector3d palmar = palmar_direction(model);
  // Rotation taking (knuckle - wrist) to the image direction and the palmar normal to -z (+z).
  Eigen::Matrix3d from, to;
  const Eigen::Vector3d a = (knuckle - wrist).normalized();
  const Eigen::Vector3d pn = (palmar - palmar.dot(a) * a).normalized();
  from << a, pn, a.cross(pn);
  const Eigen::Vector3d target_pn = Eigen::Vector3d(0, 0, palm_towards_camera ? -1 : 1);
  to << up3, target_pn, up3.cross(target_pn);
  const Eigen::Matrix3d R = to * from.transpose();
  const Eigen::AngleAxisd aa(R);
  const Eigen::Vector3d r = aa.angle() * aa.axis();
  const Eigen::Vector3d ray((obs.keypoints(0, 0) - cam.cx) / cam.fx,
                            (obs.keypoints(0, 1) - cam.cy) / cam.fy, 1);
  // Root joint: rotations are about it, so transl = wanted wrist - rest wrist.
  const Eigen::Vector3d t = z * ray - wrist;
  for (int c = 0; c < 3; ++c) {
    h.global_rot[static_cast<std::size_t>(c)] = static_cast<float>(r[c]);
    h.transl[static_cast<std::size_t>(c)] = static_cast<float>(t[c]);
  }
  return h;
}

KeypointFitReport fit_from_start(const HandModel& model, const PinholeCamera& cam,
                                 HandObservation& obs, const KeypointFitOptions& o,
                                 double pose_prior) {
  KeypointFitReport report;
  report.initial_rms_px = rms_px(model, cam, obs, o.min_confidence);
  std::array<double, 10> beta;
  std::array<double, 45> pose;
  std::array<double, 3> rot, transl;
  for (int i = 0; i < 10; ++i)
    beta[static_cast<std::size_t>(i)] = obs.hand.beta[static_cast<std::size_t>(i)];
  for (int i = 0; i < 45; ++i)
    pose[static_cast<std::size_t>(i)] = obs.hand.hand_pose[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i)
    rot[static_cast<std::size_t>(i)] = obs.hand.global_rot[static_cast<std::size_t>(i)],
    transl[static_cast<std::size_t>(i)] = obs.hand.transl[static_cast<std::size_t>(i)];
  auto* cost =
      new ReprojectionCost{model, beta.data(), cam.fx, cam.fy, cam.cx, cam.cy, obs.keypoints, {}};
  for (int i = 0; i < 21; ++i)
    cost->weight[static_cast<std::size_t>(i)] =
        obs.confidence[static_cast<std::size_t>(i)] >= o.min_confidence
            ? obs.confidence[static_cast<std::size_t>(i)]
            : 0.0;
  ceres::Problem problem;
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReprojectionCost, 42, 45, 3, 3>(cost),
                           nullptr, pose.data(), rot.data(), transl.data());
  problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePriorCost, 45, 45>(
                               new PosePriorCost{std::sqrt(pose_prior), pose}),
                           nullptr, pose.data());
  if (o.anatomy_px_per_rad > 0) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<AnatomyCost, 45, 45>(
                                 new AnatomyCost{anatomy_limits(model), o.anatomy_px_per_rad}),
                             nullptr, pose.data());
  }
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  wrap_axis_angles(pose);
  for (int i = 0; i < 45; ++i)
    obs.hand.hand_pose[static_cast<std::size_t>(i)] =
        static_cast<float>(pose[static_cast<std::size_t>(i)]);
  for (int i = 0; i < 3; ++i)
    obs.hand.global_rot[static_cast<std::size_t>(i)] =
        static_cast<float>(rot[static_cast<std::size_t>(i)]),
    obs.hand.transl[static_cast<std::size_t>(i)] =
        static_cast<float>(transl[static_cast<std::size_t>(i)]);
  obs.focal_px = cam.fx;
  report.iterations = static_cast<int>(summary.iterations.size());
  report.final_rms_px = rms_px(model, cam, obs, o.min_confidence);
  return report;
}

}  // namespace

KeypointFitReport fit_hand_to_keypoints(const HandModel& model, const PinholeCamera& cam,
                                        HandObservation& obs, bool initialize,
                                        const KeypointFitOptions& o) {
  if (!initialize) return fit_from_start(model, cam, obs, o, o.start_pose_prior);
  // Keypoints alone cannot tell a palm facing the camera from one facing away (the mirror
  // ambiguity of a projection): fit from both and keep the closer.
  KeypointFitReport best;
  ManoParams best_hand;
  for (bool towards : {true, false}) {
    HandObservation trial = obs;
    trial.hand = flat_hand_facing(model, cam, obs, towards);
    const KeypointFitReport r = fit_from_start(model, cam, trial, o, o.flat_pose_prior);
    if (towards || r.final_rms_px < best.final_rms_px) best = r, best_hand = trial.hand;
  }
  obs.hand = best_hand;
  obs.focal_px = cam.fx;
  return best;
}

double hamer_crop_focal_px(int width, int height) {
  return 5000.0 / 256 * std::max(width, height);
}

void refocus_hand(const HandModel& model, HandObservation& obs, double focal_px) {
  if (!(focal_px > 0) || !(obs.focal_px > 0))
    throw std::invalid_argument("refocus_hand: focal lengths must be positive (" +
                                std::to_string(obs.focal_px) + " px -> " +
                                std::to_string(focal_px) + " px)");
  const double z = pose_hand(model, obs.hand).joints.cast<double>().col(2).mean();
  obs.hand.transl[2] += static_cast<float>(z * (focal_px / obs.focal_px - 1));
  obs.focal_px = focal_px;
}

}  // namespace freehoi
