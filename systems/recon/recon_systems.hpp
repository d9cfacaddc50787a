// The reconstruction stages as systems (paper §3.2; graphs/reconstruct.hpp wires them):
//
//   pair_images        FramePair + Masks (+ depth adapter)       -> PairImages
//   object_init        ClipMeta + PairImages (+ mesh provider)   -> CanonicalObject
//   elevation_search   CanonicalObject + PairImages              -> ObjectElevation
//   hand_init          ClipMeta + FramePair + PairImages (+ HaMeR or OpenPose files) ->
//   HandInCamera camera_alignment   CanonicalObject + ObjectElevation + PairImages + HandInCamera
//   -> ObjectInCamera hand_object        everything above -> Camera, ObjectMesh, ObjectPoints,
//   ManoParams,
//                      HandVertices, Joints21 (object-centric world, metres), Quality
//
// Failures carry the paper's categories (appendix, "Reconstruction Analysis") in
// Failure::category: "Geometric Reconstruction Failure" (no mesh, or its render does not match
// I_ref), "Pose Estimation Failure" (no hand, or the camera alignment does not fit M_inpaint),
// "Non-Interactive" (the refined hand does not touch the object), "Other" (anything else:
// unreadable inputs).
#pragma once

#include <memory>
#include <string>

#include "components/failure_categories.hpp"
#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/hand/mediapipe_hands.hpp"
#include "systems/recon/camera_alignment.hpp"
#include "systems/recon/contact_closing.hpp"
#include "systems/recon/contact_zone_icp.hpp"
#include "systems/recon/elevation_search.hpp"
#include "systems/recon/hand_refinement.hpp"
#include "systems/recon/object_scale.hpp"
#include "systems/recon/object_source.hpp"

namespace freehoi {

// depth_dir: "" or DIR with <video_id>/<frame:05d>.png (16-bit, millimetres) or .npy (float).
System make_pair_images_system(std::string depth_dir);

// scores: "" or a JSON file {video_id: score in 0..1} (e.g. CLIP similarity computed outside),
// used instead of the built-in stand-in score; below min_score the clip fails as a Geometric
// Reconstruction Failure.
struct ObjectInitSettings {
  int num_points = 3000;
  std::uint64_t seed = 0;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("num_points", s.num_points, "N_O points sampled on the object mesh");
    v("seed", s.seed, "sampling seed (with the entity id)");
  }
};
System make_object_init_system(std::shared_ptr<const ObjectMeshProvider> provider,
                               const ObjectInitSettings& s = {});
System make_elevation_system(const ElevationSearchSettings& s = {}, std::string score_file = "",
                             double min_score = 0.5);

struct HandInitSettings {
  // HaMeR initializes; OpenPose's keypoints are the 2D evidence of L_j2d (with HaMeR) or are
  // fitted to initialize (alone). keypoints_dir "mediapipe" (kMediapipeKeypoints), or neither
  // given: the keypoints are MediaPipe Hands' on the interaction frame (mediapipe_hands.hpp).
  std::string hamer_dir, keypoints_dir;
  MediapipeHandsSettings mediapipe;
  double default_focal_factor = 1.0;  // without HaMeR: focal = factor * max(W, H)
  // > 0: the camera's focal length (pixels), in place of HaMeR's scaled_focal_length (the
  // hand refocused to it, refocus_hand) and of default_focal_factor. Camera alignment starts
  // from it and barely moves it (docs/reconstruction.md).
  double focal_px = 0;
  // Without focal_px, a HaMeR file whose scaled_focal_length is HaMeR's crop convention
  // (5000/256 * max(W, H) of the frame, within 0.1 %) says nothing of the camera: its hand is
  // refocused to default_focal_factor * max(W, H), the focal the keypoint fit assumes. Any
  // other focal in the file is taken as the camera's.
  bool replace_hamer_convention = true;
  // With a metric depth map, such a file's hand is refocused instead to the focal measured
  // from the depth map and the keypoints (focal_from_depth.hpp: the hand at the map's depth,
  // the focal that sizes it as the keypoints do; OpenPose's keypoints when given, else the
  // file's); the guess stays where that measurement is refused. Without HaMeR files and
  // focal_px, the keypoint fit's guessed focal is measured the same way, and the hand refitted
  // at it. The graph sets it false for relative depth (HandObjectSettings::depth_metric).
  bool focal_from_depth = true;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("default_focal_factor", s.default_focal_factor, "without HaMeR: focal = factor * max(W, H)");
    v("focal_px", s.focal_px, "px: the camera's focal; 0 = unknown");
    v("replace_hamer_convention", s.replace_hamer_convention,
      "a HaMeR file's crop-convention focal taken as unknown");
    v("focal_from_depth", s.focal_from_depth, "measure the focal from the hand and metric depth");
    v("mediapipe", s.mediapipe, "MediaPipe Hands, the keypoints without HaMeR or OpenPose files");
  }
  bool uses_mediapipe() const {
    return keypoints_dir == kMediapipeKeypoints || (hamer_dir.empty() && keypoints_dir.empty());
  }
};
System make_hand_init_system(std::shared_ptr<const HandModel> model, const HandInitSettings& s);

