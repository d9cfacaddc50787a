#include "systems/physics/refinement_loss.hpp"

#include <stdexcept>

namespace freehoi {

RefinementLoss refinement_loss(const HandModel& model, const HandPhysics& physics,
                               const HandParameterVector& x, const HoiScene& scene,
                               const PhysicsWeights& w, bool with_gradient) {
  if (!scene.object_surface)
    throw std::invalid_argument("refinement loss: the scene has no object surface");
  const Eigen::Index nv = model.num_vertices();
  PointsXd V(nv, 3);
  Keypoints21d K;
  pose_hand_d(model, x.data(), x.data() + 10, x.data() + 55, x.data() + 58, V.data(), K.data());
  std::array<double, 45> pose;
  for (int i = 0; i < 45; ++i) pose[static_cast<std::size_t>(i)] = x[10 + i];

  const LossTerm none{0, PointsXd::Zero(nv, 3)};
  const LossTerm pen = w.penetration ? penetration_loss(V, physics, *scene.object_surface,
                                                        scene.object_points, scene.object_inside)
                                     : none;
  const LossTerm con = w.contact ? contact_loss(V, scene.hand_contact, *scene.object_surface,
                                                scene.object_points, scene.object_contact)
                                 : none;
  const LossTerm cyc =
      w.cycle ? cycle_loss(V, scene.hand_contact, scene.object_points, scene.object_contact,
                           w.cycle_tau_m2, scene.object_index.get())
              : none;
  const LossTerm self = w.self ? self_penetration_loss(physics.self, V, K) : none;
  const LossTerm anat = w.anatomy ? anatomy_loss(physics.anatomy, pose) : none;
  RefinementLoss r;
  r.penetration = pen.value, r.contact = con.value, r.cycle = cyc.value, r.self = self.value,
  r.anatomy = anat.value;
  r.total = w.penetration * pen.value + w.contact * con.value + w.self * self.value +
            w.anatomy * anat.value + w.cycle * cyc.value;
  if (!with_gradient) return r;
  Eigen::VectorXd g_out(3 * nv + 63);
  const PointsXd gv = w.penetration * pen.grad_vertices + w.contact * con.grad_vertices +
                      w.cycle * cyc.grad_vertices + w.self * self.grad_vertices;
  const Keypoints21d gk = w.self * self.grad_keypoints;
  g_out.head(3 * nv) = Eigen::Map<const Eigen::VectorXd>(gv.data(), 3 * nv);
  g_out.tail(63) = Eigen::Map<const Eigen::VectorXd>(gk.data(), 63);
  r.gradient = hand_vjp(model, x, g_out);
  r.gradient.segment<45>(10) += w.anatomy * anat.grad_pose;
  return r;
}

}  // namespace freehoi
