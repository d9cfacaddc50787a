#include "cli/stage_flags.hpp"

#include <CLI/CLI.hpp>

#include "graphs/construct.hpp"
#include "graphs/reconstruct.hpp"

namespace freehoi {

void add_construct_flags(CLI::App& cmd, ConstructStages& con) {
  cmd.add_option("--masks", con.masks,
                 "grabcut (stand-in for SAM2), files (DIR/masks) or a mask directory");
  cmd.add_option("--matches", con.matches,
                 "sift (stand-in for RoMa) or a directory of correspondence files");
  cmd.add_option("--contact-sheets", con.contact_sheets_dir, "write one PNG per paired clip here");
  cmd.add_option("--action-groups", con.action_groups,
                 "action-group table (\"\": the data directory's action_groups.json)");
  cmd.add_option("--min-object-px", con.filter.min_object_side_px,
                 "filter step 4: shorter box side, px");
  cmd.add_option("--max-object-frac", con.filter.max_object_area_frac,
                 "filter step 5: box area / image area");
  cmd.add_option("--dt-iou", con.pairing.dt_iou_thres, "DT_IOU_THRES");
  cmd.add_option("--period-relative", con.pairing.period_relative,
                 "interaction period: frames whose dilated hand-object mask IoU exceeds this "
                 "fraction of the clip's largest (0 = the absolute 0.01 alone, which takes in "
                 "the frame before the hand touches)")
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_flag("!--reference-closest", con.pairing.reference_before,
               "the reference frame is the object-only frame closest to the period on either "
               "side (the paper's words), not the closest one before it");
  cmd.add_flag("!--no-ecc", con.pairing.ecc_fallback,
               "no dense fallback: a clip whose frames of contact all have too few "
               "correspondences fails, instead of being aligned by ECC (OpenCV's "
               "findTransformECC; not the paper's, which matches densely with RoMa)");
}

void add_reconstruct_flags(CLI::App& cmd, ReconstructStages& rec) {
  cmd.add_option("--recon-sheets", rec.contact_sheets_dir,
                 "write one PNG per clip here: I_ref, I_hoi, each stage's overlay, contacts");
  cmd.add_option("--meshes", rec.meshes_dir,
                 "InstantMesh outputs: DIR/<video_id>.obj (canonical frame, docs)");
  cmd.add_option("--mesh-library", rec.mesh_library,
                 "stand-in: retrieve the best-matching mesh of this store");
  cmd.add_option("--hands", rec.hands_dir,
                 "HaMeR outputs: DIR/<video_id>.json (scripts/hamer-to-freehoi)");
  cmd.add_option("--keypoints", rec.keypoints_dir,
                 "OpenPose JSON: DIR/<video_id>/*_<frame>_keypoints.json, or \"mediapipe\": "
                 "MediaPipe Hands (data/open/mediapipe-hands, run in headless Chromium) on the "
                 "interaction frame, the default without --hands and --keypoints (a few seconds "
                 "to start, then about 0.5 s a sample; docs/reconstruction.md)");
  cmd.add_option("--focal-px", rec.hand_init.focal_px,
                 "the camera's focal length, pixels (0: unknown): replaces HaMeR's "
                 "scaled_focal_length (its crop convention, 5000/256 * max(W, H), not the "
                 "camera's; the hand is moved to keep its image) and the keypoint fit's "
                 "max(W, H). Camera alignment starts from the focal and barely moves it. "
                 "Without it, a file whose focal is that convention is refocused to the focal "
                 "measured from the hand with metric --depth (the hand at the map's depth sized "
                 "as its keypoints are; Quality focal_from_hand_depth), else to max(W, H), a "
                 "guess (Quality hamer_focal_convention_replaced)")
      ->check(CLI::NonNegativeNumber);
  cmd.add_flag("!--no-focal-from-depth", rec.hand_init.focal_from_depth,
               "without --focal-px, refocus a HaMeR-convention file's hand (or fit the "
               "keypoints-only hand) at max(W, H) even with metric depth, instead of the focal "
               "measured from the hand");
  cmd.add_option("--depth", rec.depth_dir,
                 "optional metric depth maps: DIR/<video_id>/<frame>.png (16-bit mm) or .npy "
                 "(metres); they fix the object's metric scale and the hand's distance");
  cmd.add_flag("!--depth-relative", rec.hand_object.depth_metric,
               "the depth maps are relative (a monocular estimator): use them only in the "
               "scale-invariant L_depth of camera alignment");
  cmd.add_flag("!--no-hand-depth", rec.hand_object.hand_depth,
               "with metric depth, leave the hand's distance to the contact zone (L_icp), as "
               "the paper's stage 3 does, instead of the depth map (freehoi's addition)");
  cmd.add_flag("!--no-contact-closing", rec.hand_object.closing.enabled,
               "leave a hand that stops 2-10 mm short of the object there, instead of pulling "
               "it on with L_phy's contact term (contact_closing.hpp)");
  cmd.add_option("--object-scores", rec.object_scores,
                 "JSON {video_id: score} (e.g. CLIP) instead of the stand-in score");
  cmd.add_option(
      "--dsc", rec.dsc_dir,
      "VLM answers to dsc-prompts: DIR/<video_id>.json, validated; without one (or refused) the "
      "DSC is the rule-based default from the part contacts, not a VLM");
  cmd.add_option("--hand-model", rec.hand, "hand model");
}

}  // namespace freehoi
