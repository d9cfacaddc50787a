// The HOI demo graph: the objects of an imported store, each rescaled to hand size, with the
// built-in hand placed by script (poke, push, lift), refined with the physical losses so it
// touches instead of sinking in, posed, and given contact maps and part contacts, into a new
// store. With pose noise it makes a "noisy prediction" of the same samples, so `freehoi
// evaluate` has something to measure. Scripted poses are not data: they exercise the pipeline
// on real meshes.
//
//   ObjectsSource (object x action) -> scripted_placement -> [refine_hand] -> [perturb_pose]
//     -> pose_hand -> contact_map -> part_contacts -> captions (SSC, rule-based DSC) -> store
// or, to perturb samples made before (`samples_store`):
//   StoreSource -> perturb_pose -> pose_hand -> contact_map -> part_contacts -> store
#pragma once

#include <string>

#include "engine/run_settings.hpp"
#include "systems/physics/refine_hand.hpp"

namespace freehoi {

struct HoiDemoOptions {
  std::string objects_store;  // from import-meshes (ObjectMesh + ObjectPoints)
  std::string samples_store;  // instead: samples with ManoParams (a store this graph wrote)
  std::string out_store;
  std::string hand = "builtin-right";
  double object_size_m = 0.12;  // longest side of each object after rescaling
  bool refine = true;           // run refine_hand after the placement
  RefineHandSettings refinement;
  double pose_noise_rad = 0;  // per hand-pose value, uniform in [-x, x] (0: none)
  double translation_noise_m = 0;
  std::uint64_t seed = 0;
  RunSettings run;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("objects_store", s.objects_store, "import-meshes store (ObjectMesh, ObjectPoints)");
    v("samples_store", s.samples_store, "or: samples with ManoParams (a store this graph wrote)");
    v("out_store", s.out_store, "the store written");
    v("hand", s.hand, "hand model");
    v("object_size_m", s.object_size_m, "m: longest side of each object after rescaling");
    v("refine", s.refine, "run refine_hand after the placement");
    v("refinement", s.refinement, "");
    v("pose_noise_rad", s.pose_noise_rad, "rad: per hand-pose value, uniform in [-x, x]");
    v("translation_noise_m", s.translation_noise_m, "m: per axis, uniform in [-x, x]");
    v("seed", s.seed, "noise seed");
    v("run", s.run, "");
  }
};

struct HoiDemoResult {
  std::size_t written = 0, failed = 0;
  bool interrupted = false;
};

HoiDemoResult build_hoi_demo(const HoiDemoOptions& options);

}  // namespace freehoi
