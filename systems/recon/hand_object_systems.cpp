#include "systems/recon/hand_object_systems.hpp"

#include <opencv2/imgproc.hpp>
#include <string>

#include "components/camera.hpp"
#include "components/contact_zone.hpp"
#include "components/failure_categories.hpp"
#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"
#include "components/mano_params.hpp"
#include "components/object_points.hpp"
#include "components/reconstruction_quality.hpp"
#include "engine/settings.hpp"
#include "systems/hand/hand_transform.hpp"
#include "systems/mesh/point_normals.hpp"
#include "systems/mesh/sample_points.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/physics/refine_hand.hpp"
#include "systems/recon/hand_depth.hpp"
#include "systems/recon/hand_image_agreement.hpp"
#include "systems/recon/hand_init.hpp"
#include "systems/recon/recon_state.hpp"
#include "systems/render/rasterizer.hpp"

namespace freehoi {

namespace {

// The hand's distance comes from the depth map (3b without L_icp, then hand_depth and 3c)
// only with a metric map and hand_depth on.
bool uses_hand_depth(const HandObjectSettings& set, const PairImages& pair) {
  return set.depth_metric && !pair.depth.empty() && set.hand_depth;
}

// The pose priors (hand_object_systems.hpp, pose_prior_weight) only where the depth map places
// the hand: on the paper's stage 3 they were measured worse.
double pose_prior_weight(const HandObjectSettings& set, const PairImages& pair) {
  return uses_hand_depth(set, pair) ? set.pose_prior_weight : 0;
}

// A system of the stage, named, with what it records in Provenance: the hand model and the
// keys of the stage's settings it reads.
System stage_system(const char* name, const HandModel& model, const HandObjectSettings& set,
                    std::initializer_list<const char*> keys) {
  const nlohmann::json all = settings_to_json(set);
  System s;
  s.name = name;
  for (const char* k : keys) s.settings[k] = all.at(k);
  s.settings["model"] = model.name;
  return s;
}

// The refinement's inputs every pass has: the hand's model, the camera, the hand mask, the
// keypoints, and the object's visible mask where the hand may be hidden.
HandRefinementInputs image_inputs(const HandModel& model, const HandPhysics& physics,
                                  const HandFit& fit, const PairImages& pair,
                                  const HandInCamera& hic) {
  HandRefinementInputs in;
  in.model = &model;
  in.physics = &physics;
  in.camera = fit.camera;
  in.hand_mask = &pair.hoi_hand_mask;
  in.keypoints = &hic.observation;
  in.unknown = &pair.hoi_object_mask;  // the object may hide the hand there
  return in;
}

System make_hand_fit_system(std::shared_ptr<const HandModel> model,
                            std::shared_ptr<const HandPhysics> physics,
                            const HandObjectSettings& set) {
  System s = stage_system("hand_fit", *model, set,
                          {"refinement", "depth_metric", "hand_depth", "pose_prior_weight"});
  s.reads = {&component_info<HandInCamera>(), &component_info<ObjectInCamera>(),
             &component_info<PairImages>()};
  s.writes = {&component_info<HandFit>()};
  s.run = [model, physics, set](ComponentAccess& e) {
    const auto& hic = *e.find<HandInCamera>();
    const auto& pair = *e.find<PairImages>();
    HandFit& out = e.emplace<HandFit>();
    out.camera = hic.camera;
    out.camera.fx = out.camera.fy = e.find<ObjectInCamera>()->pose().focal_px;
    KeypointFitOptions fit_options;
    if (!uses_hand_depth(set, pair)) fit_options.start_pose_prior = fit_options.flat_pose_prior;
    // 3a: the hand fitted to independent 2D keypoints (OpenPose's), from its initialization
    // and near its pose; the mask then joins in the refinement.
    out.hand = hic.observation.hand;
    if (hic.keypoints_independent) {
      HandObservation fit = hic.observation;
      fit_hand_to_keypoints(*model, out.camera, fit, false, fit_options);
      out.hand = fit.hand;
    }
    out.keypoint_fit = out.hand;  // L_prior's pose: 3a's fit (HaMeR's and the keypoints')
    HandRefinementInputs in = image_inputs(*model, *physics, out, pair, hic);
    in.pose_prior = &out.keypoint_fit;
    HandRefinementSettings first = set.refinement;
    first.pose_prior_weight = pose_prior_weight(set, pair);
    first.physics.penetration = 0;
    first.icp_weight = 0;
    out.mask_iou_init = refine_hand_in_image(in, out.hand, first).initial_mask_iou;
  };
  return s;
}

System make_metric_object_system(std::shared_ptr<const HandModel> model,
                                 const HandObjectSettings& set) {
  System s =
      stage_system("metric_object", *model, set, {"scale", "depth_metric", "zone_dilate_px"});
  s.reads = {&component_info<CanonicalObject>(), &component_info<ObjectInCamera>(),
             &component_info<PairImages>(), &component_info<HandFit>()};
  s.writes = {&component_info<MetricObject>()};
  s.run = [model, set](ComponentAccess& e) {
    const auto& obj = *e.find<CanonicalObject>();
    const ObjectPose& pose = e.find<ObjectInCamera>()->pose();
    const auto& pair = *e.find<PairImages>();
    const HandFit& fit = *e.find<HandFit>();
    MetricObject& out = e.emplace<MetricObject>();
    // The object's scale: just behind the hand where the hand covers it; with metric depth,
    // from the object's own depth instead. Depths come from the mesh as it is, the surface a
    // camera sees; the sealed mesh (its boundary loops capped) is for inside tests only: a cap
    // over an open side would stand in front of the surface seen through it (the bundled
    // cat's open base put its objects 6 % too far).
    if (set.depth_metric && !pair.depth.empty())
      out.scale = object_scale_from_depth(obj.mesh, pose, fit.camera, pair.depth,
                                          pair.hoi_hand_mask, pair.inpaint_mask);
    if (out.scale.lambda <= 0) try {
        const HandPose posed = pose_hand(*model, fit.hand);
        out.scale = object_scale(obj.mesh, pose, ObjectMesh{posed.vertices, model->faces, {}},
                                 fit.camera, pair.hoi_hand_mask, pair.inpaint_mask, set.scale);
      } catch (const std::exception& ex) {
        throw ComponentError("ManoParams", std::string("no contact with the object: ") + ex.what(),
                             {}, kNonInteractive);
      }
    const double lambda = out.scale.lambda;
    auto to_camera = [&](const ObjectMesh& m) {
      ObjectMesh c = m;
      c.vertices = ((m.vertices.cast<double>() * pose.R.transpose()).rowwise() + pose.t.transpose())
                       .cast<float>() *
                   static_cast<float>(lambda);
      return c;
    };
    out.sealed = to_camera(seal_mesh(obj.mesh));
    out.seen = to_camera(obj.mesh);
    RenderMesh rm;
    rm.vertices = &out.seen.vertices;
    rm.faces = &out.seen.faces;
    out.depth = render(fit.camera, {rm}).depth;
    out.points = ((obj.points * pose.R.transpose()).rowwise() + pose.t.transpose()) * lambda;
    // The zone's pixels: the hand mask grown by zone_dilate_px, so that a hand touching the
    // object from the side (its silhouette beside the object's, not over it) has a zone too.
    cv::Mat zone_hand = pair.hoi_hand_mask;
    if (set.zone_dilate_px > 0)
      cv::dilate(
          pair.hoi_hand_mask, zone_hand,
          cv::getStructuringElement(
              cv::MORPH_ELLIPSE, cv::Size(2 * set.zone_dilate_px + 1, 2 * set.zone_dilate_px + 1)));
    out.contact_zone = contact_zone(fit.camera, zone_hand, pair.inpaint_mask, out.depth, 2);
  };
  return s;
}

System make_hand_refine_system(std::shared_ptr<const HandModel> model,
                               std::shared_ptr<const HandPhysics> physics,
                               const HandObjectSettings& set) {
  System s = stage_system("hand_refine", *model, set,
                          {"refinement", "depth_metric", "hand_depth", "final_pass",
                           "final_pass_max_depth_m", "final_pass_extra", "final_pass_growth",
                           "pose_prior_weight", "drop_pose_prior_when_deep", "icp_init", "icp"});
  s.reads = {&component_info<HandFit>(), &component_info<MetricObject>(),
             &component_info<PairImages>(), &component_info<HandInCamera>()};
  s.writes = {&component_info<RefinedHand>()};
  s.run = [model, physics, set](ComponentAccess& e) {
    const HandFit& fit = *e.find<HandFit>();
    const MetricObject& obj = *e.find<MetricObject>();
    const auto& pair = *e.find<PairImages>();
    const auto& hic = *e.find<HandInCamera>();
    const bool use_hand_depth = uses_hand_depth(set, pair);
    const double prior = pose_prior_weight(set, pair);
    RefinedHand& out = e.emplace<RefinedHand>();
    HandRefinementInputs in = image_inputs(*model, *physics, fit, pair, hic);
    in.pose_prior = &fit.keypoint_fit;
    in.object_depth = &obj.depth;
    in.object = &obj.sealed;
    in.object_points = obj.points;
    in.contact_zone = obj.contact_zone;
    // The contact zone's ICP initialisation: the hand moved along its ray to meet the zone.
    // Not with the hand's depth from the map, which places it after 3b (measured without the
    // ICP: MPVPE 8.2 against 8.8 mm, PD 0 against 0.07 cm on the 24 clips of the bench).
    ManoParams before_3b = fit.hand;
    if (set.icp_init && !use_hand_depth) {
      out.icp = icp_contact_zone(pose_hand(*model, before_3b).vertices.cast<double>(),
                                 obj.contact_zone, set.icp);
      if (out.icp.applied)
        for (int k = 0; k < 3; ++k)
          before_3b.transl[k] -= static_cast<float>(out.icp.shift_m * out.icp.ray[k]);
    }
    // 3b: everything (with metric depth, no L_icp: the depth places the hand instead); then
    // the hand pushed out of whatever it still penetrates: with metric depth by 3c, the last
    // L_align pass with L_depth^H, else by refine_hand, as in the demo. With L_prior at
    // prior_weight; returns false when 3c left the hand deeper than final_pass_max_depth_m.
    auto refine_and_push_out = [&](double prior_weight) {
      out.hand = before_3b;
      HandRefinementSettings full = set.refinement;
      full.pose_prior_weight = prior_weight;
      if (use_hand_depth) full.icp_weight = 0;
      out.mask_iou = refine_hand_in_image(in, out.hand, full).final_mask_iou;
      out.depth_shift = {};
      out.push = {};
      if (!use_hand_depth) return true;
      out.depth_shift = hand_depth_shift(fit.camera, pose_hand(*model, out.hand).vertices,
                                         model->faces, pair.hoi_hand_mask, pair.depth);
      if (out.depth_shift.applied)
        for (int k = 0; k < 3; ++k)
          out.hand.transl[k] += static_cast<float>(out.depth_shift.move_m[k]);
      in.depth = &pair.depth;  // 3c
      HandRefinementSettings last = set.final_pass;
      last.pose_prior_weight = prior_weight;
      out.push = push_out_in_image(in, out.hand, last, set.final_pass_extra, set.final_pass_growth,
                                   set.final_pass_max_depth_m);
      in.depth = nullptr;
      return out.push.depth_m <= set.final_pass_max_depth_m;
    };
    bool pushed_out = refine_and_push_out(prior);
    // The prior can hold a finger inside the object: 3b and 3c again without it.
    out.prior_dropped = use_hand_depth && !pushed_out && prior > 0 && set.drop_pose_prior_when_deep;
    if (out.prior_dropped) pushed_out = refine_and_push_out(0);
    // Still deep inside (or no metric depth): the image-blind push out.
    out.pushed_blind = !use_hand_depth || !pushed_out;
    if (out.pushed_blind) refine_hand(*model, *physics, obj.sealed, obj.points, out.hand);
  };
  return s;
}

System make_contact_closing_system(std::shared_ptr<const HandModel> model,
                                   std::shared_ptr<const HandPhysics> physics,
                                   const HandObjectSettings& set) {
  System s = stage_system("contact_closing", *model, set, {"closing", "contact_m"});
  s.reads = {&component_info<RefinedHand>(), &component_info<MetricObject>()};
  s.writes = {&component_info<ClosedHand>()};
  s.run = [model, physics, set](ComponentAccess& e) {
    const MetricObject& obj = *e.find<MetricObject>();
    ClosedHand& out = e.emplace<ClosedHand>();
    out.hand = e.find<RefinedHand>()->hand;
    // L_phy's contact term: a hand that stops a few mm short of the object is pulled onto it.
    out.closing = close_contact(*model, *physics, obj.sealed, obj.points, out.hand, set.closing);
    const double nearest = out.closing.gap_after_m;  // the final hand's gap, closed or not
    if (nearest > set.contact_m)
      throw ComponentError("ManoParams",
                           "the refined hand does not touch the object (" +
                               std::to_string(nearest * 1e3) + " mm away)",
                           {{"nearest_mm", nearest * 1e3}}, kNonInteractive);
  };
  return s;
}

System make_hand_agreement_system(std::shared_ptr<const HandModel> model,
                                  const HandObjectSettings& set) {
  System s =
      stage_system("hand_agreement", *model, set,
                   {"keypoint_min_confidence", "max_keypoint_relative", "min_visible_hand_iou"});
  s.reads = {&component_info<ClosedHand>(), &component_info<MetricObject>(),
             &component_info<HandFit>(), &component_info<PairImages>(),
             &component_info<HandInCamera>()};
  s.writes = {&component_info<HandAgreement>()};
  s.run = [model, set](ComponentAccess& e) {
    const HandFit& fit = *e.find<HandFit>();
    const auto& hic = *e.find<HandInCamera>();
    const HandPose final_pose = pose_hand(*model, e.find<ClosedHand>()->hand);
    HandAgreement& out = e.emplace<HandAgreement>();
    out.keypoints = keypoint_agreement(final_pose.joints, fit.camera, hic.observation.keypoints,
                                       hic.observation.confidence, set.keypoint_min_confidence);
    out.visible_mask_iou = visible_hand_mask_iou(ObjectMesh{final_pose.vertices, model->faces, {}},
                                                 e.find<MetricObject>()->seen, fit.camera,
                                                 e.find<PairImages>()->hoi_hand_mask);
    const HandImageAgreement& a = out.keypoints;
    if (a.keypoint_relative > set.max_keypoint_relative)
      throw ComponentError("ManoParams",
                           "the refined hand's joints are " + std::to_string(a.keypoint_median_px) +
                               " px (median) from the keypoints, " +
                               std::to_string(a.keypoint_relative) + " of the hand's size",
                           {{"keypoint_median_px", a.keypoint_median_px},
                            {"keypoint_relative", a.keypoint_relative},
                            {"threshold", set.max_keypoint_relative}},
                           kPoseFailure);
    if (out.visible_mask_iou < set.min_visible_hand_iou)
      throw ComponentError(
          "ManoParams",
          "the refined hand's visible pixels do not fit the hand mask (IoU " +
              std::to_string(out.visible_mask_iou) + ")",
          {{"visible_mask_iou", out.visible_mask_iou}, {"threshold", set.min_visible_hand_iou}},
          kPoseFailure);
  };
  return s;
}

ReconstructionQuality quality_of(const ObjectElevation& elevation, const ObjectInCamera& placed,
                                 const HandInCamera& hic, const HandFit& fit,
                                 const MetricObject& obj, const RefinedHand& refined,
                                 const ClosedHand& closed, const HandAgreement& agreement) {
  ReconstructionQuality q;
  const ElevationResult& elev = elevation.result;
  q.elevation_deg = elev.elevation_deg;
  q.object_silhouette_iou = elev.silhouette_iou;
  q.object_colour_agreement = elev.colour_agreement;
  q.object_colour_correlation = elev.colour_correlation;
  q.camera_soft_iou = placed.soft_iou();
  q.camera_first_start_soft_iou = placed.starts.first_iou;
  q.camera_best_start = placed.starts.best_start;
  q.camera_runner_up_soft_iou = placed.starts.runner_up_iou;
  q.camera_runner_up_deg = placed.starts.runner_up_deg;
  q.camera_full_runs = placed.starts.full_runs;
  q.focal_px = placed.pose().focal_px;
  q.hamer_focal_convention_replaced = hic.hamer_convention_replaced;
  q.focal_from_hand_depth = hic.focal_estimate.applied;
  q.focal_from_hand_depth_px = hic.focal_estimate.focal_px;
  q.metres_per_canonical_unit = obj.scale.lambda;
  q.scale_from_covered_pixels = obj.scale.covered;
  q.hand_mask_iou_init = fit.mask_iou_init;
  q.hand_mask_iou = refined.mask_iou;
  q.hand_object_gap_m = closed.closing.gap_after_m;
  q.hand_keypoint_median_px = agreement.keypoints.keypoint_median_px;
  q.hand_keypoint_relative = agreement.keypoints.keypoint_relative;
  q.hand_visible_mask_iou = agreement.visible_mask_iou;
  const ContactZoneIcpResult& icp = refined.icp;
  q.contact_zone_points = icp.zone_points;
  q.contact_zone_icp_applied = icp.applied;
  q.contact_zone_icp_shift_m = icp.applied ? icp.shift_m : 0.0;
  q.contact_zone_rms_before_m = icp.rms_before_m;
  q.contact_zone_rms_after_m = icp.rms_after_m;
  q.hand_depth_applied = refined.depth_shift.applied;
  q.hand_depth_shift_m = refined.depth_shift.shift_m;
  q.hand_depth_pixels = refined.depth_shift.pixels;
  q.push_out_without_image = refined.pushed_blind;
  q.push_out_passes = refined.push.passes;
  q.pose_prior_dropped = refined.prior_dropped;
  q.contact_closing_applied = closed.closing.applied;
  q.contact_closing_gap_before_m = closed.closing.gap_before_m;
  q.contact_closing_attracted = closed.closing.attracted;
  return q;
}

System make_object_world_system(std::shared_ptr<const HandModel> model,
                                const HandObjectSettings& set) {
  System s = stage_system("object_world", *model, set, {"object_points"});
  s.reads = {&component_info<CanonicalObject>(), &component_info<ObjectInCamera>(),
             &component_info<PairImages>(),      &component_info<HandInCamera>(),
             &component_info<ObjectElevation>(), &component_info<HandFit>(),
             &component_info<MetricObject>(),    &component_info<RefinedHand>(),
             &component_info<ClosedHand>(),      &component_info<HandAgreement>()};
  s.writes = {&component_info<Camera>(),       &component_info<ObjectMesh>(),
              &component_info<ObjectPoints>(), &component_info<ManoParams>(),
              &component_info<HandVertices>(), &component_info<Joints21>(),
              &component_info<ContactZone>(),  &component_info<ReconstructionQuality>()};
  s.run = [model, set](ComponentAccess& e) {
    const ObjectPose& pose = e.find<ObjectInCamera>()->pose();
    const auto& pair = *e.find<PairImages>();
    const HandFit& fit = *e.find<HandFit>();
    const MetricObject& obj = *e.find<MetricObject>();
    const double lambda = obj.scale.lambda;
    const PinholeCamera& cam = fit.camera;
    // Object-centric world: w = lambda c; the camera x = R w + lambda t.
    Camera& camera = e.emplace<Camera>();
    camera.K << static_cast<float>(cam.fx), 0, static_cast<float>(cam.cx), 0,
        static_cast<float>(cam.fy), static_cast<float>(cam.cy), 0, 0, 1;
    camera.R = pose.R.cast<float>();
    camera.t = (lambda * pose.t).cast<float>();
    camera.image_size = {pair.hoi.cols, pair.hoi.rows};
    ObjectMesh& mesh = e.emplace<ObjectMesh>();
    mesh = e.find<CanonicalObject>()->mesh;
    mesh.vertices *= static_cast<float>(lambda);
    e.emplace<ObjectPoints>() = sample_surface_points(mesh, set.object_points, e.id());
    ManoParams& world = e.emplace<ManoParams>();
    world = transform_hand(*model, e.find<ClosedHand>()->hand, pose.R.transpose(),
                           -pose.R.transpose() * (lambda * pose.t));
    const HandPose wp = pose_hand(*model, world);
    e.emplace<HandVertices>() = HandVertices{wp.vertices, model->name};
    e.emplace<Joints21>() = Joints21{wp.joints};
    // The contact zone in the world frame (w = R^T (x - lambda t)), its normals from the points.
    const RefinedHand& refined = *e.find<RefinedHand>();
    ContactZone& zone = e.emplace<ContactZone>();
    const PointsXd zone_normals = estimate_normals(obj.contact_zone, Eigen::Vector3d::Zero());
    zone.points_m =
        ((obj.contact_zone.rowwise() - (lambda * pose.t).transpose()) * pose.R).cast<float>();
    zone.normals = (zone_normals * pose.R).cast<float>();
    zone.icp_shift_m = refined.icp.applied ? static_cast<float>(-refined.icp.shift_m) : 0.f;
    e.emplace<ReconstructionQuality>() =
        quality_of(*e.find<ObjectElevation>(), *e.find<ObjectInCamera>(), *e.find<HandInCamera>(),
                   fit, obj, refined, *e.find<ClosedHand>(), *e.find<HandAgreement>());
  };
  return s;
}

}  // namespace

std::vector<System> make_hand_object_systems(std::shared_ptr<const HandModel> model,
                                             const HandObjectSettings& set) {
  auto physics = std::make_shared<const HandPhysics>(make_hand_physics(*model));
  return {make_hand_fit_system(model, physics, set),
          make_metric_object_system(model, set),
          make_hand_refine_system(model, physics, set),
          make_contact_closing_system(model, physics, set),
          make_hand_agreement_system(model, set),
          make_object_world_system(model, set)};
}

}  // namespace freehoi
