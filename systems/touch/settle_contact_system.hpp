// Settling a generated hand on its object, after test-time adaptation (ours; the paper ends
// with TTA), in two steps:
//   1. push-out: a hand whose deepest vertex is more than depth_m inside the object (the PD
//      metric) is pushed out by refine_hand's defaults (L_pen + L_self + L_anatomy over the
//      pose, global rotation and translation, stopping at the first pose with nothing inside:
//      it then touches the surface it came out of); `generate --no-push-out` leaves it out;
//   2. contact closing (systems/physics/contact_closing.hpp): a hand that stops short of its
//      object by a gap of touch_m to reach_m is pulled onto it over its pose, global rotation
//      and translation, never deeper than it was; `generate --no-contact-closing` leaves it
//      out.
// Measured with the shipped model on 192 samples over 48 objects it never saw
// (bench/touch-heldout): contact ratio 0.693 -> 0.958 and PD 0.255 -> 0.072 cm with both steps,
// P-IoU 0.386 -> 0.460; MPVPE 124.3 -> 123.9 mm (docs/touch.md, "Settling the hand").
// Units: metres, radians.
#pragma once

#include <memory>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/physics/contact_closing.hpp"

namespace freehoi {

struct PushOutSettings {
  bool enabled = true;
  double depth_m = 0.005;     // a hand deeper than this is pushed out (the PD metric, in m)
  RefineHandSettings refine;  // refine_hand's defaults: push out, stop when free

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("enabled", s.enabled, "push a hand that sank into its object out of it");
    v("depth_m", s.depth_m, "m: a hand deeper than this is pushed out (the PD metric)");
    v("refine", s.refine, "");
  }
};

// Generation's closing: a reach of 3 cm, and steps enough to cover it (100 Adam steps of at
// most 1 mm, decaying to 10 %: about 5 cm of travel at most).
ContactClosingSettings generation_contact_closing();

// System "settle_contact": ObjectMesh (sealed here) + ObjectPoints (normalized; scaled back to
// metres) + ManoParams -> ManoParams pushed out (when deeper than push_out.depth_m), then
// closed onto the object (when it stops short). The hand model is shared by the workers.
System make_settle_contact_system(std::shared_ptr<const HandModel> model,
                                  const PushOutSettings& push_out,
                                  const ContactClosingSettings& closing);

}  // namespace freehoi