struct CameraAlignmentSystemSettings {
  CameraAlignmentSettings alignment;
  // Camera alignment from several starts (alignment_starts.hpp), and then two distinct poses
  // that fit alike are a Pose Estimation Failure (reject_ambiguous). Off by default: on 72
  // realistic synthetic clips (no depth) the check rejected 3 of the 26 accepted silent
  // failures and 3 correct samples, so the silhouette does not tell those poses apart well
  // enough to gate on (docs/reconstruction.md).
  bool several_starts = false;
  AlignmentStartsSettings starts;
  bool reject_ambiguous = true;
  double min_iou = 0.6;  // below: Pose Estimation Failure

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("alignment", s.alignment, "");
    v("several_starts", s.several_starts,
      "align from several starts and test the pose for ambiguity (alignment_starts.hpp)");
    v("starts", s.starts, "");
    v("reject_ambiguous", s.reject_ambiguous,
      "with several_starts: two distinct poses that fit alike are a Pose Estimation Failure");
    v("min_iou", s.min_iou, "below: Pose Estimation Failure");
  }
};
System make_camera_alignment_system(const CameraAlignmentSystemSettings& s = {});

struct HandObjectSettings {
  HandRefinementSettings refinement;
  ObjectScaleSettings scale;
  double contact_m = 0.01;  // a hand farther than this from the object: Non-Interactive
  // The final hand against the image (hand_image_agreement.hpp): keypoints of at least this
  // confidence are compared.
  double keypoint_min_confidence = 0.5;
  // Past either bound the final hand has left its evidence: Pose Estimation Failure. Generous:
  // on 51 accepted realistic clips the figures were at most 0.18 and at least 0.36.
  double max_keypoint_relative = 0.25;  // median keypoint error / the keypoints' box diagonal
  double min_visible_hand_iou = 0.25;   // the final hand's visible pixels against the hand mask
  // The depth adapter's maps are metric (16-bit PNG in millimetres, .npy in metres): they then
  // give the object's scale (object_scale_from_depth) and, with hand_depth, the hand's
  // distance. False for relative depth (a monocular estimator): only camera alignment's
  // scale-invariant L_depth uses it.
  bool depth_metric = true;
  // With metric depth: the full refinement (3b) runs without L_icp, and after it the hand moves
  // along its ray to the depth the map sees (hand_depth.hpp), before the push out of the
  // object. The depth then fixes the hand's distance, which L_icp only guesses: the contact
  // zone is the surface behind the visible hand, which a hand touching with its fingertips
  // does not lie on (on 24 synthetic clips it halved MPVPE: docs/reconstruction.md, stage 3).
  // freehoi's addition: the paper's stage 3 has no depth term.
  bool hand_depth = true;
  // With metric depth, 3c: after the depth places the hand, a short last L_align pass pushes it
  // out of the object: L_mask^H + L_j2d + L_phy with a heavy L_pen, and L_depth^H holding the
  // visible surface on the map (hand_refinement.hpp). Without metric depth the push out is
  // refine_hand's, which has no image terms and moves the hand off its keypoints (by more than
  // their noise); without L_depth^H the pass pushes hands back along their rays. The figures:
  // docs/reconstruction.md, stage 3.
  HandRefinementSettings final_pass = [] {
    HandRefinementSettings r;
    r.iterations = 20;
    r.icp_weight = 0;
    r.physics.penetration = 1000;
    r.depth_weight = 100;
    return r;
  }();
  // A hand still deeper than this inside the object after 3c's pass (its deepest vertex,
  // metres) gets up to final_pass_extra more passes, L_pen final_pass_growth times heavier
  // each (push_out_in_image, Quality push_out_passes); still deeper after those, refine_hand's
  // push out after all (Quality push_out_without_image = 1). The extra passes keep the image
  // terms where refine_hand's push out would drop them (docs/reconstruction.md, stage 3).
  double final_pass_max_depth_m = 0.002;
  int final_pass_extra = 2;
  double final_pass_growth = 10;
  // L_prior's weight (1 / rad^2, hand_refinement.hpp) in every pass after 3a (the first, with
  // the mask and keypoints only; 3b; 3c): the finger pose is held near 3a's fit, which holds
  // HaMeR's pose and the keypoints together. When 3c then leaves the hand deeper than
  // final_pass_max_depth_m, 3b and 3c run again without it (Quality pose_prior_dropped = 1),
  // before refine_hand's push out. freehoi's addition; measured with 3a's start prior
  // (hand_init.hpp) in docs/reconstruction.md, stage 3. Both priors only with hand_depth:
  // without it (the paper's stage 3, L_icp placing the hand) 3a keeps the weak
  // flat_pose_prior and L_prior is off, where they were measured worse.
  double pose_prior_weight = 0.1;
  bool drop_pose_prior_when_deep = true;  // false: no second 3b and 3c without L_prior
  // Last in stage 3: L_phy's contact term pulls a hand that stops short of the object onto it
  // (contact_closing.hpp).
  ContactClosingSettings closing;
  int object_points = 3000;
  // Before the full refinement, PCL's ICP moves the hand along its ray to the contact zone
  // (contact_zone_icp.hpp). Not when hand_depth places the hand.
  bool icp_init = true;
  ContactZoneIcpSettings icp;
  // The contact zone's pixels: the hand mask grown by this many pixels, within M_inpaint. 0 is
  // the paper's zone. Growing it gives side contacts a zone: on 24 synthetic clips 4 px raised
  // the yield from 13 to 22 but pulled good hands off (MPVPE of the 13: 16 -> 25 mm), so 0.
  int zone_dilate_px = 0;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("refinement", s.refinement, "");
    v("scale", s.scale, "");
    v("contact_m", s.contact_m, "a hand farther than this from the object: Non-Interactive");
    v("keypoint_min_confidence", s.keypoint_min_confidence,
      "keypoints compared with the final hand's joints: at least this confidence");
    v("max_keypoint_relative", s.max_keypoint_relative,
      "the final hand's median keypoint error / the keypoints' box diagonal above this: Pose "
      "Estimation Failure");
    v("min_visible_hand_iou", s.min_visible_hand_iou,
      "the final hand's visible pixels against the hand mask, IoU below this: Pose Estimation "
      "Failure");
    v("depth_metric", s.depth_metric, "the depth maps are metric (else relative: L_depth only)");
    v("hand_depth", s.hand_depth, "place the hand at the depth the map sees (metric depth)");
    v("final_pass", s.final_pass, "");
    v("final_pass_max_depth_m", s.final_pass_max_depth_m,
      "m: deeper than this after 3c: an extra pass");
    v("final_pass_extra", s.final_pass_extra, "3c's extra passes at most");
    v("final_pass_growth", s.final_pass_growth, "L_pen's growth per extra pass");
    v("pose_prior_weight", s.pose_prior_weight, "L_prior's weight (1/rad^2) after 3a");
    v("drop_pose_prior_when_deep", s.drop_pose_prior_when_deep,
      "false: no second 3b and 3c without L_prior");
    v("closing", s.closing, "");
    v("object_points", s.object_points, "object points of the stored sample");
    v("icp_init", s.icp_init, "PCL's ICP moves the hand to the contact zone first");
    v("icp", s.icp, "");
    v("zone_dilate_px", s.zone_dilate_px,
      "px the hand mask grows for the contact zone; 0 = the paper");
  }
};
System make_hand_object_system(std::shared_ptr<const HandModel> model,
                               const HandObjectSettings& s = {});

}  // namespace freehoi
