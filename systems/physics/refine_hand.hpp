// Physical refinement of a placed hand: gradient descent (Adam) on the hand's pose, global
// rotation and translation (shape fixed) of
//   L = l_pene L_pen + l_contact L_contact + l_self L_self + l_anatomy L_anatomy
// (refinement_loss.hpp, the refiner's weights l_pene 100, l_self 10000, l_anatomy 0.1; L_cyc
// is left out: it needs predicted contact maps). Hand vertices count as inside the object by
// ray parity, as the PD and PV metrics count them. It stops once nothing penetrates (the hand
// then touches the surface it was pushed out of).
//
// The contact term is off by default (l_contact 0): on the demo's scripted placements it held
// the hand inside (PD 1.0 -> 0.9 cm on a box it had sunk 3 cm into, against 0 without it),
// because contacts taken from a penetrating start describe the penetration. When it is on, its
// target is the contact map (compute_contact_maps) of the starting pose, hand side only, less
// the vertices that start inside (left to the penetration term). The gradient reaches the 61
// parameters through the hand Jacobian.
//
// Given contact `targets` (a model's predicted maps, as test-time adaptation uses them: the
// paper's L_refiner = L_phy + l_cyc L_cyc), both sides of them are the targets of L_contact and
// L_cyc instead (less, again, the hand vertices that start inside).
//
// Units: metres, radians. Adam's step sizes are per parameter group: `step_rad` for the pose
// and global rotation, `step_m` for the translation (with `move_global` false only the finger
// pose moves); both decay linearly to 10 % over the iterations. The result is the first pose
// without penetration (`stop_when_free`), else the pose of the lowest loss seen.
#pragma once

#include <memory>

#include "components/contact_maps.hpp"
#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "engine/field.hpp"
#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/physics/refinement_loss.hpp"

namespace freehoi {

struct RefineHandSettings {
  int iterations = 100;
  double step_rad = 0.01;
  double step_m = 1e-3;
  bool stop_when_free = true;  // stop at the first pose with nothing inside the object
  bool move_global = true;     // optimise the global rotation and translation too (else only
                               // the 45 finger-pose parameters)
  bool never_deeper = false;   // keep only poses whose L_pen is at most the start's
  PhysicsWeights weights = [] {
    PhysicsWeights w;
    w.cycle = 0;
    w.contact = 0;
    return w;
  }();

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("iterations", s.iterations, "Adam steps at most");
    v("step_rad", s.step_rad, "rad: Adam step of the rotations");
    v("step_m", s.step_m, "m: Adam step of the translation");
    v("stop_when_free", s.stop_when_free, "stop at the first pose with nothing inside the object");
    v("move_global", s.move_global, "optimise the global rotation and translation too (else only");
    v("never_deeper", s.never_deeper, "keep only poses whose L_pen is at most the start's");
    v("weights", s.weights, "");
  }
};

struct RefineHandReport {
  double initial_loss = 0;
  double final_loss = 0;
  // L_pen, m^2
  double initial_penetration = 0;
  double final_penetration = 0;
  int iterations = 0;
};

// object: a closed mesh in metres (seal it first); object_points: (N, 3) metres. Updates
// `params` in place. targets: optional, object (N_O,) and hand (V,) 0/1, not kept. Throws
// std::invalid_argument for empty inputs or targets of the wrong sizes.
RefineHandReport refine_hand(const HandModel& model, const HandPhysics& physics,
                             const ObjectMesh& object, const PointsXd& object_points,
                             ManoParams& params, const RefineHandSettings& settings = {},
                             const ContactMaps* targets = nullptr);

// refine_hand on one sample's components, as the systems call it: checks them (ComponentError
// naming ObjectPoints, ObjectMesh, or PredictedContacts for `targets` of the wrong sizes),
// scales the normalized ObjectPoints back to metres and seals the mesh.
RefineHandReport refine_sample_hand(const HandModel& model, const HandPhysics& physics,
                                    const ObjectMesh& mesh, const ObjectPoints& points,
                                    ManoParams& params, const RefineHandSettings& settings,
                                    const ContactMaps* targets = nullptr);

// System: ObjectMesh + ObjectPoints (normalized; scaled back to metres) + ManoParams ->
// ManoParams refined. The hand model (and its physics, computed once) is shared by workers.
System make_refine_hand_system(std::shared_ptr<const HandModel> model,
                               const RefineHandSettings& settings = {});

}  // namespace freehoi
