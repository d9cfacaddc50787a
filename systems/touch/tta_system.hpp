// TOUCH's test-time adaptation (paper §4): after generation, the hand's pose is optimised
// against L_refiner = L_phy + l_cyc L_cyc for 500 iterations at learning rate 1e-2, with the
// contact CVAEs' maps (PredictedContacts) as the targets of L_contact and L_cyc. The
// optimisation is refine_hand (systems/physics/refine_hand.hpp) with these settings:
//   - weights: the refiner's (l_pene 100, l_contact 100, l_cyc 10, l_self 10000,
//     l_anatomy 0.1);
//   - Adam on the pose: the 45 finger-pose parameters and the global rotation at 1e-2 rad
//     (the paper's "pose parameters" and lr), the translation at 1 mm; shape fixed; steps
//     decay linearly to 10 %;
//   - never deeper: only poses whose L_pen is at most the start's count (refine_hand.hpp).
//     Without that rule, L_cyc (an L1 distance in metres, weight 10) outweighed L_pen (squared
//     depths in m^2, weight 100) and pulled the hand into the object (the bunny: PD 0.36 ->
//     0.54 cm). With it, on the shipped model's hands for unseen objects (bench/touch-heldout),
//     freeing the global placement lowered PD from 0.580 to 0.255 cm and PV from 10.9 to
//     3.9 cm^3 against the finger pose alone, and drew hands off their object (contact ratio
//     0.797 -> 0.693), which settling after TTA brings back (settle_contact_system.hpp);
//   - all iterations run (no stop at the first pose without penetration); the result is the
//     pose of the lowest L_refiner seen.
// Units: metres, radians.
#pragma once

#include <memory>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/physics/refine_hand.hpp"

namespace freehoi {

RefineHandSettings tta_settings(int iterations = 500);

// The ContactGen-style baseline's optimisation (generate --baseline contactgen): the same loss,
// targets and steps, without the never-deeper rule: it starts from a rigid placement of the contact
// vertices onto the contact points (contact_fit.hpp), which overlaps the object by construction.
RefineHandSettings contactgen_settings(int iterations = 500);

// System: ObjectMesh + ObjectPoints (normalized; scaled back to metres) + PredictedContacts +
// ManoParams -> ManoParams adapted. The hand model is shared by the workers.
System make_tta_system(std::shared_ptr<const HandModel> model,
                       const RefineHandSettings& settings = tta_settings());

}  // namespace freehoi
