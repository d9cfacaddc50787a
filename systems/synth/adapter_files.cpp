#include "systems/synth/adapter_files.hpp"

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>

#include "systems/hand/hand_transform.hpp"
#include "systems/recon/instantmesh_frame.hpp"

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
                                   const AdapterNoise& noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  nlohmann::json gt;
  // The mesh in the canonical frame: c = s Q (p - centre), p in the rest frame.
  const ObjectMesh& o = clip.object;
  const Eigen::RowVector3f lo = o.vertices.colwise().minCoeff(),
                           hi = o.vertices.colwise().maxCoeff();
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
  fs::create_directories(out + "/depth/" + id);
  std::normal_distribution<double> px(0, noise.keypoint_px);
  std::normal_distribution<double> n(0, 1);
  for (std::size_t t = 0; t < clip.frames.size(); ++t) {
    const PinholeCamera& cam = clip.cameras[t];
    cams.push_back({{"R", matrix_json(cam.R)}, {"t", {cam.t.x(), cam.t.y(), cam.t.z()}}});
    char name[96];
    // Depth, millimetres.
    cv::Mat mm;
    clip.depth[t].convertTo(mm, CV_16U, 1000.0);
    std::snprintf(name, sizeof name, "/depth/%s/%05zu.png", id.c_str(), t);
    cv::imwrite(out + name, mm);
    if (cv::countNonZero(clip.hand_masks[t]) == 0) continue;
    // OpenPose: the true keypoints, projected, with pixel noise.
    const HandPose truth = pose_hand(model, clip.hand[t]);
    nlohmann::json k = nlohmann::json::array();
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector2d p = cam.project(truth.joints.row(j).cast<double>().transpose());
      k.push_back(p.x() + px(rng));
      k.push_back(p.y() + px(rng));
      k.push_back(0.9);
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
    set_axis_angle(h.global_rot.data(), G);
    Eigen::Vector3d dir(n(rng), n(rng), n(rng));
    dir = dir.norm() > 0 ? dir.normalized() : Eigen::Vector3d::UnitX();
    for (int c = 0; c < 3; ++c)
      h.transl[static_cast<std::size_t>(c)] += static_cast<float>(noise.transl_m * dir[c]);
    const HandPose seen = pose_hand(model, h);  // camera frame
    nlohmann::json kp = nlohmann::json::array();
    double x1 = 1e9, y1 = 1e9, x2 = -1e9, y2 = -1e9;
    for (int j = 0; j < 21; ++j) {
      const Eigen::Vector3d p = seen.joints.row(j).cast<double>().transpose();
      const double x = cam.fx * p.x() / p.z() + cam.cx, y = cam.fy * p.y() / p.z() + cam.cy;
      kp.push_back({x, y});
      x1 = std::min(x1, x), y1 = std::min(y1, y), x2 = std::max(x2, x), y2 = std::max(y2, y);
    }
    hamer.push_back({{"frame", t},
                     {"global_orient", {matrix_json(G)}},
                     {"hand_pose", pose},
                     {"betas", h.beta},
                     {"pred_cam_t_full", h.transl},
                     {"scaled_focal_length", cam.fx},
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
