// What the reconstruction stages hand each other (transient components: they live in the
// records of a reconstruct run and are never stored; the stored results are the product's
// components: ObjectMesh, ObjectPoints, Camera, ManoParams, HandVertices, Joints21, ContactZone,
// ReconstructionQuality).
//
// Frames: "canonical" is InstantMesh's object frame (instantmesh_frame.hpp, its own unknown
// scale); "camera" is the interaction frame's camera (OpenCV convention, metres for the hand).
#pragma once

#include <opencv2/core.hpp>

#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "engine/field.hpp"
#include "systems/physics/contact_closing.hpp"
#include "systems/recon/alignment_starts.hpp"
#include "systems/recon/camera_alignment.hpp"
#include "systems/recon/contact_zone_icp.hpp"
#include "systems/recon/elevation_search.hpp"
#include "systems/recon/focal_from_depth.hpp"
#include "systems/recon/hand_depth.hpp"
#include "systems/recon/hand_image_agreement.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/recon/hand_refinement.hpp"
#include "systems/recon/object_scale.hpp"

namespace freehoi {

// Stage 1's object: the mesh and surface samples in the canonical frame.
struct CanonicalObject {
  ObjectMesh mesh;          // canonical units, vertex colours when the source had them
  PointsXd points;          // (N, 3) canonical surface samples
  Colours3d point_colours;  // (N, 3) RGB 0..1 (grey without colours)
  std::string source;       // "instantmesh:PATH", "library:KEY", ...
};

// The O2HOI pair's images, decoded once: I_ref, I_hoi and their masks (CV_8UC3 / CV_8U).
struct PairImages {
  cv::Mat ref, hoi, ref_mask, hoi_object_mask, hoi_hand_mask, inpaint_mask;
  cv::Mat depth;  // CV_32F of I_hoi, the adapter's units; empty without a depth adapter
};

struct ObjectElevation {
  ElevationResult result;
};

// Stage 1's hand, in the camera frame.
struct HandInCamera {
  HandObservation observation;
  bool keypoints_independent = false;  // its keypoints are not the initializer's own (OpenPose's)
  // The HaMeR file's focal was HaMeR's crop convention, replaced (HandInitSettings).
  bool hamer_convention_replaced = false;
  // Then, with metric depth, the focal measured from the hand (HandInitSettings).
  FocalFromDepth focal_estimate;
  PinholeCamera camera;  // intrinsics (the observation's focal), identity pose
};

// Stage 2's object in the camera frame (canonical units).
struct ObjectInCamera {
  AlignmentStartsResult starts;  // the chosen alignment (best), and what the other starts found
  const ObjectPose& pose() const { return starts.best.pose; }
  double soft_iou() const { return starts.best.soft_iou; }
};

// Stage 3's steps (hand_object_systems.hpp). Frames: the camera frame, metres.

// 3a: the hand fitted to the keypoints and refined against the hand mask.
struct HandFit {
  ManoParams hand;           // after 3a's refinement
  ManoParams keypoint_fit;   // 3a's keypoint fit: L_prior's finger pose in the later passes
  PinholeCamera camera;      // the interaction frame's intrinsics at the alignment's focal
  double mask_iou_init = 0;  // the hand mask IoU before 3a's refinement
};

// The object at its metric scale, in the camera frame.
struct MetricObject {
  ObjectScaleResult scale;  // lambda: metres per canonical unit
  ObjectMesh sealed;        // boundary loops capped: for inside tests
  ObjectMesh seen;          // as the mesh is: the surface a camera sees
  cv::Mat depth;            // CV_32F, seen's rendered depth (metres, 0 = none)
  PointsXd points;          // (N, 3) the canonical surface samples, scaled and placed
  PointsXd contact_zone;    // (Z, 3) where the hand's pixels meet the object's surface
};

// 3b and 3c: the hand refined with the object, pushed out of it.
struct RefinedHand {
  ManoParams hand;
  double mask_iou = 0;         // the hand mask IoU after 3b
  ContactZoneIcpResult icp;    // the contact zone's ICP before 3b (not applied: none)
  HandDepthShift depth_shift;  // with metric depth: the hand moved to the map's depth
  PushOutReport push;          // 3c's passes
  bool prior_dropped = false;  // 3b and 3c ran again without L_prior
  bool pushed_blind = false;   // refine_hand's push out, without the image terms
};

// The final hand: a small gap to the object closed by L_phy's contact term.
struct ClosedHand {
  ManoParams hand;
  ContactClosingResult closing;
};

// The final hand against the image it was fitted to.
struct HandAgreement {
  HandImageAgreement keypoints;
  double visible_mask_iou = 0;
};

}  // namespace freehoi
