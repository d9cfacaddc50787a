// What the reconstruction's inputs look like in a synthetic clip set (freehoi synth-clips
// --inputs): `oracle`, the exact object mesh, metric depth, HaMeR files with the true focal
// length and betas, the renderer's masks and the clean video; or `realistic`, every adapter's
// input carrying the kind of error the real tool makes. The truth (gt/) is the same for both.
//
// Realistic, and where each size comes from:
//   object mesh (InstantMesh, image-to-3D from one frame): the surface smoothed
//     (mesh_smoothing passes of Taubin smoothing, lambda 0.5, mu -0.53: the fine detail a
//     multi-view diffusion + LRM pipeline loses at its 3-5 mm voxel size), each axis scaled
//     by its own error (sd mesh_scale_sd: single-view shape is ambiguous along the view axis,
//     and InstantMesh's own Chamfer errors on GSO are a few per cent of the object's size),
//     the side the reference frame does not see made up (its depth along the view axis
//     rescaled by a factor drawn in [1 - mesh_back_error, 1 + mesh_back_error]), and the
//     colours projected from the reference frame (unseen vertices get the mean seen colour);
//   hand files (HaMeR): scaled_focal_length in HaMeR's crop convention (5000 / 256 * max(W, H),
//     as its demo writes it) with pred_cam_t_full consistent with that focal, betas from the
//     prior (zeros: HaMeR's shape is a weak guess), the global orientation off by
//     hamer_orient_deg (sd, about a random axis) and the depth along the ray off by
//     hamer_depth_sd of itself (the single-view depth ambiguity users report), on top of the
//     per-joint noise of hand_noise_deg; and in the keypoint files, a joint the object or
//     table hides guessed with hidden_keypoint_px of noise (the visible ones: keypoint_noise_px)
//     (either profile marks hidden joints with low confidence);
//   depth: none (Something-Something has no depth) or relative, as a monocular network (MiDaS,
//     Depth Anything) gives it once turned from disparity into depth: unknown scale and shift
//     per frame, a smooth error of depth_smooth_error of itself, edges bled over
//     depth_edge_px (reconstruct --depth DIR/depth-relative --depth-relative reads it);
//   masks (SAM2): the boundary moved by up to mask_boundary_px (a smooth random field), a hole
//     in mask_hole_rate of the frames, and in mask_bleed_rate of the frames with both masks
//     the hand's mask taking the object's pixels within mask_bleed_px of it;
//   video: a Gaussian blur of blur_px (sd), sensor noise of noise_level (sd, 0-255), an
//     exposure gain per clip of sd exposure_sd; then the container's lossy codec.
#pragma once

#include <opencv2/core.hpp>
#include <random>
#include <string>

#include "components/object_mesh.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct InputProfile {
  std::string name = "oracle";  // oracle or realistic: input_profile(name) gives the preset
  // object mesh
  int mesh_smoothing = 0;      // Taubin passes
  double mesh_scale_sd = 0;    // per-axis relative scale error (sd)
  double mesh_back_error = 0;  // unseen side's depth factor in [1 - e, 1 + e]
  bool mesh_colours_from_frame = false;
  // hand files
  bool hamer_crop_focal = false;   // HaMeR's 5000/256*max(W,H) instead of the true focal
  bool hamer_prior_betas = false;  // betas 0 instead of the truth
  double hamer_orient_deg = 0;     // global orientation error (sd), degrees
  double hamer_depth_sd = 0;       // depth-along-the-ray error (sd), fraction of the depth
  double hidden_keypoint_px = 0;   // keypoints of hidden joints: noise (sd), px; 0 = as visible
  // depth
  std::string depth = "metric";   // metric, relative or none
  double depth_smooth_error = 0;  // relative: smooth error, fraction of the depth
  int depth_edge_px = 0;          // relative: edges bled over this many pixels
  // masks
  double mask_boundary_px = 0;
  double mask_hole_rate = 0;
  double mask_bleed_rate = 0;
  int mask_bleed_px = 0;
  // video
  double blur_px = 0;
  double noise_level = 0;
  double exposure_sd = 0;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("name", s.name, "oracle or realistic: the preset the other fields start from");
    v("mesh_smoothing", s.mesh_smoothing, "object mesh: Taubin smoothing passes");
    v("mesh_scale_sd", s.mesh_scale_sd, "object mesh: per-axis relative scale error (sd)");
    v("mesh_back_error", s.mesh_back_error,
      "object mesh: the unseen side's depth factor lies in [1 - e, 1 + e]");
    v("mesh_colours_from_frame", s.mesh_colours_from_frame,
      "object mesh: colours projected from the reference frame");
    v("hamer_crop_focal", s.hamer_crop_focal,
      "hand files: HaMeR's focal convention 5000/256*max(W,H), not the true focal");
    v("hamer_prior_betas", s.hamer_prior_betas, "hand files: betas from the prior (0)");
    v("hamer_orient_deg", s.hamer_orient_deg, "hand files: global orientation error (sd), deg");
    v("hamer_depth_sd", s.hamer_depth_sd,
      "hand files: depth-along-the-ray error (sd), fraction of the depth");
    v("hidden_keypoint_px", s.hidden_keypoint_px,
      "keypoint files: noise (sd) of a joint the object or table hides, px; 0 = as a visible one");
    v("depth", s.depth, "metric (depth/), relative (depth-relative/) or none");
    v("depth_smooth_error", s.depth_smooth_error,
      "relative depth: smooth error, fraction of the depth");
    v("depth_edge_px", s.depth_edge_px, "relative depth: edges bled over this many pixels");
    v("mask_boundary_px", s.mask_boundary_px, "masks: boundary moved by up to this, px");
    v("mask_hole_rate", s.mask_hole_rate, "masks: share of frames with a hole");
    v("mask_bleed_rate", s.mask_bleed_rate,
      "masks: share of frames where the hand's mask takes object pixels");
    v("mask_bleed_px", s.mask_bleed_px, "masks: how far the hand's mask bleeds, px");
    v("blur_px", s.blur_px, "video: Gaussian blur (sd), px");
    v("noise_level", s.noise_level, "video: sensor noise (sd), 0-255");
    v("exposure_sd", s.exposure_sd, "video: exposure gain per clip (sd)");
  }
};

// The preset `name` (oracle or realistic); throws std::invalid_argument for another name.
InputProfile input_profile(const std::string& name);

// The object (rest frame, metres, with vertex colours) as an image-to-3D model gives it from
// the reference frame `frame` (BGR) seen through `camera` with the object at rest, `depth` that
// frame's rendered depth (CV_32F metres) for the visibility of each vertex.
ObjectMesh image_to_3d_mesh(const ObjectMesh& rest, const cv::Mat& frame, const cv::Mat& depth,
                            const PinholeCamera& camera, const InputProfile& p,
                            std::mt19937_64& rng);

// SAM2-like masks from the true visible masks (CV_8U 0/255), in place.
void segmenter_masks(cv::Mat& hand, cv::Mat& object, const InputProfile& p, std::mt19937_64& rng);

// A camera's frame from the rendered one (BGR): blur, noise and the clip's exposure gain.
cv::Mat camera_frame(const cv::Mat& rendered, double gain, const InputProfile& p,
                     std::mt19937_64& rng);

// Relative depth as a monocular network gives it (CV_16U, unknown scale and shift per frame,
// 0 = nothing), from the metric depth (CV_32F metres, 0 = nothing).
cv::Mat monocular_depth(const cv::Mat& depth_m, const InputProfile& p, std::mt19937_64& rng);

}  // namespace freehoi
