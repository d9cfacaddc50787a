// The inputs of the reconstruction adapters for a synthetic clip, written as the real tools
// write them, so every adapter runs end to end here and its result can be checked against the
// clip's ground truth:
//
//   meshes/<id>.obj   the true object, re-expressed in InstantMesh's canonical frame
//                     (instantmesh_frame.hpp: z up, centred, at a random scale of radius
//                     0.8-1.2), vertex colours as "v x y z r g b" (0-1): InstantMesh's output
//                     with a perfect reconstruction
//   hamer/<id>.json   HaMeR's outputs per frame with a visible hand, in the camera frame of
//                     that frame: global_orient (1,3,3) and hand_pose (15,3,3) rotation
//                     matrices, betas (10), pred_cam_t_full (3, metres), scaled_focal_length
//                     (the clip's true focal length, or with the realistic profile HaMeR's
//                     5000/256*max(W,H) and the translation to match),
//                     is_right, pred_keypoints_2d (21,2, pixels), box, img_size. Noise: every
//                     joint's rotation (the global one too) turned by `joint_deg` about a
//                     random axis, the translation moved by `transl_m` in a random direction
//   openpose/<id>/<id>_<frame:012d>_keypoints.json
//                     OpenPose's JSON: people[0].hand_right_keypoints_2d = 21 x (x, y, c),
//                     the true keypoints projected, plus Gaussian noise of `keypoint_px`
//                     (c `visible_confidence`), or of `hidden_keypoint_px` for a joint the
//                     object or table hides (c `hidden_confidence`; SyntheticClip::joint_hidden)
//   depth/<id>/<frame:05d>.png
//                     16-bit depth in millimetres (0 = no surface), the whole scene
//
// The hand's numbers are in the built-in hand's parameterization (the clips are made with it);
// MANO's files would carry MANO's.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "systems/hand/hand_model.hpp"
#include "systems/synth/input_profile.hpp"
#include "systems/synth/synthetic_clip.hpp"

namespace freehoi {

struct AdapterNoise {
  double joint_deg = 10;
  double transl_m = 0.02;
  double keypoint_px = 2;           // visible joints, pixels (sd)
  double hidden_keypoint_px = 2;    // joints hidden by the object or table, pixels (sd)
  double visible_confidence = 0.9;  // OpenPose's c of a visible joint
  double hidden_confidence = 0.2;   // and of a hidden one
};

// Writes the files above under out_dir for clip `id`; returns the ground truth that relates
// them to the clip: {"canonical": {"scale", "centre_rest_m", "elevation_deg"}, "cameras":
// per frame {"R", "t"}, "hamer_frames": [...]}. Deterministic in `seed`.
// `profile` (input_profile.hpp) adds the real tools' errors: the mesh as image-to-3D gives it,
// HaMeR's focal convention, prior betas and orientation and depth errors, relative or no depth
// (depth-relative/<id>/<frame:05d>.png: 16-bit relative depth, unknown scale and shift per
// frame, in place of depth/).
nlohmann::json write_adapter_files(const std::string& out_dir, const std::string& id,
                                   const SyntheticClip& clip, const HandModel& model,
                                   const AdapterNoise& noise, const InputProfile& profile,
                                   std::uint64_t seed);

}  // namespace freehoi
