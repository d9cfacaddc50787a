// ReconstructionQuality: what each stage of the reconstruction (paper §3.2,
// docs/reconstruction.md) measured about a sample it accepted, one typed field per figure, named
// as the C++ member, with its unit in the name and in the schema (the dataset's "units"
// attribute). Read it to filter a dataset or to see
// why a sample is what it is; the quality gate's bounds are in the settings
// (`freehoi settings reconstruct`). Flags are 0 or 1; NaN: not measured.
//
// Stores written before this component held the same figures in Quality's names and values
// (some in millimetres, named *_mm); freehoi still reads those (recovery falls back to them).
#pragma once

#include <cstdint>
#include <limits>

namespace freehoi {

struct ReconstructionQuality {
  static constexpr const char* kName = "ReconstructionQuality";
  static constexpr int kVersion = 2;  // 2: object_colour_correlation
  static constexpr int kOldestVersion = 1;
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

  // Stage 1, the object: the elevation search's best render against I_ref.
  double elevation_deg = kNaN;              // degrees
  double object_silhouette_iou = kNaN;      // 0..1
  double object_colour_agreement = kNaN;    // 0..1
  double object_colour_correlation = kNaN;  // -1..1; NaN: too plain to compare (version 2)
  // Stage 2, the camera alignment (alignment_starts.hpp).
  double camera_soft_iou = kNaN;              // the chosen pose's soft IoU with M_inpaint
  double camera_first_start_soft_iou = kNaN;  // the first start's
  std::int32_t camera_best_start = 0;         // index of the start chosen (0: the first)
  double camera_runner_up_soft_iou = kNaN;    // the best distinct other start's, NaN: none
  double camera_runner_up_deg = kNaN;         // degrees between it and the chosen pose
  std::int32_t camera_full_runs = 0;          // starts run to the end
  double focal_px = kNaN;                     // the camera's focal length, pixels
  // Stage 1, the hand's initialisation (hand_init.hpp).
  std::uint8_t hamer_focal_convention_replaced = 0;  // HaMeR's crop focal taken as unknown
  std::uint8_t focal_from_hand_depth = 0;            // the focal measured from metric depth
  double focal_from_hand_depth_px = kNaN;            // that measurement, pixels
  // Stage 3, the object's scale (object_scale.hpp).
  double metres_per_canonical_unit = kNaN;     // lambda, metres
  std::uint8_t scale_from_covered_pixels = 0;  // from the pixels the hand covers
  // Stage 3, the hand (hand_object_systems.hpp).
  double hand_mask_iou_init = kNaN;            // before 3a's refinement
  double hand_mask_iou = kNaN;                 // after 3b
  double hand_object_gap_m = kNaN;             // the final hand's nearest distance, metres
  double hand_keypoint_median_px = kNaN;       // the final joints against the keypoints, px
  double hand_keypoint_relative = kNaN;        // that / the keypoints' box diagonal
  double hand_visible_mask_iou = kNaN;         // the final hand's visible pixels, 0..1
  std::int32_t contact_zone_points = 0;        // the contact zone's 3D points
  std::uint8_t contact_zone_icp_applied = 0;   // the zone's ICP moved the hand
  double contact_zone_icp_shift_m = 0;         // along its ray, metres (0: not applied)
  double contact_zone_rms_before_m = kNaN;     // the ICP's truncated RMS, metres
  double contact_zone_rms_after_m = kNaN;      //
  std::uint8_t hand_depth_applied = 0;         // metric depth placed the hand
  double hand_depth_shift_m = 0;               // along z, metres
  std::int32_t hand_depth_pixels = 0;          // pixels of that median
  std::uint8_t push_out_without_image = 0;     // refine_hand's image-blind push out ran
  std::int32_t push_out_passes = 0;            // 3c's passes
  std::uint8_t pose_prior_dropped = 0;         // 3b and 3c ran again without L_prior
  std::uint8_t contact_closing_applied = 0;    // L_phy's contact term closed a gap
  double contact_closing_gap_before_m = kNaN;  // the gap it started from, metres
  std::int32_t contact_closing_attracted = 0;  // hand vertices it pulled to the surface

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("elevation_deg", s.elevation_deg, "deg");
    v("object_silhouette_iou", s.object_silhouette_iou, "");
    v("object_colour_agreement", s.object_colour_agreement, "");
    v("object_colour_correlation", s.object_colour_correlation, "");
    v("camera_soft_iou", s.camera_soft_iou, "");
    v("camera_first_start_soft_iou", s.camera_first_start_soft_iou, "");
    v("camera_best_start", s.camera_best_start, "");
    v("camera_runner_up_soft_iou", s.camera_runner_up_soft_iou, "");
    v("camera_runner_up_deg", s.camera_runner_up_deg, "deg");
    v("camera_full_runs", s.camera_full_runs, "");
    v("focal_px", s.focal_px, "px");
    v("hamer_focal_convention_replaced", s.hamer_focal_convention_replaced, "");
    v("focal_from_hand_depth", s.focal_from_hand_depth, "");
    v("focal_from_hand_depth_px", s.focal_from_hand_depth_px, "px");
    v("metres_per_canonical_unit", s.metres_per_canonical_unit, "m");
    v("scale_from_covered_pixels", s.scale_from_covered_pixels, "");
    v("hand_mask_iou_init", s.hand_mask_iou_init, "");
    v("hand_mask_iou", s.hand_mask_iou, "");
    v("hand_object_gap_m", s.hand_object_gap_m, "m");
    v("hand_keypoint_median_px", s.hand_keypoint_median_px, "px");
    v("hand_keypoint_relative", s.hand_keypoint_relative, "");
    v("hand_visible_mask_iou", s.hand_visible_mask_iou, "");
    v("contact_zone_points", s.contact_zone_points, "");
    v("contact_zone_icp_applied", s.contact_zone_icp_applied, "");
    v("contact_zone_icp_shift_m", s.contact_zone_icp_shift_m, "m");
    v("contact_zone_rms_before_m", s.contact_zone_rms_before_m, "m");
    v("contact_zone_rms_after_m", s.contact_zone_rms_after_m, "m");
    v("hand_depth_applied", s.hand_depth_applied, "");
    v("hand_depth_shift_m", s.hand_depth_shift_m, "m");
    v("hand_depth_pixels", s.hand_depth_pixels, "");
    v("push_out_without_image", s.push_out_without_image, "");
    v("push_out_passes", s.push_out_passes, "");
    v("pose_prior_dropped", s.pose_prior_dropped, "");
    v("contact_closing_applied", s.contact_closing_applied, "");
    v("contact_closing_gap_before_m", s.contact_closing_gap_before_m, "m");
    v("contact_closing_attracted", s.contact_closing_attracted, "");
  }
};

}  // namespace freehoi
