// Stage 3 (paper §3.2, Eq. hand_refine): the hand refined against the image and the aligned
// object, in the interaction frame's camera (metres):
//
//   L_align = w_mask L_mask^H + w_j2d L_j2d + w_icp L_icp + L_phy [+ w_depth L_depth^H]
//             [+ w_prior L_prior]
//
//   L_mask^H  the hand mask's coverage by the hand's splatted surface (soft_coverage_loss),
//             the object occluding the hand: a point behind the object's visible surface at its
//             pixel (object_depth) is left out. Coverage, not IoU: the hand may be hidden by
//             things the renderer does not know (a table, the arm's sleeve), so hand outside the
//             mask is not punished; the keypoints keep it from growing
//   L_j2d     mean over keypoints of confidence * |projected - observed|^2 / scale^2, scale =
//             the keypoints' box diagonal (a unitless, resolution-free error)
//   L_icp     the contact zone: rays from the camera through the pixels where the hand covers
//             M_inpaint hit the object at the zone's points; mean over them of the squared
//             distance (m^2) to the nearest hand vertex
//   L_phy     the physical losses at the refiner's weights (refinement_loss.hpp): penetration
//             (object inside test by ray parity), self-penetration, anatomy
//   L_prior   optional: mean over the 15 joints of |theta_j - theta_j^0|^2 (rad^2), theta the
//             axis-angle finger pose and theta^0 a given one (the hand-object system gives 3a's
//             fit of HaMeR's pose to the keypoints). freehoi's addition: that pose is a
//             measurement too (synth-clips' noise is 10 deg a joint). Without it the weakly
//             seen joints drift: Adam's steps are normalised, so a joint that no term holds
//             moves its full step on any small gradient
//   L_depth^H optional, with a metric depth map D (metres): mean over the hand's visible
//             vertices v that project into the hand mask of (v_z - D(pixel of v))^2 (m^2).
//             Visible: within depth_visible_m of the hand's own depth render at that pixel,
//             not behind the object, and not on the rim (|cos| of the vertex normal to its ray
//             at least depth_min_facing: at a grazing angle the map's pixel centre sees the
//             surface in front of the vertex). Pixels where |v_z - D| > depth_outlier_m (the
//             map sees something else: an occluder, the background at the mask's edge) are
//             left out. D is held fixed per pixel (the gradient is along the camera's z only).
//             freehoi's addition (the paper's L_align has no depth term): it holds the hand's
//             visible surface where the map sees it, so that L_pen moves the fingers rather than
//             the whole hand back along the rays. On the true pose of the test's scene it is
//             0.5 mm rms; counting vertices the splat left uncovered as visible made it 6 mm
//             and pulled the hand 3 mm towards the camera
// Adam on the hand pose, global rotation and translation (shape fixed), the gradient chained to
// the 61 parameters through the hand Jacobian, as refine_hand.hpp does.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "systems/physics/refinement_loss.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/render/camera.hpp"

