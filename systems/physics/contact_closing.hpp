// Contact closing: the paper's L_contact (in L_phy = L_contact + L_pene + L_anatomy + L_self,
// after Hasson et al. 2019, whose contact term attracts the hand's vertices that are near the
// object to its surface and leaves the far ones alone), applied to a hand that stops short.
//
// Two callers: the last step of reconstruction's stage 3 (on the hand as the 2D evidence, the
// depth and the push out of the object left it), and TOUCH's generation after test-time
// adaptation (systems/touch/settle_contact_system.hpp). Where the hand stops short of the
// object by a gap g (the smallest distance of a hand vertex to the object's surface, metres)
// with touch_m < g <= reach_m, the vertices within g + band_m of the surface (the ones that
// would touch first) are pulled to it:
//   L = l_contact * mean over them of dist(v, surface)^2 + l_pene L_pen + l_self L_self
//       + l_anatomy L_anatomy                                (refine_hand.hpp, never deeper)
// over the finger pose, the global rotation and the translation, without the image terms
// (by default 60 Adam steps of at most 0.01 rad and 1 mm: the hand moves a few mm). The result
// is kept only if it narrows the gap. A hand farther than reach_m is left as it is
// (reconstruction calls it Non-Interactive); one within touch_m already touches.
//
// Measured in reconstruction on the 24 synthetic clips (bench/recon_bench.cpp): the pokes whose
// fingertip stopped 5-8 mm short got hand contact-map IoUs of 0.75-1.0 instead of 0.02; mean
// IoU 0.33 -> 0.44, MPVPE 7.97 -> 7.60 mm. With the finger pose alone (move_global false) it
// did not help (0.31, 8.03 mm): the fingers were at the anatomy limits' edge or bent along the
// surface, not onto it. A band of 4 mm, a touch of 0.5 mm or 150 steps: the same figures.
#pragma once

#include <nlohmann/json.hpp>

#include "components/mano_params.hpp"
#include "components/object_mesh.hpp"
#include "engine/field.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/physics/refine_hand.hpp"

namespace freehoi {

struct ContactClosingSettings {
  bool enabled = true;
  double touch_m = 0.002;  // a gap this small already touches (synth-clips' contact: 2 mm)
  double reach_m = 0.01;   // a gap larger than this is not closed
  double band_m = 0.002;   // vertices within gap + band of the surface are attracted
  RefineHandSettings refine = [] {
    RefineHandSettings r;
    r.iterations = 60;
    r.stop_when_free = false;
    r.never_deeper = true;
    r.move_global = true;
    r.weights.contact = 100;
    r.weights.cycle = 0;
    return r;
  }();

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("enabled", s.enabled, "pull a hand that stops short onto the object");
    v("touch_m", s.touch_m, "a gap this small already touches (synth-clips' contact: 2 mm)");
    v("reach_m", s.reach_m, "a gap larger than this is not closed");
    v("band_m", s.band_m, "vertices within gap + band of the surface are attracted");
    v("refine", s.refine, "");
  }
};

struct ContactClosingResult {
  bool applied = false;  // the hand was changed
  // hand_object_gap_m before and after (after == before when not applied, disabled included).
  double gap_before_m = 0;
  double gap_after_m = 0;
  int attracted = 0;  // hand vertices pulled to the surface
};

// The smallest (unsigned) distance of a vertex (V, 3) to the mesh's surface, metres. A hand
// that penetrates has vertices near the surface where it crosses it, so its gap is small too.
double hand_object_gap_m(const PointsXf& hand_vertices_m, const ObjectMesh& object_closed);

// object_closed: the object in the hand's frame, sealed (metres); object_points (N, 3) metres on
// its surface. Updates `hand` when applied. Throws std::invalid_argument for an empty mesh.
ContactClosingResult close_contact(const HandModel& model, const HandPhysics& physics,
                                   const ObjectMesh& object_closed, const PointsXd& object_points,
                                   ManoParams& hand, const ContactClosingSettings& settings = {});

}  // namespace freehoi
