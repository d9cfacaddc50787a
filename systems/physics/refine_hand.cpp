#include "systems/physics/refine_hand.hpp"

#include <stdexcept>

#include "components/object_points.hpp"
#include "systems/contact/contact_map.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {

RefineHandReport refine_hand(const HandModel& model, const HandPhysics& physics,
                             const ObjectMesh& object, const PointsXd& object_points,
                             ManoParams& params, const RefineHandSettings& s,
                             const ContactMaps* targets) {
  if (object.vertices.rows() == 0 || object.faces.rows() == 0)
    throw std::invalid_argument("refine_hand: empty object mesh");
  if (object_points.rows() == 0) throw std::invalid_argument("refine_hand: no object points");
  const MeshDistance surface(object.vertices.cast<double>(), object.faces);
  const InsideTest inside(object.vertices, object.faces);
  HoiScene scene;
  scene.object_surface = &surface;
  scene.object_inside = &inside;
  scene.object_points = object_points;
  scene.object_index = std::make_shared<const PointIndex>(object_points);
  if (targets) {
    if (targets->object.size() != static_cast<std::size_t>(object_points.rows()))
      throw std::invalid_argument("refine_hand: " + std::to_string(targets->object.size()) +
                                  " object contact targets for " +
                                  std::to_string(object_points.rows()) + " object points");
    if (targets->hand.size() != static_cast<std::size_t>(model.num_vertices()))
      throw std::invalid_argument("refine_hand: " + std::to_string(targets->hand.size()) +
                                  " hand contact targets for a hand of " +
                                  std::to_string(model.num_vertices()) + " vertices");
    scene.object_contact = targets->object;
    scene.hand_contact = targets->hand;
  }
  const HandPose start = pose_hand(model, params);
  if (!targets) {
    const ContactMapResult maps =
        compute_contact_maps(object_points, start.vertices.cast<double>());
    // The object side of the map is left out: at a penetrating start its points are where the
    // hand sank in, and pulling the nearest hand vertices to them holds the hand there.
    scene.object_contact.assign(maps.object.size(), 0);
    scene.hand_contact = maps.hand;
  }
  // Contact vertices that start inside are the penetration term's: attraction to the surface
  // would hold them at the depth where the two balance (Hasson et al.'s split: attraction for
  // the outside, repulsion for the inside).
  for (Eigen::Index v = 0; v < start.vertices.rows(); ++v)
    if (inside.inside(start.vertices.row(v).cast<double>().transpose()))
      scene.hand_contact[static_cast<std::size_t>(v)] = 0;
  HandParameterVector x = pack_hand_parameters(params), best = x;
  // Per-parameter step: shape fixed, rotations in radians, translation in metres.
  HandParameterVector step = HandParameterVector::Zero();
  step.segment<45>(10).setConstant(s.step_rad);
  if (s.move_global) {
    step.segment<3>(55).setConstant(s.step_rad);
    step.tail<3>().setConstant(s.step_m);
  }
  HandParameterVector m = HandParameterVector::Zero(), v = HandParameterVector::Zero();
  constexpr double kBeta1 = 0.9, kBeta2 = 0.999, kEps = 1e-12;
  RefineHandReport report;
  double best_loss = 0;
  for (int it = 0; it <= s.iterations; ++it) {
    const bool last = it == s.iterations;
    const RefinementLoss L = refinement_loss(model, physics, x, scene, s.weights, !last);
    if (it == 0) {
      report.initial_loss = best_loss = L.total;
      report.initial_penetration = report.final_penetration = L.penetration;
    }
    // With `never_deeper`, a pose counts only if it penetrates no more than the start did.
    const bool allowed = !s.never_deeper || L.penetration <= report.initial_penetration;
    if (L.total < best_loss && allowed) {
      best_loss = L.total;
      best = x;
      report.final_penetration = L.penetration;
    }
    if (s.stop_when_free && L.penetration == 0 && s.weights.penetration > 0) {  // nothing inside
      best = x;
      best_loss = L.total;
      report.final_penetration = 0;
      break;
    }
    if (last) break;
    m = kBeta1 * m + (1 - kBeta1) * L.gradient;
    v = kBeta2 * v + (1 - kBeta2) * L.gradient.cwiseProduct(L.gradient);
    const double t = it + 1;
    const double decay = 1.0 - 0.9 * it / std::max(1, s.iterations - 1);
    const HandParameterVector mhat = m / (1 - std::pow(kBeta1, t));
    const HandParameterVector vhat = v / (1 - std::pow(kBeta2, t));
    x -= decay * step.cwiseProduct(mhat.cwiseQuotient((vhat.array().sqrt() + kEps).matrix()));
    report.iterations = it + 1;
  }
  report.final_loss = best_loss;
  params = unpack_hand_parameters(best, static_cast<HandSide>(params.side));
  return report;
}

RefineHandReport refine_sample_hand(const HandModel& model, const HandPhysics& physics,
                                    const ObjectMesh& mesh, const ObjectPoints& pts,
                                    ManoParams& params, const RefineHandSettings& settings,
                                    const ContactMaps* targets) {
  if (pts.points.rows() == 0) throw ComponentError("ObjectPoints", "no points");
  if (mesh.faces.rows() == 0) throw ComponentError("ObjectMesh", "no faces");
  const PointsXd o = pts.points_m();
  try {
    return refine_hand(model, physics, seal_mesh(mesh), o, params, settings, targets);
  } catch (const std::invalid_argument& e) {
    if (targets) throw ComponentError("PredictedContacts", e.what());
    throw;
  }
}

System make_refine_hand_system(std::shared_ptr<const HandModel> model,
                               const RefineHandSettings& settings) {
  auto physics = std::make_shared<const HandPhysics>(make_hand_physics(*model));
  System s = make_system("refine_hand",
                         [model, physics, settings](const ObjectMesh& mesh, const ObjectPoints& pts,
                                                    ManoParams& params) {
                           refine_sample_hand(*model, *physics, mesh, pts, params, settings);
                         });
  s.settings = settings_to_json(settings);
  s.settings["model"] = model->name;
  return s;
}

}  // namespace freehoi
