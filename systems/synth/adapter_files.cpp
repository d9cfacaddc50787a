#include "systems/synth/adapter_files.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "systems/hand/hand_transform.hpp"
#include "systems/recon/instantmesh_frame.hpp"
#include "systems/synth/input_profile.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

Eigen::Matrix3d rotation_of(const float* aa) {
  const Eigen::Vector3d r(aa[0], aa[1], aa[2]);
  return r.norm() > 0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix()
                      : Eigen::Matrix3d::Identity();
}

void set_axis_angle(float* out, const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd a(R);
  const Eigen::Vector3d r = a.angle() * a.axis();
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(r[c]);
}

nlohmann::json matrix_json(const Eigen::Matrix3d& R) {
  nlohmann::json m = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) m.push_back({R(i, 0), R(i, 1), R(i, 2)});
  return m;
}

// A rotation of `deg` degrees about a random axis.
Eigen::Matrix3d turn(std::mt19937_64& rng, double deg) {
  std::normal_distribution<double> n(0, 1);
  Eigen::Vector3d axis(n(rng), n(rng), n(rng));
  if (axis.norm() < 1e-9) axis = Eigen::Vector3d::UnitX();
  return Eigen::AngleAxisd(deg * M_PI / 180, axis.normalized()).toRotationMatrix();
}

}  // namespace

