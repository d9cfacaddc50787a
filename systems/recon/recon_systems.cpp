#include "systems/recon/recon_systems.hpp"

#include <Eigen/Geometry>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "components/clip_meta.hpp"
#include "components/frame_pair.hpp"
#include "components/masks.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/recon/instantmesh_frame.hpp"
#include "systems/recon/recon_state.hpp"

namespace freehoi {

namespace fs = std::filesystem;

namespace {

cv::Mat decode(const std::vector<std::uint8_t>& png, int flags, const char* component,
               const char* what) {
  const cv::Mat m = png.empty() ? cv::Mat() : cv::imdecode(png, flags);
  if (m.empty())
    throw ComponentError(component, std::string(what) + " does not decode as PNG", {},
                         kOtherFailure);
  return m;
}

// A float32 2-D array from a .npy file (NumPy's format: magic, header dict, data). Written
// by hand: no packaged C++ library reads .npy, and the format is a 10-line header.
cv::Mat read_npy(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[6];
  if (!in.read(magic, 6) || std::string(magic + 1, 5) != "NUMPY")
    throw std::runtime_error(path + ": not a .npy file");
  unsigned char ver[2];
  in.read(reinterpret_cast<char*>(ver), 2);
  std::uint32_t len = 0;
  if (ver[0] == 1) {
    std::uint16_t l16 = 0;
    in.read(reinterpret_cast<char*>(&l16), 2);
    len = l16;
  } else {
    in.read(reinterpret_cast<char*>(&len), 4);
  }
  std::string header(len, ' ');
  in.read(header.data(), len);
  if (header.find("'<f4'") == std::string::npos ||
      header.find("'fortran_order': False") == std::string::npos)
    throw std::runtime_error(path + ": needs little-endian float32 in C order");
  const auto open = header.find('('), close = header.find(')');
  int h = 0, w = 0;
  if (open == std::string::npos || std::sscanf(header.c_str() + open, "(%d, %d)", &h, &w) != 2 ||
      close == std::string::npos)
    throw std::runtime_error(path + ": needs a 2-D array");
  cv::Mat m(h, w, CV_32F);
  if (!in.read(reinterpret_cast<char*>(m.data), static_cast<std::streamsize>(m.total() * 4)))
    throw std::runtime_error(path + ": truncated");
  return m;
}

Eigen::Matrix3d rotation_about_z(double phi) {
  Eigen::Matrix3d R;
  R << std::cos(phi), -std::sin(phi), 0, std::sin(phi), std::cos(phi), 0, 0, 0, 1;
  return R;
}

}  // namespace

System make_pair_images_system(std::string depth_dir) {
  System s = make_system("pair_images", [depth_dir](const ClipMeta& meta, const FramePair& fp,
                                                    const Masks& m, PairImages& out) {
    out.ref = decode(fp.ref_png, cv::IMREAD_COLOR, "FramePair", "ref_png");
    out.hoi = decode(fp.hoi_png, cv::IMREAD_COLOR, "FramePair", "hoi_png");
    out.ref_mask = decode(m.ref_object_png, cv::IMREAD_GRAYSCALE, "Masks", "ref_object_png");
    out.hoi_object_mask = decode(m.hoi_object_png, cv::IMREAD_GRAYSCALE, "Masks", "hoi_object_png");
    out.hoi_hand_mask = decode(m.hoi_hand_png, cv::IMREAD_GRAYSCALE, "Masks", "hoi_hand_png");
    out.inpaint_mask = decode(m.inpaint_png, cv::IMREAD_GRAYSCALE, "Masks", "inpaint_png");
    if (depth_dir.empty()) return;
    char name[32];
    std::snprintf(name, sizeof name, "%05d", fp.hoi_frame);
    const fs::path base = fs::path(depth_dir) / meta.video_id / name;
    try {
      // A depth file that exists but cannot be read fails the clip, naming the file: taken
      // as "no depth", the clip would fail later for a reason that hides this one.
      const std::string png = base.string() + ".png";
      if (fs::exists(png)) {
        std::ifstream in(png, std::ios::binary);
        if (!in)
          throw std::runtime_error(png + ": cannot be opened (" + std::strerror(errno) + ")");
        const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
        const cv::Mat d = bytes.empty() ? cv::Mat() : cv::imdecode(bytes, cv::IMREAD_ANYDEPTH);
        if (d.empty()) throw std::runtime_error(png + ": does not decode as a PNG (truncated?)");
        if (d.type() != CV_16U)
          throw std::runtime_error(png + ": not a 16-bit single-channel image (millimetres)");
        d.convertTo(out.depth, CV_32F, 1e-3);  // millimetres
      } else if (fs::exists(base.string() + ".npy")) {
        out.depth = read_npy(base.string() + ".npy");
      }
    } catch (const std::exception& e) {
      throw ComponentError("FramePair", std::string("depth: ") + e.what(), {}, kOtherFailure);
    }
    if (!out.depth.empty() && out.depth.size() != out.hoi.size())
      throw ComponentError("FramePair", "depth map size differs from the frame", {}, kOtherFailure);
  });
  s.settings = {{"depth_dir", depth_dir}};
  return s;
}

System make_object_init_system(std::shared_ptr<const ObjectMeshProvider> provider,
                               const ObjectInitSettings& set) {
  System s = make_system("object_init", [provider, set](EntityId id, const ClipMeta& meta,
                                                        const PairImages& pair,
                                                        CanonicalObject& out) {
    ObjectMesh mesh;
    try {
      mesh = provider->mesh(meta.video_id, pair);
    } catch (const std::exception& e) {
      throw ComponentError("ObjectMesh", e.what(), {{"provider", provider->name()}},
                           kGeometricFailure);
    }
    if (mesh.faces.rows() == 0)
      throw ComponentError("ObjectMesh", "the mesh has no faces", {}, kGeometricFailure);
    out = make_canonical_object(std::move(mesh), provider->name(), set.num_points, set.seed ^ id);
  });
  s.settings = settings_to_json(set);
  s.settings["provider"] = provider->name();
  return s;
}

System make_elevation_system(const ElevationSearchSettings& set, std::string score_file,
                             double min_score) {
  auto scores = std::make_shared<nlohmann::json>(nlohmann::json::object());
  if (!score_file.empty()) {
    std::ifstream in(score_file);
    if (!in) throw std::runtime_error("object scores " + score_file + ": cannot open");
    *scores = nlohmann::json::parse(in);
    if (!scores->is_object())
      throw std::runtime_error("object scores " + score_file + ": not a JSON object");
  }
  System s = make_system("elevation_search", [set, scores, min_score, score_file](
                                                 const ClipMeta& meta, const CanonicalObject& obj,
                                                 const PairImages& pair, ObjectElevation& out) {
    out.result = search_elevation(obj.mesh, pair.ref, pair.ref_mask, set);
    double score = out.result.silhouette_iou;
    if (!score_file.empty()) {
      if (!scores->contains(meta.video_id) || !(*scores)[meta.video_id].is_number())
        throw ComponentError("ObjectMesh", "no score for " + meta.video_id + " in " + score_file,
                             {}, kOtherFailure);
      score = (*scores)[meta.video_id].get<double>();
    }
    const double threshold = score_file.empty() ? set.min_iou : min_score;
    if (score < threshold)
      throw ComponentError("ObjectMesh",
                           "the mesh's render does not match I_ref (score " +
                               std::to_string(score) + " < " + std::to_string(threshold) + ")",
                           {{"score", score},
                            {"threshold", threshold},
                            {"elevation_deg", out.result.elevation_deg},
                            {"silhouette_iou", out.result.silhouette_iou},
                            {"colour_correlation", out.result.colour_correlation}},
                           kGeometricFailure);
    if (score_file.empty() && colours_disagree(out.result, obj.mesh, set))
      throw ComponentError("ObjectMesh",
                           "the mesh's colours do not match I_ref (colour correlation " +
                               std::to_string(out.result.colour_correlation) + " < " +
                               std::to_string(set.min_colour_correlation) + ")",
                           {{"colour_correlation", out.result.colour_correlation},
                            {"threshold", set.min_colour_correlation},
                            {"elevation_deg", out.result.elevation_deg},
                            {"silhouette_iou", out.result.silhouette_iou}},
                           kGeometricFailure);
  });
  s.settings = settings_to_json(set);
  s.settings["score_file"] = score_file;
  s.settings["min_score"] = min_score;
  return s;
}

System make_hand_init_system(std::shared_ptr<const HandModel> model, const HandInitSettings& set) {
  // One browser for the run's samples, started at the first (mediapipe_hands.hpp).
  std::shared_ptr<MediapipeHands> detector;
  if (set.uses_mediapipe()) detector = std::make_shared<MediapipeHands>(set.mediapipe);
  System s = make_system("hand_init", [model, set, detector](
                                          const ClipMeta& meta, const FramePair& fp,
                                          const PairImages& pair, HandInCamera& out) {
    const int W = pair.hoi.cols, H = pair.hoi.rows;
    out.camera.width = W, out.camera.height = H;
    out.camera.cx = 0.5 * (W - 1), out.camera.cy = 0.5 * (H - 1);
    std::optional<HandObservation> keypoints;
    try {
      if (detector) {
        keypoints = MediapipeHands::hand_to_fit(detector->detect({pair.hoi}).front());
        if (!keypoints) throw std::runtime_error("MediaPipe Hands found no hand");
      } else if (!set.keypoints_dir.empty()) {
        const std::string file = find_openpose_file(set.keypoints_dir, meta.video_id, fp.hoi_frame);
        if (file.empty())
          throw std::runtime_error("no OpenPose file for frame " + std::to_string(fp.hoi_frame));
        keypoints = read_openpose_file(file);
        if (!keypoints) throw std::runtime_error(file + ": nobody has a right hand");
      }
      if (!set.hamer_dir.empty()) {
        out.observation = read_hamer_file(
            (fs::path(set.hamer_dir) / (meta.video_id + ".json")).string(), fp.hoi_frame);
        double focal = set.focal_px;
        const double convention = hamer_crop_focal_px(W, H);
        if (!(focal > 0) && set.replace_hamer_convention &&
            std::abs(out.observation.focal_px - convention) <= 1e-3 * convention) {
          focal = set.default_focal_factor * std::max(W, H);
          out.hamer_convention_replaced = true;
          // With a metric depth map, measured from the hand instead (focal_from_depth.hpp).
          if (set.focal_from_depth && !pair.depth.empty()) {
            const Keypoints2d& kp = keypoints ? keypoints->keypoints : out.observation.keypoints;
            const auto& conf = keypoints ? keypoints->confidence : out.observation.confidence;
            out.focal_estimate = focal_from_hand_depth(*model, out.observation, kp, conf,
                                                       out.camera, pair.hoi_hand_mask, pair.depth);
            if (out.focal_estimate.applied) focal = out.focal_estimate.focal_px;
          }
        }
        if (focal > 0) refocus_hand(*model, out.observation, focal);
        out.camera.fx = out.camera.fy = out.observation.focal_px;
        if (keypoints) {
          out.observation.keypoints = keypoints->keypoints;
          out.observation.confidence = keypoints->confidence;
          out.keypoints_independent = true;
        }
        return;
      }
      out.observation = *keypoints;
    } catch (const std::exception& e) {
      throw ComponentError("ManoParams", e.what(), {{"frame", fp.hoi_frame}}, kPoseFailure);
    }
    out.camera.fx = out.camera.fy =
        set.focal_px > 0 ? set.focal_px : set.default_focal_factor * std::max(W, H);
    fit_hand_to_keypoints(*model, out.camera, out.observation, true);
    // The guessed focal, with a metric depth map, measured from the fitted hand; the hand is
    // refocused to it and fitted again from there.
    if (!(set.focal_px > 0) && set.focal_from_depth && !pair.depth.empty()) {
      out.focal_estimate = focal_from_hand_depth(*model, out.observation, out.observation.keypoints,
                                                 out.observation.confidence, out.camera,
                                                 pair.hoi_hand_mask, pair.depth);
      if (out.focal_estimate.applied) {
        refocus_hand(*model, out.observation, out.focal_estimate.focal_px);
        out.camera.fx = out.camera.fy = out.focal_estimate.focal_px;
        fit_hand_to_keypoints(*model, out.camera, out.observation, false);
      }
    }
  });
  s.settings = settings_to_json(set);
  s.settings["hamer_dir"] = set.hamer_dir;
  s.settings["keypoints_dir"] = detector ? kMediapipeKeypoints : set.keypoints_dir;
  s.settings["model"] = model->name;
  return s;
}

System make_camera_alignment_system(const CameraAlignmentSystemSettings& set) {
  System s = make_system("camera_alignment", [set](const CanonicalObject& obj,
                                                   const ObjectElevation& elev, const FramePair& fp,
                                                   const PairImages& pair, const HandInCamera& hand,
                                                   ObjectInCamera& out) {
    // The reference view at the found elevation, turned in the image plane as A_hoi turns.
    const Eigen::Matrix2d A = fp.affine_hoi.leftCols<2>().cast<double>();
    const Eigen::JacobiSVD<Eigen::Matrix2d> svd(A, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix2d Rot = svd.matrixU() * svd.matrixV().transpose();
    const double phi = A.isZero() ? 0.0 : std::atan2(Rot(1, 0), Rot(0, 0));
    const Eigen::Matrix3d R0 =
        rotation_about_z(phi) * instantmesh_camera(elev.result.elevation_deg, 64, 64).R;
    ObjectPose init = initial_pose(obj.points, R0, pair.inpaint_mask, hand.camera.fx);
    AlignmentObservations o;
    o.mask = &pair.inpaint_mask;
    o.colours = &obj.point_colours;
    o.image = &pair.hoi;
    o.depth = pair.depth.empty() ? nullptr : &pair.depth;
    o.occluder = &pair.hoi_hand_mask;
    o.mesh = &obj.mesh;
    if (set.several_starts) {
      out.starts = align_from_starts(obj.points, o, init, set.alignment, set.starts);
    } else {
      out.starts.best = align_camera(obj.points, o, init, set.alignment);
      out.starts.first_iou = out.starts.best.soft_iou;
    }
    const CameraAlignmentResult& r = out.starts.best;
    if (r.soft_iou < set.min_iou)
      throw ComponentError(
          "Camera",
          "the aligned object does not fit M_inpaint (soft IoU " + std::to_string(r.soft_iou) + ")",
          {{"soft_iou", r.soft_iou}, {"threshold", set.min_iou}}, kPoseFailure);
    if (set.several_starts && set.reject_ambiguous && out.starts.ambiguous)
      throw ComponentError(
          "Camera",
          "two poses " + std::to_string(out.starts.runner_up_deg) +
              " deg apart fit M_inpaint alike (soft IoU " + std::to_string(r.soft_iou) + " and " +
              std::to_string(out.starts.runner_up_iou) + "): the image does not say which",
          {{"soft_iou", r.soft_iou},
           {"runner_up_soft_iou", out.starts.runner_up_iou},
           {"runner_up_deg", out.starts.runner_up_deg}},
          kPoseFailure);
  });
  s.settings = settings_to_json(set);
  return s;
}

}  // namespace freehoi