namespace freehoi {

struct HandRefinementSettings {
  int iterations = 80;
  double mask_weight = 0.05;
  double j2d_weight = 1.0;
  double icp_weight = 1e3;
  PhysicsWeights physics = [] {
    PhysicsWeights w;
    w.cycle = 0;
    w.contact = 0;
    return w;
  }();
  double step_rad = 0.01;
  double step_m = 1e-3;
  double depth_weight = 0;         // L_depth^H's weight (1 / m^2); needs inputs.depth
  double depth_visible_m = 0.003;  // metres: a vertex this far behind the hand's front is hidden
  double depth_outlier_m = 0.02;   // metres: |v_z - D| beyond this is left out
  double depth_min_facing = 0.5;   // |cos| of the normal to the ray below this: rim, left out
  double pose_prior_weight = 0;    // L_prior's weight (1 / rad^2); needs inputs.pose_prior

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("iterations", s.iterations, "Adam steps");
    v("mask_weight", s.mask_weight, "L_mask^H's weight");
    v("j2d_weight", s.j2d_weight, "L_j2d's weight (1/px^2)");
    v("icp_weight", s.icp_weight, "L_icp's weight (1/m^2)");
    v("physics", s.physics, "");
    v("step_rad", s.step_rad, "rad: Adam step of the rotations");
    v("step_m", s.step_m, "m: Adam step of the translation");
    v("depth_weight", s.depth_weight, "L_depth^H's weight (1 / m^2); needs inputs.depth");
    v("depth_visible_m", s.depth_visible_m,
      "metres: a vertex this far behind the hand's front is hidden");
    v("depth_outlier_m", s.depth_outlier_m, "metres: |v_z - D| beyond this is left out");
    v("depth_min_facing", s.depth_min_facing,
      "|cos| of the normal to the ray below this: rim, left out");
    v("pose_prior_weight", s.pose_prior_weight,
      "L_prior's weight (1 / rad^2); needs inputs.pose_prior");
  }
};

struct HandRefinementInputs {
  const HandModel* model = nullptr;
  const HandPhysics* physics = nullptr;
  PinholeCamera camera;                // intrinsics; the camera frame is the world here
  const cv::Mat* hand_mask = nullptr;  // CV_8U, the frame's size
  const cv::Mat* object_depth =
      nullptr;  // CV_32F camera z of the object's visible surface, 0 = none
  // Without object_depth: pixels where the hand may be hidden (the object's visible mask);
  // left out of L_mask^H.
  const cv::Mat* unknown = nullptr;
  const HandObservation* keypoints = nullptr;  // optional 2D evidence
  const cv::Mat* depth =
      nullptr;  // optional CV_32F metric depth, the frame's size; metres, 0 = none
  const ObjectMesh* object = nullptr;  // closed mesh in the camera frame, metres (optional)
  PointsXd object_points;              // (N, 3) camera frame, metres (penetration both ways)
  PointsXd contact_zone;               // (Z, 3) camera frame, metres (optional)
  // Optional: the hand whose finger pose L_prior holds the refinement near (the hand-object
  // system passes 3a's fit); only its hand_pose is read. Must outlive the call.
  const ManoParams* pose_prior = nullptr;
};

struct HandRefinementReport {
  double initial_loss = 0;
  double final_loss = 0;
  double initial_mask_iou = 0;
  double final_mask_iou = 0;
  double final_penetration = 0;  // L_pen, m^2
  int iterations = 0;
};

// Updates `hand` in place; throws std::invalid_argument for missing model, physics or mask.
HandRefinementReport refine_hand_in_image(const HandRefinementInputs& in, ManoParams& hand,
                                          const HandRefinementSettings& settings = {});

// 3c's push out (hand_object_systems.hpp): refine_hand_in_image with `settings`, then, while the
// hand's deepest vertex lies more than max_depth_m (metres) inside in.object (the mesh's
// inside test), up to `extra_passes` more passes, each with L_pen `growth` times heavier than
// the one before. in.object is required (std::invalid_argument without it).
struct PushOutReport {
  int passes = 0;      // refine_hand_in_image runs, 1 + the extra ones used
  double depth_m = 0;  // the hand's deepest vertex inside the object at the end, metres
};
PushOutReport push_out_in_image(const HandRefinementInputs& in, ManoParams& hand,
                                const HandRefinementSettings& settings, int extra_passes,
                                double growth, double max_depth_m);

// The contact zone: for every pixel of hand_mask & inpaint_mask, the first hit of its ray with
// the object (camera frame, metres), from the object's depth render. Points every `stride`
// pixels.
PointsXd contact_zone(const PinholeCamera& camera, const cv::Mat& hand_mask,
                      const cv::Mat& inpaint_mask, const cv::Mat& object_depth_amodal,
                      int stride = 1);

}  // namespace freehoi
