// Stage 1, the hand (paper §3.2): the initial hand of the interaction frame I_hoi, in that
// frame's camera coordinates (OpenCV convention, metres), from one of two adapters:
//
//   HaMeR (`--hands DIR`): DIR/<video_id>.json, HaMeR's outputs converted from its torch.save
//     files by scripts/hamer-to-freehoi: {"frames": [{"frame", "global_orient" (1,3,3),
//     "hand_pose" (15,3,3) rotation matrices, "betas" (10), "pred_cam_t_full" (3, metres),
//     "scaled_focal_length" (pixels; HaMeR uses 5000/256 * max(W, H)), "is_right",
//     "pred_keypoints_2d" (21,2), "box", "img_size" [W, H]}]}. HaMeR's MANO has a flat hand
//     mean, so its hand_pose, as axis-angle, is freehoi's ManoParams.hand_pose; the vertices
//     in the camera are MANO(global_orient, hand_pose, betas) + pred_cam_t_full, which is
//     ManoParams.transl. Only right hands (is_right = 1) are read; HaMeR mirrors left ones.
//   OpenPose (`--keypoints DIR`): DIR/<video_id>/*_<frame:012d>_keypoints.json, OpenPose's
//     JSON (people[].hand_right_keypoints_2d, 21 x (x, y, confidence), pixels); the hand
//     model is fitted to the keypoints with Ceres (fit_hand_to_keypoints).
#pragma once

#include "systems/hand/hand_model.hpp"
#include "systems/recon/hand_files.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct KeypointFitOptions {
  int max_iterations = 100;
  // Weights of |hand_pose - prior|^2 (rad^2) against the pixel^2 residuals. Fitting from a
  // given start (a HaMeR estimate), the prior is that pose: start_pose_prior weighs a 2 px
  // keypoint error like 0.2 rad of one axis-angle component, about what synth-clips' noise
  // is (keypoints 2 px; HaMeR-format hands 10 deg a joint, 5.8 deg a component). At 1e-2, the
  // weight it had, the fit followed the keypoints' noise with the weakly seen joints: the
  // thumb's first joint went from 10 to 28 deg off the truth on the bench's 24 clips, the
  // joints 10 -> 7.9 deg mean; at 100, 6.7 and 4.0 deg (400: 6.6, 4.8). Initializing, the
  // prior is the flat hand, which is no measurement: flat_pose_prior.
  double start_pose_prior = 100;
  double flat_pose_prior = 1e-2;
  // L_phy's anatomy limits (hand_physics.hpp) as residuals: this many pixels per radian beyond
  // a limit. Without them the fit followed the keypoints' noise by winding joints: on the 24
  // synthetic clips of bench/recon_bench.cpp half the fits had a joint at 4-34 rad of
  // axis-angle. With 30 px/rad: hand MPVPE 6.42 -> 4.64 mm, contact IoU
  // 0.40 -> 0.47 (48 clips: 7.08 -> 4.75 mm, 0.39 -> 0.44); 10 px/rad gave 4.64 mm, 0.40.
  // 0 turns them off. The fitted joints are also given back wound to angles in [0, pi].
  double anatomy_px_per_rad = 30;
  double min_confidence = 0.1;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("max_iterations", s.max_iterations, "Ceres iterations of the keypoint fit");
    v("start_pose_prior", s.start_pose_prior,
      "prior weight towards the start pose (HaMeR's) in 3a");
    v("flat_pose_prior", s.flat_pose_prior, "prior weight towards the flat hand when initializing");
    v("anatomy_px_per_rad", s.anatomy_px_per_rad, "px per rad beyond an anatomy limit; 0 = off");
    v("min_confidence", s.min_confidence, "keypoints below this confidence are left out");
  }
};

struct KeypointFitReport {
  double initial_rms_px = 0;
  double final_rms_px = 0;
  int iterations = 0;
};

// Fits global rotation, translation and hand pose (shape kept) so that the model's 21
// keypoints project onto `obs.keypoints` through `camera` (intrinsics used). When
// `initialize`, obs.hand is first set from the keypoints: the flat hand turned so its
// wrist-to-middle direction matches the image's, at the depth at which its
// wrist-to-middle-knuckle length has the image's length; it is fitted twice, palm towards
// and palm away from the camera (keypoints cannot tell the two apart), and the fit with the
// smaller reprojection error is kept.
KeypointFitReport fit_hand_to_keypoints(const HandModel& model, const PinholeCamera& camera,
                                        HandObservation& obs, bool initialize,
                                        const KeypointFitOptions& options = {});

// The observation re-expressed for the camera's focal length `focal_px` (pixels), from the
// focal it was made with (obs.focal_px). HaMeR's scaled_focal_length is its crop convention,
// 5000 / 256 * max(W, H) (6250 px at 320 x 240), not the camera's: with it, the hand lies
// metres away, seen nearly orthographically. The hand moves along the camera's z only: its
// mean joint's depth z becomes z * focal_px / obs.focal_px, x and y kept. Through the new focal
// that joint projects to the pixel it did, and the hand's image keeps its size to first order
// in (the hand's depth extent / z); the perspective it then shows is the new camera's.
// obs.focal_px becomes focal_px. Throws std::invalid_argument when either focal is not
// positive.
void refocus_hand(const HandModel& model, HandObservation& obs, double focal_px);

// HaMeR's crop convention for a width x height frame: 5000 / 256 * max(W, H), pixels.
double hamer_crop_focal_px(int width, int height);

}  // namespace freehoi
