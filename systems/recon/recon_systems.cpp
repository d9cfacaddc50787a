#include "systems/recon/recon_systems.hpp"

#include <Eigen/Geometry>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "components/camera.hpp"
#include "components/clip_meta.hpp"
#include "components/contact_zone.hpp"
#include "components/frame_pair.hpp"
#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"
#include "components/mano_params.hpp"
#include "components/masks.hpp"
#include "components/object_points.hpp"
#include "components/quality.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_transform.hpp"
#include "systems/mesh/point_normals.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/physics/refine_hand.hpp"
#include "systems/recon/contact_closing.hpp"
#include "systems/recon/hand_depth.hpp"
#include "systems/recon/hand_image_agreement.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/recon/instantmesh_frame.hpp"
#include "systems/recon/object_scale.hpp"
#include "systems/recon/recon_state.hpp"
#include "systems/render/rasterizer.hpp"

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

System make_hand_object_system(std::shared_ptr<const HandModel> model,
                               const HandObjectSettings& set) {
  auto physics = std::make_shared<const HandPhysics>(make_hand_physics(*model));
  System s;
  s.name = "hand_object";
  s.settings = settings_to_json(set);
  s.settings["model"] = model->name;
  s.reads = {&component_info<CanonicalObject>(), &component_info<ObjectInCamera>(),
             &component_info<PairImages>(), &component_info<HandInCamera>(),
             &component_info<ObjectElevation>()};
  s.writes = {&component_info<Camera>(),       &component_info<ObjectMesh>(),
              &component_info<ObjectPoints>(), &component_info<ManoParams>(),
              &component_info<HandVertices>(), &component_info<Joints21>(),
              &component_info<ContactZone>(),  &component_info<Quality>()};
  s.run = [model, physics, set](ComponentAccess& e) {
    const auto& obj = *e.find<CanonicalObject>();
    const auto& placed = *e.find<ObjectInCamera>();
    const auto& pair = *e.find<PairImages>();
    const auto& hic = *e.find<HandInCamera>();
    const ObjectPose& pose = placed.pose();
    PinholeCamera cam = hic.camera;
    cam.fx = cam.fy = pose.focal_px;  // the camera alignment's focal length
    const bool metric_depth = set.depth_metric && !pair.depth.empty();
    const bool use_hand_depth = metric_depth && set.hand_depth;
    // The pose priors (recon_systems.hpp, pose_prior_weight) only where the depth map places
    // the hand: on the paper's stage 3 they were measured worse.
    KeypointFitOptions fit_options;
    if (!use_hand_depth) fit_options.start_pose_prior = fit_options.flat_pose_prior;
    const double prior = use_hand_depth ? set.pose_prior_weight : 0;
    // 3a: the hand fitted to independent 2D keypoints (OpenPose's), from its initialization
    // and near its pose; the mask then joins in the refinement.
    ManoParams hand = hic.observation.hand;
    if (hic.keypoints_independent) {
      HandObservation fit = hic.observation;
      fit_hand_to_keypoints(*model, cam, fit, false, fit_options);
      hand = fit.hand;
    }
    HandRefinementInputs in;
    in.model = model.get();
    in.physics = physics.get();
    in.camera = cam;
    in.hand_mask = &pair.hoi_hand_mask;
    in.keypoints = &hic.observation;
    in.unknown = &pair.hoi_object_mask;  // the object may hide the hand there
    const ManoParams fitted = hand;      // L_prior's pose: 3a's fit (HaMeR's and the keypoints')
    in.pose_prior = &fitted;
    HandRefinementSettings first = set.refinement;
    first.pose_prior_weight = prior;
    first.physics.penetration = 0;
    first.icp_weight = 0;
    const HandRefinementReport r1 = refine_hand_in_image(in, hand, first);
    // The object's scale: just behind the hand where the hand covers it. Depths come from the
    // mesh as it is, the surface a camera sees; the sealed mesh (its boundary loops capped) is
    // for inside tests only: a cap over an open side would stand in front of the surface seen
    // through it (the bundled cat's open base put its objects 6 % too far).
    const ObjectMesh closed = seal_mesh(obj.mesh);
    const HandPose posed = pose_hand(*model, hand);
    // With metric depth, from the object's own depth instead.
    ObjectScaleResult scale;
    if (metric_depth)
      scale = object_scale_from_depth(obj.mesh, pose, cam, pair.depth, pair.hoi_hand_mask,
                                      pair.inpaint_mask);
    if (scale.lambda <= 0) try {
        scale = object_scale(obj.mesh, pose, ObjectMesh{posed.vertices, model->faces, {}}, cam,
                             pair.hoi_hand_mask, pair.inpaint_mask, set.scale);
      } catch (const std::exception& ex) {
        throw ComponentError("ManoParams", std::string("no contact with the object: ") + ex.what(),
                             {}, kNonInteractive);
      }
    const double lambda = scale.lambda;
    // The object in the camera frame, metres: sealed for the inside tests, as it is for its
    // depth render (occlusion, contact zone).
    auto to_camera = [&](const ObjectMesh& m) {
      ObjectMesh c = m;
      c.vertices = ((m.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose())
                       .cast<float>() *
                   static_cast<float>(lambda);
      return c;
    };
    const ObjectMesh in_camera = to_camera(closed), seen = to_camera(obj.mesh);
    RenderMesh rm;
    rm.vertices = &seen.vertices;
    rm.faces = &seen.faces;
    const RenderImages depth = render(cam, {rm});
    in.object_depth = &depth.depth;
    in.object = &in_camera;
    in.object_points = ((obj.points * pose.R.transpose()).rowwise() + pose.t.transpose()) * lambda;
    // The zone's pixels: the hand mask grown by zone_dilate_px, so that a hand touching the
    // object from the side (its silhouette beside the object's, not over it) has a zone too.
    cv::Mat zone_hand = pair.hoi_hand_mask;
    if (set.zone_dilate_px > 0)
      cv::dilate(
          pair.hoi_hand_mask, zone_hand,
          cv::getStructuringElement(
              cv::MORPH_ELLIPSE, cv::Size(2 * set.zone_dilate_px + 1, 2 * set.zone_dilate_px + 1)));
    in.contact_zone = contact_zone(cam, zone_hand, pair.inpaint_mask, depth.depth, 2);
    // The contact zone's ICP initialisation: the hand moved along its ray to meet the zone.
    // Not with the hand's depth from the map, which places it after 3b (measured without the
    // ICP: MPVPE 8.2 against 8.8 mm, PD 0 against 0.07 cm on the 24 clips of the bench).
    ContactZoneIcpResult icp;
    if (set.icp_init && !use_hand_depth) {
      icp = icp_contact_zone(pose_hand(*model, hand).vertices.cast<double>(), in.contact_zone,
                             set.icp);
      if (icp.applied)
        for (int k = 0; k < 3; ++k) hand.transl[k] -= static_cast<float>(icp.shift_m * icp.ray[k]);
    }
    // 3b: everything (with metric depth, no L_icp: the depth places the hand instead); then
    // the hand pushed out of whatever it still penetrates: with metric depth by 3c, the last
    // L_align pass with L_depth^H, else by refine_hand, as in the demo. With L_prior at
    // prior_weight; returns false when 3c left the hand deeper than final_pass_max_depth_m.
    const ManoParams before_3b = hand;
    HandRefinementReport r2;
    HandDepthShift hand_shift;
    PushOutReport push;
    auto refine_and_push_out = [&](double prior_weight) {
      hand = before_3b;
      HandRefinementSettings full = set.refinement;
      full.pose_prior_weight = prior_weight;
      if (use_hand_depth) full.icp_weight = 0;
      r2 = refine_hand_in_image(in, hand, full);
      hand_shift = {};
      push = {};
      if (!use_hand_depth) return true;
      hand_shift = hand_depth_shift(cam, pose_hand(*model, hand).vertices, model->faces,
                                    pair.hoi_hand_mask, pair.depth);
      if (hand_shift.applied)
        for (int k = 0; k < 3; ++k) hand.transl[k] += static_cast<float>(hand_shift.move_m[k]);
      in.depth = &pair.depth;  // 3c
      HandRefinementSettings last = set.final_pass;
      last.pose_prior_weight = prior_weight;
      push = push_out_in_image(in, hand, last, set.final_pass_extra, set.final_pass_growth,
                               set.final_pass_max_depth_m);
      in.depth = nullptr;
      return push.depth_m <= set.final_pass_max_depth_m;
    };
    bool pushed_out = refine_and_push_out(prior);
    // The prior can hold a finger inside the object: 3b and 3c again without it.
    const bool prior_dropped =
        use_hand_depth && !pushed_out && prior > 0 && set.drop_pose_prior_when_deep;
    if (prior_dropped) pushed_out = refine_and_push_out(0);
    // Still deep inside (or no metric depth): the image-blind push out.
    const bool pushed_blind = !use_hand_depth || !pushed_out;
    if (pushed_blind) refine_hand(*model, *physics, in_camera, in.object_points, hand);
    // L_phy's contact term: a hand that stops a few mm short of the object is pulled onto it.
    const ContactClosingResult closed_gap =
        close_contact(*model, *physics, in_camera, in.object_points, hand, set.closing);
    const double nearest = closed_gap.gap_after_m;  // the final hand's gap, closed or not
    if (nearest > set.contact_m)
      throw ComponentError("ManoParams",
                           "the refined hand does not touch the object (" +
                               std::to_string(nearest * 1e3) + " mm away)",
                           {{"nearest_mm", nearest * 1e3}}, kNonInteractive);
    // The final hand against the image it was fitted to.
    const HandPose final_pose = pose_hand(*model, hand);
    const HandImageAgreement agreement =
        keypoint_agreement(final_pose.joints, cam, hic.observation.keypoints,
                           hic.observation.confidence, set.keypoint_min_confidence);
    const double visible_iou = visible_hand_mask_iou(
        ObjectMesh{final_pose.vertices, model->faces, {}}, seen, cam, pair.hoi_hand_mask);
    if (agreement.keypoint_relative > set.max_keypoint_relative)
      throw ComponentError("ManoParams",
                           "the refined hand's joints are " +
                               std::to_string(agreement.keypoint_median_px) +
                               " px (median) from the keypoints, " +
                               std::to_string(agreement.keypoint_relative) + " of the hand's size",
                           {{"keypoint_median_px", agreement.keypoint_median_px},
                            {"keypoint_relative", agreement.keypoint_relative},
                            {"threshold", set.max_keypoint_relative}},
                           kPoseFailure);
    if (visible_iou < set.min_visible_hand_iou)
      throw ComponentError(
          "ManoParams",
          "the refined hand's visible pixels do not fit the hand mask (IoU " +
              std::to_string(visible_iou) + ")",
          {{"visible_mask_iou", visible_iou}, {"threshold", set.min_visible_hand_iou}},
          kPoseFailure);
    // Object-centric world: w = lambda c; the camera x = R w + lambda t.
    Camera& camera = e.emplace<Camera>();
    camera.K << static_cast<float>(cam.fx), 0, static_cast<float>(cam.cx), 0,
        static_cast<float>(cam.fy), static_cast<float>(cam.cy), 0, 0, 1;
    camera.R = pose.R.cast<float>();
    camera.t = (lambda * pose.t).cast<float>();
    camera.image_size = {pair.hoi.cols, pair.hoi.rows};
    ObjectMesh& mesh = e.emplace<ObjectMesh>();
    mesh = obj.mesh;
    mesh.vertices *= static_cast<float>(lambda);
    e.emplace<ObjectPoints>() = sample_surface_points(mesh, set.object_points, e.id());
    ManoParams& world = e.emplace<ManoParams>();
    world =
        transform_hand(*model, hand, pose.R.transpose(), -pose.R.transpose() * (lambda * pose.t));
    const HandPose wp = pose_hand(*model, world);
    e.emplace<HandVertices>() = HandVertices{wp.vertices, model->name};
    e.emplace<Joints21>() = Joints21{wp.joints};
    // The contact zone in the world frame (w = R^T (x - lambda t)), its normals from the points.
    ContactZone& zone = e.emplace<ContactZone>();
    const PointsXd zone_normals = estimate_normals(in.contact_zone, Eigen::Vector3d::Zero());
    zone.points_m =
        ((in.contact_zone.rowwise() - (lambda * pose.t).transpose()) * pose.R).cast<float>();
    zone.normals = (zone_normals * pose.R).cast<float>();
    zone.icp_shift_m = icp.applied ? static_cast<float>(-icp.shift_m) : 0.f;
    Quality& q = e.emplace<Quality>();
    const auto& elev = e.find<ObjectElevation>()->result;
    q.set("elevation_deg", elev.elevation_deg);
    q.set("object_silhouette_iou", elev.silhouette_iou);
    q.set("object_colour_agreement", elev.colour_agreement);
    q.set("camera_soft_iou", placed.soft_iou());
    q.set("camera_first_start_soft_iou", placed.starts.first_iou);
    q.set("camera_best_start", placed.starts.best_start);
    q.set("camera_runner_up_soft_iou", placed.starts.runner_up_iou);
    q.set("camera_runner_up_deg", placed.starts.runner_up_deg);
    q.set("camera_full_runs", placed.starts.full_runs);
    q.set("focal_px", pose.focal_px);
    q.set("hamer_focal_convention_replaced", hic.hamer_convention_replaced ? 1.0 : 0.0);
    q.set("focal_from_hand_depth", hic.focal_estimate.applied ? 1.0 : 0.0);
    q.set("focal_from_hand_depth_px", hic.focal_estimate.focal_px);
    q.set("metres_per_canonical_unit", lambda);
    q.set("scale_from_covered_pixels", scale.covered ? 1.0 : 0.0);
    q.set("hand_mask_iou_init", r1.initial_mask_iou);
    q.set("hand_mask_iou", r2.final_mask_iou);
    q.set("hand_object_gap_mm", nearest * 1e3);
    q.set("hand_keypoint_median_px", agreement.keypoint_median_px);
    q.set("hand_keypoint_relative", agreement.keypoint_relative);
    q.set("hand_visible_mask_iou", visible_iou);
    q.set("contact_zone_points", icp.zone_points);
    q.set("contact_zone_icp_applied", icp.applied ? 1.0 : 0.0);
    q.set("contact_zone_icp_shift_mm", icp.applied ? icp.shift_m * 1e3 : 0.0);
    q.set("contact_zone_rms_before_mm", icp.rms_before_m * 1e3);
    q.set("contact_zone_rms_after_mm", icp.rms_after_m * 1e3);
    q.set("hand_depth_applied", hand_shift.applied ? 1.0 : 0.0);
    q.set("hand_depth_shift_mm", hand_shift.shift_m * 1e3);
    q.set("hand_depth_pixels", hand_shift.pixels);
    q.set("push_out_without_image", pushed_blind ? 1.0 : 0.0);
    q.set("push_out_passes", push.passes);
    q.set("pose_prior_dropped", prior_dropped ? 1.0 : 0.0);
    q.set("contact_closing_applied", closed_gap.applied ? 1.0 : 0.0);
    q.set("contact_closing_gap_before_mm", closed_gap.gap_before_m * 1e3);
    q.set("contact_closing_attracted", closed_gap.attracted);
  };
  return s;
}

}  // namespace freehoi
