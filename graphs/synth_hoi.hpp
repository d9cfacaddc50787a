// freehoi synth-hoi: a TOUCH training set without licensed data (issue "TOUCH", paper §4).
//
// For N samples over the objects of an import-meshes store (graphs/object_actions.hpp: each
// object rescaled to hand size, cycling over the scripted action groups poke, push, lift):
//
//   ObjectActionsSource -> varied_placement (random_placement_variation: approach direction,
//     contact finger, press depth, roll, curl; seeded by entity id ^ seed)
//     -> placed_penetration (Quality placed_pd_cm, placed_pv_cm3, placed_contact)
//     -> refine_hand (the physical losses, refine_hand.hpp) -> refined_penetration
//     -> plausible (fails samples still too deep, or not touching: Failure categories below)
//     -> pose_hand -> contact_map -> part_contacts -> captions (SSC, rule-based DSC)
//     -> OUT.unsplit, then the 4:1 split per 7-bit part-contact label (split_store.hpp) -> OUT
//
// --resume continues OUT.unsplit (the samples it holds are skipped, so a larger --samples adds
// the rest) and makes OUT again. With --part I/N only this part's samples are made, into OUT
// itself; `freehoi merge` of the parts, then `freehoi split`, give the set.
//
// Scripted poses are not captured interactions: they are plausible (touching, not sunk in)
// by construction and by the refinement, varied, and labelled consistently, which is what a
// pipeline and a model need to be exercised on; they are not a substitute for WildO2.
#pragma once

#include <cstdint>
#include <string>

#include "engine/run_settings.hpp"
#include "graphs/split_store.hpp"
#include "systems/eval/penetration_quality.hpp"
#include "systems/physics/refine_hand.hpp"

namespace freehoi {

struct SynthHoiOptions {
  std::string objects_store;  // from import-meshes (ObjectMesh + ObjectPoints)
  std::string out_store;      // the split set; OUT.unsplit is kept beside it
  std::int64_t samples = 300;
  std::string hand = "builtin-right";
  double object_size_m = 0.12;  // longest side of each object after rescaling; 0: as stored
  RefineHandSettings refinement;
  // After the refinement a sample fails when its PD is above this ("Pose Estimation Failure")
  // or no hand vertex is inside or within 5 mm of the object ("Non-Interactive").
  double max_pd_cm = 0.5;
  std::uint64_t seed = 0;  // placements; the split's seed is split.seed
  SplitSettings split;
  // run.resume continues OUT.unsplit; run.part: only that part's samples, into OUT itself.
  RunSettings run;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("objects_store", s.objects_store, "import-meshes store (ObjectMesh, ObjectPoints)");
    v("out_store", s.out_store, "the split set; OUT.unsplit beside it");
    v("samples", s.samples, "number of samples");
    v("hand", s.hand, "hand model");
    v("object_size_m", s.object_size_m,
      "m: longest side of each object after rescaling; 0 = the store's size");
    v("refinement", s.refinement, "");
    v("max_pd_cm", s.max_pd_cm, "cm: refined samples deeper than this fail");
    v("seed", s.seed, "placement seed");
    v("split", s.split, "");
    v("run", s.run, "");
  }
};

struct SynthHoiResult {
  std::size_t written = 0, failed = 0;
  std::size_t skipped = 0;                      // already in OUT.unsplit (resume)
  std::size_t other_parts = 0;                  // left to the other parts
  std::map<std::string, std::size_t> failures;  // by "system/category"
  PenetrationSummary placed, refined;  // the samples that passed, before and after refinement
  SplitStoreResult split;
  bool interrupted = false;
};

SynthHoiResult synth_hoi(const SynthHoiOptions& options);

}  // namespace freehoi
