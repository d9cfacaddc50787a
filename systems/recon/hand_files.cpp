#include "systems/recon/hand_files.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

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

}  // namespace freehoi
