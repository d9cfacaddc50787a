// The reconstruction's stage 3 (paper §3.2, "hand-object refinement") as systems, each a
// step of the stage with its result a transient component (recon_state.hpp); graphs/
// reconstruct.hpp wires them, and the order follows from what each reads:
//
//   hand_fit         HandInCamera + ObjectInCamera + PairImages          -> HandFit
//                    3a: the hand fitted to the keypoints, then to the hand mask (L_mask^H,
//                    L_j2d), at the camera alignment's focal length
//   metric_object    CanonicalObject + ObjectInCamera + PairImages + HandFit -> MetricObject
//                    the object's metric scale (object_scale.hpp) and the object in the camera
//                    frame, metres: its sealed mesh, its points, its depth render, the contact
//                    zone; Non-Interactive when the hand is nowhere near the object
//   hand_refine      HandFit + MetricObject + PairImages + HandInCamera  -> RefinedHand
//                    the contact zone's ICP, 3b (everything), 3c or refine_hand's push out
//   contact_closing  RefinedHand + MetricObject                          -> ClosedHand
//                    L_phy's contact term closes a small gap; Non-Interactive past contact_m
//   hand_agreement   ClosedHand + MetricObject + HandFit + PairImages + HandInCamera
//                                                                        -> HandAgreement
//                    the final hand against its keypoints and hand mask; Pose Estimation
//                    Failure past the bounds
//   object_world     all of the above + ObjectElevation -> Camera, ObjectMesh, ObjectPoints,
//                    ManoParams, HandVertices, Joints21, ContactZone (object-centric world,
//                    metres), ReconstructionQuality
//
// One settings struct for the stage (HandObjectSettings, `hand_object` in a settings file);
// each system records in Provenance the part it reads.
#pragma once

#include <memory>
#include <vector>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/physics/contact_closing.hpp"
#include "systems/recon/contact_zone_icp.hpp"
#include "systems/recon/hand_refinement.hpp"
#include "systems/recon/object_scale.hpp"

namespace freehoi {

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
  // each (push_out_in_image, ReconstructionQuality push_out_passes); still deeper after those,
  // refine_hand's push out after all (ReconstructionQuality push_out_without_image = 1). The extra
  // passes keep the image terms where refine_hand's push out would drop them
  // (docs/reconstruction.md, stage 3).
  double final_pass_max_depth_m = 0.002;
  int final_pass_extra = 2;
  double final_pass_growth = 10;
  // L_prior's weight (1 / rad^2, hand_refinement.hpp) in every pass after 3a (the first, with
  // the mask and keypoints only; 3b; 3c): the finger pose is held near 3a's fit, which holds
  // HaMeR's pose and the keypoints together. When 3c then leaves the hand deeper than
  // final_pass_max_depth_m, 3b and 3c run again without it (ReconstructionQuality
  // pose_prior_dropped = 1), before refine_hand's push out. freehoi's addition; measured with 3a's
  // start prior (hand_init.hpp) in docs/reconstruction.md, stage 3. Both priors only with
  // hand_depth: without it (the paper's stage 3, L_icp placing the hand) 3a keeps the weak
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

// Stage 3's systems, in the order above.
std::vector<System> make_hand_object_systems(std::shared_ptr<const HandModel> model,
                                             const HandObjectSettings& s = {});

}  // namespace freehoi
