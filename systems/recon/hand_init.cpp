#include "systems/recon/hand_init.hpp"

#include <ceres/ceres.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "systems/hand/hand_forward.hpp"
#include "systems/hand/hand_parts.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

nlohmann::json load_json(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not JSON (" + e.what() + ")");
  }
}

// A (3,3) rotation from JSON, axis-angle out; throws naming `what`.
Eigen::Vector3d rotation_axis_angle(const nlohmann::json& m, const std::string& what) {
  if (!m.is_array() || m.size() != 3) throw std::runtime_error(what + " is not a 3x3 matrix");
  Eigen::Matrix3d R;
  for (int i = 0; i < 3; ++i) {
    if (!m[i].is_array() || m[i].size() != 3)
      throw std::runtime_error(what + " is not a 3x3 matrix");
    for (int j = 0; j < 3; ++j) {
      if (!m[i][j].is_number()) throw std::runtime_error(what + " holds a non-number");
      R(i, j) = m[i][j].get<double>();
    }
  }
  if ((R * R.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() < 0)
    throw std::runtime_error(what + " is not a rotation");
  const Eigen::AngleAxisd a(R);
  return a.angle() * a.axis();
}

std::vector<double> numbers(const nlohmann::json& j, std::size_t n, const std::string& what) {
  if (!j.is_array() || j.size() != n)
    throw std::runtime_error(what + " must be " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const auto& x : j) {
    if (!x.is_number()) throw std::runtime_error(what + " holds a non-number");
    out.push_back(x.get<double>());
  }
  return out;
}

}  // namespace

HandObservation read_hamer_file(const std::string& path, int frame) {
  const nlohmann::json j = load_json(path);
  if (!j.contains("frames") || !j["frames"].is_array())
    throw std::runtime_error(
        path + ": no \"frames\" list (convert HaMeR's files with scripts/hamer-to-freehoi)");
  for (const auto& f : j["frames"]) {
    if (!f.contains("frame") || !f["frame"].is_number_integer() || f["frame"].get<int>() != frame)
      continue;
    const std::string what = path + " frame " + std::to_string(frame) + ": ";
    auto need = [&](const char* k) -> const nlohmann::json& {
      if (!f.contains(k)) throw std::runtime_error(what + "missing \"" + k + "\"");
      return f[k];
    };
    if (need("is_right").get<double>() < 0.5)
      throw std::runtime_error(what + "a left hand (is_right = 0): freehoi reads right hands");
    HandObservation obs;
    const auto& go = need("global_orient");
    if (!go.is_array() || go.size() != 1)
      throw std::runtime_error(what + "global_orient must be (1,3,3)");
    const Eigen::Vector3d g = rotation_axis_angle(go[0], what + "global_orient");
    const auto& hp = need("hand_pose");
    if (!hp.is_array() || hp.size() != 15)
      throw std::runtime_error(what + "hand_pose must be (15,3,3)");
    for (int k = 0; k < 15; ++k) {
      const Eigen::Vector3d r = rotation_axis_angle(hp[static_cast<std::size_t>(k)],
                                                    what + "hand_pose[" + std::to_string(k) + "]");
      for (int c = 0; c < 3; ++c)
        obs.hand.hand_pose[static_cast<std::size_t>(3 * k + c)] = static_cast<float>(r[c]);
    }
    const auto betas = numbers(need("betas"), 10, what + "betas");
    const auto t = numbers(need("pred_cam_t_full"), 3, what + "pred_cam_t_full");
    for (int c = 0; c < 3; ++c) {
      obs.hand.global_rot[static_cast<std::size_t>(c)] = static_cast<float>(g[c]);
      obs.hand.transl[static_cast<std::size_t>(c)] =
          static_cast<float>(t[static_cast<std::size_t>(c)]);
    }
    for (int i = 0; i < 10; ++i)
      obs.hand.beta[static_cast<std::size_t>(i)] =
          static_cast<float>(betas[static_cast<std::size_t>(i)]);
    obs.hand.side = static_cast<std::uint8_t>(HandSide::kRight);
    obs.focal_px = need("scaled_focal_length").get<double>();
    if (!(obs.focal_px > 0))
      throw std::runtime_error(what + "scaled_focal_length must be positive");
    if (f.contains("pred_keypoints_2d")) {
      const auto& kp = f["pred_keypoints_2d"];
      if (!kp.is_array() || kp.size() != 21)
        throw std::runtime_error(what + "pred_keypoints_2d must be (21,2)");
      for (int i = 0; i < 21; ++i) {
        const auto xy = numbers(kp[static_cast<std::size_t>(i)], 2, what + "pred_keypoints_2d");
        obs.keypoints(i, 0) = xy[0], obs.keypoints(i, 1) = xy[1];
        obs.confidence[static_cast<std::size_t>(i)] = 1;
      }
    }
    return obs;
  }
  throw std::runtime_error(path + ": no entry for frame " + std::to_string(frame));
}

std::optional<HandObservation> read_openpose_file(const std::string& path) {
  const nlohmann::json j = load_json(path);
  if (!j.contains("people") || !j["people"].is_array())
    throw std::runtime_error(path + ": no \"people\" list (not OpenPose's JSON?)");
  std::optional<HandObservation> best;
  double best_conf = -1;
  for (const auto& p : j["people"]) {
    if (!p.contains("hand_right_keypoints_2d")) continue;
    const auto& k = p["hand_right_keypoints_2d"];
    if (k.is_array() && k.empty()) continue;
    const auto v = numbers(k, 63, path + ": hand_right_keypoints_2d");
    HandObservation obs;
    double sum = 0;
    for (int i = 0; i < 21; ++i) {
      obs.keypoints(i, 0) = v[static_cast<std::size_t>(3 * i)];
      obs.keypoints(i, 1) = v[static_cast<std::size_t>(3 * i + 1)];
      obs.confidence[static_cast<std::size_t>(i)] = v[static_cast<std::size_t>(3 * i + 2)];
      sum += v[static_cast<std::size_t>(3 * i + 2)];
    }
    if (sum > best_conf) best_conf = sum, best = obs;
  }
  return best;
}

std::string find_openpose_file(const std::string& dir, const std::string& video_id, int frame) {
  char suffix[40];
  std::snprintf(suffix, sizeof suffix, "_%012d_keypoints.json", frame);
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(dir) / video_id, ec))
    if (e.path().filename().string().ends_with(suffix)) return e.path().string();
  return "";
}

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
                                 HandObservation& obs, const KeypointFitOptions& o) {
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
                               new PosePriorCost{std::sqrt(o.pose_prior), pose}),
                           nullptr, pose.data());
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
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
  if (!initialize) return fit_from_start(model, cam, obs, o);
  // Keypoints alone cannot tell a palm facing the camera from one facing away (the mirror
  // ambiguity of a projection): fit from both and keep the closer.
  KeypointFitReport best;
  ManoParams best_hand;
  for (bool towards : {true, false}) {
    HandObservation trial = obs;
    trial.hand = flat_hand_facing(model, cam, obs, towards);
    const KeypointFitReport r = fit_from_start(model, cam, trial, o);
    if (towards || r.final_rms_px < best.final_rms_px) best = r, best_hand = trial.hand;
  }
  obs.hand = best_hand;
  obs.focal_px = cam.fx;
  return best;
}

}  // namespace freehoi
