// The reconstruction's stages 1 and 2 as systems (paper §3.2; graphs/reconstruct.hpp wires
// them; stage 3 is hand_object_systems.hpp):
//
//   pair_images       FramePair + Masks (+ depth adapter)                 -> PairImages
//   object_init       ClipMeta + PairImages (+ mesh provider)             -> CanonicalObject
//   elevation_search  CanonicalObject + PairImages                        -> ObjectElevation
//   hand_init         ClipMeta + FramePair + PairImages (+ HaMeR or OpenPose files)
//                                                                         -> HandInCamera
//   camera_alignment  CanonicalObject + ObjectElevation + PairImages + HandInCamera
//                                                                         -> ObjectInCamera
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
#include "systems/recon/alignment_starts.hpp"
#include "systems/recon/camera_alignment.hpp"
#include "systems/recon/elevation_search.hpp"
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

}  // namespace freehoi
