// The generate graph (`freehoi generate`): TOUCH's samples for the objects and captions of a
// store, into a new store that `freehoi evaluate` compares with the ground truth.
//
//   GenerationSource (sample x K) -> touch_generate -> tta -> settle_contact -> pose_hand
//     -> contact_map -> part_contacts -> store
//
// touch_generate includes the refiner's pass when the run trained the refiner and `refiner`
// is on (`--no-refiner` leaves it out: Table 1's "w/o refiner" row).
// tta is test-time adaptation (systems/touch/tta_system.hpp), left out with `tta = false`
// (`--no-tta`); settle_contact pushes a hand that sank in out of its object (`--no-push-out`)
// and pulls one that stops short onto it (`--no-contact-closing`;
// systems/touch/settle_contact_system.hpp); with both off it is left out. The contact-only baseline
// (`baseline = "contactgen"`):
//   GenerationSource -> contactgen_style -> tta (contactgen_settings) -> pose_hand -> ...
//
// From a dataset store (`captions_store`): each sample of the chosen split with its own
// ObjectPoints and Captions; the first of its K generations keeps the sample's entity id (so
// evaluate matches it with its ground truth), the others get ids from "<key>#sample<k>".
// From an objects store with one text (`objects_store` + `text`): the text is the SSC and the
// DSC, and the hand parts it names are the hand CVAE's part mask.
#pragma once

#include <cstdint>
#include <string>

#include "engine/run_settings.hpp"
#include "systems/eval/penetration_quality.hpp"
#include "systems/touch/run_vocabulary.hpp"
#include "systems/touch/settle_contact_system.hpp"
#include "systems/touch/tta_system.hpp"

namespace freehoi {

struct GenerateOptions {
  std::string model_run;       // a `freehoi train` run directory
  std::string checkpoint;      // a folder under RUN/checkpoints (default: RUN/latest)
  std::string captions_store;  // samples with ObjectPoints and Captions ...
  std::string split = "test";  // ... of this split: train, test or all
  std::string objects_store;   // or: objects (ObjectPoints) ...
  std::string text;            // ... and one caption
  // For a run trained on text features from outside: the feature file (feature_file.hpp,
  // groups ssc and dsc) with a row for every captions-store sample generated from.
  std::string text_features;
  int samples = 1;      // K generations per input
  bool refiner = true;  // the refiner's pass, when the run trained one (--no-refiner)
  // Classifier-free guidance weight w on the text (touch_model.hpp's guided_x0): 1 the
  // conditional sampler, 0 the text dropped, above 1 pushed towards what it asks.
  double guidance = 1;
  bool tta = true;  // test-time adaptation of each generated hand, with:
  RefineHandSettings tta_refinement = tta_settings();
  // After TTA: a hand that sank in is pushed out (--no-push-out), one that stops short of its
  // object is pulled onto it (--no-contact-closing).
  PushOutSettings push_out;
  ContactClosingSettings contact_closing = generation_contact_closing();
  // "contactgen": the ContactGen-style baseline (generate_system.hpp's make_contactgen_system,
  // then the tta system with contactgen_settings(tta_refinement.iterations)); refiner and tta
  // unused; contact closing runs after its optimisation as after TOUCH's.
  std::string baseline;
  std::string out_store;
  std::string hand = "builtin-right";
  std::uint64_t seed = 0;
  RunSettings run;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("model_run", s.model_run, "a freehoi train run directory");
    v("checkpoint", s.checkpoint, "a folder of RUN/checkpoints; \"\" = RUN/latest");
    v("captions_store", s.captions_store, "samples with ObjectPoints and Captions ...");
    v("split", s.split, "... of this split: train, test or all");
    v("objects_store", s.objects_store, "or: objects (ObjectPoints) ...");
    v("text", s.text, "... and one caption for all of them");
    v("text_features", s.text_features, "feature file for a run trained on outside features");
    v("samples", s.samples, "generations per input");
    v("refiner", s.refiner, "the refiner's pass, when the run trained one");
    v("guidance", s.guidance, "classifier-free guidance weight on the text (1: none)");
    v("tta", s.tta, "test-time adaptation of each hand");
    v("tta_refinement", s.tta_refinement, "the test-time adaptation's optimisation");
    v("push_out", s.push_out, "after TTA: a hand that sank into its object pushed out");
    v("contact_closing", s.contact_closing,
      "after TTA: a hand that stops short pulled onto its object");
    v("baseline", s.baseline, "contactgen: the ContactGen-style baseline; \"\": TOUCH");
    v("out_store", s.out_store, "the store written");
    v("hand", s.hand, "hand model");
    v("seed", s.seed, "sampling seed");
    v("run", s.run, "");
  }
};

struct GenerateResult {
  std::size_t written = 0, failed = 0;
  bool refined = false;  // the refiner's pass was applied (asked for, and the run has one)
  // The store's samples against their objects (Quality pd_cm, pv_cm3, contact): their means.
  PenetrationSummary physics;
  bool interrupted = false;
  // The captions' words the run's training captions lacked (RUN/vocabulary.json; not checked
  // with text features from outside or a run without the file).
  UnseenWords unseen;
};

GenerateResult generate_store(const GenerateOptions& options);

}  // namespace freehoi
