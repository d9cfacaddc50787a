// freehoi generate --model RUN --out STORE: hands for objects and captions (graphs/generate.hpp).
#include "graphs/generate.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "cli/run_flags.hpp"

namespace freehoi {
namespace {

class Generate : public Command {
 public:
  std::string name() const override { return "generate"; }
  std::string help() const override {
    return "hands for objects and captions with a trained TOUCH run: contact maps from the "
           "CVAEs, then DDPM sampling of the diffusion transformer, the refiner's pass (when "
           "the run trained it), then test-time adaptation, then a hand that sank in is pushed out "
           "and one that stops short is pulled onto its object; the hands get contact maps and "
           "part "
           "contacts, ready for `freehoi evaluate`";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("--model", o_.model_run,
                         "run directory of `freehoi train`, or the name of a model shipped with "
                         "freehoi: touch-default (models/, installed in share/freehoi/models)"),
            "/model_run");
    c.add_option("--checkpoint", o_.checkpoint, "a folder of RUN/checkpoints (\"\": RUN/latest)");
    c.add_option("--captions", o_.captions_store,
                 "store of samples (ObjectPoints, Captions): their objects and captions");
    c.add_option("--split", o_.split, "with --captions: train, test or all")
        ->check(CLI::IsMember({"train", "test", "all"}));
    c.add_option(
        "--objects", o_.objects_store,
        "or: a store of objects (ObjectPoints; a count other than the model's is drawn anew "
        "from ObjectMesh) ...");
    c.add_option("--text", o_.text, "... and one caption for all of them");
    c.add_option("--text-features", o_.text_features,
                 "for a run trained with --text-features: the same kind of file, with rows for "
                 "the --captions store's samples");
    c.add_option("--samples", o_.samples, "generations per input");
    c.add_option("--guidance", o_.guidance,
                 "classifier-free guidance weight w on the text: each denoising step's x^0 is "
                 "x^0_u + w (x^0_c - x^0_u), x^0_u with the SSC and DSC dropped; 1 the "
                 "conditional sampler, 0 the text ignored, above 1 pushed towards what it asks "
                 "(two denoiser passes a step)");
    c.add_flag("!--no-refiner", o_.refiner,
               "leave out the refiner's pass (Table 1's \"w/o refiner\" row)");
    c.add_flag("!--no-tta", o_.tta,
               "no test-time adaptation (by default each hand's pose is optimised against L_phy "
               "+ 10 L_cyc towards the contact CVAEs' maps)");
    c.add_flag("!--no-push-out", o_.push_out.enabled,
               "leave a hand that sank more than 5 mm into its object where it is (by default it "
               "is pushed out after test-time adaptation: pose, rotation and translation, until "
               "nothing is inside)");
    c.add_flag("!--no-contact-closing", o_.contact_closing.enabled,
               "leave a hand that stops 2 mm to 3 cm short of its object where it is (by default "
               "it is pulled onto the object after test-time adaptation, never deeper: pose, "
               "rotation and translation)");
    c.add_option("--baseline", o_.baseline,
                 "contactgen: Table 1's ContactGen-style contact-only baseline from the same "
                 "run: the contact CVAEs' maps, the hand placed on them by rigid ICP from 96 "
                 "start rotations, then optimised (pose, rotation and translation) against L_phy "
                 "+ 10 L_cyc towards the maps; no diffusion, no refiner, no separate TTA. Not "
                 "ContactGen itself")
        ->check(CLI::IsMember({"contactgen"}));
    c.add_option("--tta-iterations", o_.tta_refinement.iterations,
                 "test-time adaptation iterations (Adam)");
    require(c.add_option("--out", o_.out_store, "store to write"), "/out_store");
    c.add_option("--seed", o_.seed, "seed");
    c.add_option("--hand", o_.hand, "hand model");
    add_run_flags(c, o_.run, kRunFlags);
  }
  int run() override {
    const GenerateResult r = generate_store(o_);
    if (o_.baseline == "contactgen")
      std::printf(
          "generate: %zu samples written (%zu failed) to %s; ContactGen-style baseline: the "
          "contact maps, the hand placed on them and optimised (no diffusion, no refiner)\n",
          r.written, r.failed, o_.out_store.c_str());
    else
      std::printf(
          "generate: %zu samples written (%zu failed) to %s; refiner %s, test-time adaptation "
          "%s, push-out %s, contact closing %s\n",
          r.written, r.failed, o_.out_store.c_str(),
          r.refined ? "applied" : (o_.refiner ? "not trained in this run" : "off"),
          o_.tta ? "on" : "off", o_.push_out.enabled ? "on" : "off",
          o_.contact_closing.enabled ? "on" : "off");
    if (r.physics.samples > 0)
      std::printf(
          "generate: against their objects: %.0f %% in contact (a vertex inside or within 5 mm), "
          "PD mean %.3f cm, max %.3f cm, PV mean %.3f cm^3 (Quality pd_cm, pv_cm3, contact)\n",
          100 * r.physics.contact, r.physics.pd_cm, r.physics.max_pd_cm, r.physics.pv_cm3);
    if (!r.unseen.words.empty()) {
      std::string some;
      int shown = 0;
      for (const std::string& w : r.unseen.words) {
        if (shown++ == 8) {
          some += ", ...";
          break;
        }
        some += (some.empty() ? "'" : ", '") + w + "'";
      }
      std::printf(
          "generate: %zu of %zu captions have words no training caption had (%zu: %s); they "
          "still generate, steered by their other words only (the built-in encoder learned "
          "nothing for these)\n",
          r.unseen.with_unseen, r.unseen.captions, r.unseen.words.size(), some.c_str());
    }
    return r.interrupted ? kExitInterrupted : 0;
  }
  CommandSettings* settings() override { return &settings_; }

 private:
  GenerateOptions o_;
  SettingsOf<GenerateOptions> settings_{o_, "/out_store"};
};

}  // namespace

std::unique_ptr<Command> make_generate_command() { return std::make_unique<Generate>(); }

}  // namespace freehoi