nlohmann::json write_adapter_files(const std::string& out, const std::string& id,
                                   const SyntheticClip& clip, const HandModel& model,
                                   const AdapterNoise& noise, const InputProfile& profile,
                                   std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  std::mt19937_64 input_rng(seed * 104729 + 3);  // the profile's errors: their own stream
  nlohmann::json gt;
  // The mesh in the canonical frame: c = s Q (p - centre), p in the rest frame, with centre and
  // s those of the true mesh (the truth relates the file to the clip through them).
  const ObjectMesh o = image_to_3d_mesh(clip.object, clip.frames.front(), clip.depth.front(),
                                        clip.cameras.front(), profile, input_rng);
  const Eigen::RowVector3f lo = clip.object.vertices.colwise().minCoeff(),
                           hi = clip.object.vertices.colwise().maxCoeff();
  const Eigen::Vector3d centre = (0.5f * (lo + hi)).cast<double>().transpose();
  const double radius = 0.5 * (hi - lo).norm();
  std::uniform_real_distribution<double> u(0.8, 1.2);
  const double scale = u(rng) / radius;
  const Eigen::Matrix3d Q = canonical_from_y_up();
  fs::create_directories(out + "/meshes");
  {
    std::ofstream f(out + "/meshes/" + id + ".obj");
    f << "# " << id
      << ": the synthetic object in InstantMesh's canonical frame (freehoi synth-clips)\n";
    char line[160];
    for (Eigen::Index i = 0; i < o.vertices.rows(); ++i) {
      const Eigen::Vector3d c = scale * Q * (o.vertices.row(i).cast<double>().transpose() - centre);
      std::snprintf(line, sizeof line, "v %.7f %.7f %.7f %.4f %.4f %.4f\n", c.x(), c.y(), c.z(),
                    o.colors(i, 0) / 255.0, o.colors(i, 1) / 255.0, o.colors(i, 2) / 255.0);
      f << line;
    }
    for (Eigen::Index i = 0; i < o.faces.rows(); ++i)
      f << "f " << o.faces(i, 0) + 1 << " " << o.faces(i, 1) + 1 << " " << o.faces(i, 2) + 1
        << "\n";
  }
  // Elevation of the nominal camera above the object's horizontal plane, seen from its centre.
  const Eigen::Vector3d eye = -clip.camera.R.transpose() * clip.camera.t;
  const Eigen::Vector3d d = eye - centre;
  gt["canonical"] = {{"scale", scale},
                     {"centre_rest_m", {centre.x(), centre.y(), centre.z()}},
                     {"elevation_deg", std::atan2(d.y(), std::hypot(d.x(), d.z())) * 180 / M_PI}};

  nlohmann::json cams = nlohmann::json::array(), hamer = nlohmann::json::array();
  fs::create_directories(out + "/openpose/" + id);
  if (profile.depth == "metric") fs::create_directories(out + "/depth/" + id);
  if (profile.depth == "relative") fs::create_directories(out + "/depth-relative/" + id);
  std::normal_distribution<double> px(0, noise.keypoint_px);
  std::normal_distribution<double> n(0, 1);
  for (std::size_t t = 0; t < clip.frames.size(); ++t) {
    const PinholeCamera& cam = clip.cameras[t];
    cams.push_back({{"R", matrix_json(cam.R)}, {"t", {cam.t.x(), cam.t.y(), cam.t.z()}}});
    char name[96];
    if (profile.depth == "metric") {  // millimetres
      cv::Mat mm;
      clip.depth[t].convertTo(mm, CV_16U, 1000.0);
      std::snprintf(name, sizeof name, "/depth/%s/%05zu.png", id.c_str(), t);
      cv::imwrite(out + name, mm);
    } else if (profile.depth == "relative") {
      std::snprintf(name, sizeof name, "/depth-relative/%s/%05zu.png", id.c_str(), t);
      cv::imwrite(out + name, monocular_depth(clip.depth[t], profile, input_rng));
    }
    if (cv::countNonZero(clip.hand_masks[t]) == 0) continue;
    // OpenPose: the true keypoints, projected, with pixel noise.
    const HandPose truth = pose_hand(model, clip.hand[t]);
    nlohmann::json k = nlohmann::json::array();
    const std::array<bool, 21>& hidden = clip.joint_hidden[t];
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector2d p = cam.project(truth.joints.row(j).cast<double>().transpose());
      // A detector guesses a hidden joint from the rest of the hand: further off, less sure.
      const double spread = hidden[static_cast<std::size_t>(j)]
                                ? noise.hidden_keypoint_px / std::max(noise.keypoint_px, 1e-9)
                                : 1.0;
      k.push_back(p.x() + spread * px(rng));
      k.push_back(p.y() + spread * px(rng));
      k.push_back(hidden[static_cast<std::size_t>(j)] ? noise.hidden_confidence
                                                      : noise.visible_confidence);
    }
    std::snprintf(name, sizeof name, "/openpose/%s/%s_%012zu_keypoints.json", id.c_str(),
                  id.c_str(), t);
    std::ofstream(out + name) << nlohmann::json{
        {"version", 1.3},
        {"people",
         {{{"person_id", {-1}},
           {"pose_keypoints_2d", nlohmann::json::array()},
           {"hand_left_keypoints_2d", nlohmann::json::array()},
           {"hand_right_keypoints_2d", k}}}}};
    // HaMeR: the hand in this frame's camera, with noise.
    ManoParams h = transform_hand(model, clip.hand[t], cam.R, cam.t);
    nlohmann::json pose = nlohmann::json::array();
    for (int j = 0; j < 15; ++j) {
      const Eigen::Matrix3d R =
          rotation_of(h.hand_pose.data() + 3 * j) * turn(rng, noise.joint_deg);
      set_axis_angle(h.hand_pose.data() + 3 * j, R);
      pose.push_back(matrix_json(R));
    }
    const Eigen::Matrix3d G = turn(rng, noise.joint_deg) * rotation_of(h.global_rot.data());
    // The realistic profile's global orientation error: about the wrist (joint 0).
    const Eigen::Vector3d wrist_before =
        pose_hand(model, h).joints.row(0).cast<double>().transpose();
    const Eigen::Matrix3d Gp = profile.hamer_orient_deg > 0
                                   ? turn(input_rng, std::abs(std::normal_distribution<double>(
                                                         0, profile.hamer_orient_deg)(input_rng))) *
                                         G
                                   : G;
    set_axis_angle(h.global_rot.data(), Gp);
    {  // turning the global rotation turns the hand about the model's origin: keep the wrist
      const Eigen::Vector3d wrist_after =
          pose_hand(model, h).joints.row(0).cast<double>().transpose();
      for (int c = 0; c < 3; ++c)
        h.transl[static_cast<std::size_t>(c)] +=
            static_cast<float>(wrist_before[c] - wrist_after[c]);
    }
    Eigen::Vector3d dir(n(rng), n(rng), n(rng));
    dir = dir.norm() > 0 ? dir.normalized() : Eigen::Vector3d::UnitX();
    for (int c = 0; c < 3; ++c)
      h.transl[static_cast<std::size_t>(c)] += static_cast<float>(noise.transl_m * dir[c]);
    if (profile.hamer_prior_betas) h.beta.fill(0.0f);
    // Depth along the ray through the wrist off by a fraction; then HaMeR's crop focal, with the
    // hand moved along z so that its wrist projects where it did through the true focal.
    const Eigen::Vector3d wrist = pose_hand(model, h).joints.row(0).cast<double>().transpose();
    const double depth_factor =
        profile.hamer_depth_sd > 0
            ? 1 + std::normal_distribution<double>(0, profile.hamer_depth_sd)(input_rng)
            : 1.0;
    const double focal =
        profile.hamer_crop_focal ? 5000.0 / 256.0 * std::max(cam.width, cam.height) : cam.fx;
    Eigen::Vector3d shift = (depth_factor - 1) * wrist;
    shift.z() += depth_factor * wrist.z() * (focal / cam.fx - 1);
    for (int c = 0; c < 3; ++c)
      h.transl[static_cast<std::size_t>(c)] += static_cast<float>(shift[c]);
    const HandPose seen = pose_hand(model, h);  // camera frame
    nlohmann::json kp = nlohmann::json::array();
    double x1 = 1e9, y1 = 1e9, x2 = -1e9, y2 = -1e9;
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector3d p = seen.joints.row(j).cast<double>().transpose();
      const double x = focal * p.x() / p.z() + cam.cx, y = focal * p.y() / p.z() + cam.cy;
      kp.push_back({x, y});
      x1 = std::min(x1, x), y1 = std::min(y1, y), x2 = std::max(x2, x), y2 = std::max(y2, y);
    }
    hamer.push_back({{"frame", t},
                     {"global_orient", {matrix_json(Gp)}},
                     {"hand_pose", pose},
                     {"betas", h.beta},
                     {"pred_cam_t_full", h.transl},
                     {"scaled_focal_length", focal},
                     {"is_right", model.side == HandSide::kRight ? 1 : 0},
                     {"pred_keypoints_2d", kp},
                     {"box", {x1, y1, x2, y2}},
                     {"img_size", {cam.width, cam.height}}});
  }
  fs::create_directories(out + "/hamer");
  std::ofstream(out + "/hamer/" + id + ".json") << nlohmann::json{
      {"format", "hamer-outputs (freehoi JSON)"},
      {"video_id", id},
      {"frames", hamer}}.dump(1);
  gt["cameras"] = cams;
  return gt;
}

}  // namespace freehoi
