// The refinement objective on the hand parameters (paper §3.3):
//   L_phy     = l_pene L_pen + l_contact L_contact + l_self L_self + l_anatomy L_anatomy
//   L_refiner = L_phy + l_cyc L_cyc
// with the refiner's weights of the paper's loss-weight table (l_pene 100, l_contact 100,
// l_cyc 10, l_self 10000, l_anatomy 0.1). L_global (0.1) needs the ground-truth pose and
// belongs to training, not here. The gradient with respect to the 61 hand parameters chains
// each term's vertex/keypoint gradient through the hand model's Jacobian. A term whose weight
// is 0 is not computed (its value is reported as 0).
#pragma once

#include <memory>
#include <vector>

#include "systems/hand/hand_jacobian.hpp"
#include "systems/physics/losses.hpp"

namespace freehoi {

struct PhysicsWeights {
  double penetration = 100.0;
  double contact = 100.0;
  double cycle = 10.0;
  double self = 10000.0;
  double anatomy = 0.1;
  double cycle_tau_m2 = 1e-6;  // softmin temperature of L_cyc, m^2 (1 mm^2)

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("penetration", s.penetration, "L_pen's weight (lambda_pene, 1/m^2)");
    v("contact", s.contact, "L_contact's weight (lambda_contact)");
    v("cycle", s.cycle, "L_cyc's weight (lambda_cyc)");
    v("self", s.self, "L_self's weight (lambda_self)");
    v("anatomy", s.anatomy, "L_anatomy's weight (lambda_anatomy)");
    v("cycle_tau_m2", s.cycle_tau_m2, "softmin temperature of L_cyc, m^2 (1 mm^2)");
  }
};

// The object side of a sample and the contact maps the hand should realize.
struct HoiScene {
  const MeshDistance* object_surface = nullptr;    // closed object mesh, metres; not owned
  const InsideTest* object_inside = nullptr;       // optional parity inside test; not owned
  PointsXd object_points;                          // (N_O, 3) metres
  std::shared_ptr<const PointIndex> object_index;  // optional, over object_points
  std::vector<std::uint8_t> object_contact;        // (N_O,), may be all 0
  std::vector<std::uint8_t> hand_contact;          // (V,), may be all 0
};

struct RefinementLoss {
  double total = 0;                                                       // L_refiner
  double penetration = 0, contact = 0, cycle = 0, self = 0, anatomy = 0;  // unweighted terms
  HandParameterVector gradient = HandParameterVector::Zero();             // d total / d parameters
};

RefinementLoss refinement_loss(const HandModel& model, const HandPhysics& physics,
                               const HandParameterVector& params, const HoiScene& scene,
                               const PhysicsWeights& weights = {}, bool with_gradient = true);
inline RefinementLoss refinement_loss(const HandModel& model, const HandPhysics& physics,
                                      const ManoParams& params, const HoiScene& scene,
                                      const PhysicsWeights& weights = {},
                                      bool with_gradient = true) {
  return refinement_loss(model, physics, pack_hand_parameters(params), scene, weights,
                         with_gradient);
}

}  // namespace freehoi
