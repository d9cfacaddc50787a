// What the reconstruction stages hand each other (transient components: they live in the
// records of a reconstruct run and are never stored; the stored results are the product's
// components: ObjectMesh, ObjectPoints, Camera, ManoParams, HandVertices, Joints21, Quality).
//
// Frames: "canonical" is InstantMesh's object frame (instantmesh_frame.hpp, its own unknown
// scale); "camera" is the interaction frame's camera (OpenCV convention, metres for the hand).
#pragma once

#include <opencv2/core.hpp>

#include "components/object_mesh.hpp"
#include "engine/field.hpp"
#include "systems/recon/alignment_starts.hpp"
#include "systems/recon/camera_alignment.hpp"
#include "systems/recon/elevation_search.hpp"
#include "systems/recon/focal_from_depth.hpp"
#include "systems/recon/hand_init.hpp"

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

}  // namespace freehoi
