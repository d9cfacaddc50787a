// Generation with a trained TOUCH run (paper §4): for an object and a caption, the contact
// CVAEs sample binary contact maps (z ~ N(0, I), threshold 1/2), then the diffusion
// transformer denoises the hand tokens from x_T ~ N(0, I) with DDPM's ancestral sampler
// (x^0 prediction, posterior q(x_{t-1} | x_t, x^0) of Ho et al. 2020), over the run's
// diffusion_steps. Torch-free header (pimpl): systems and the CLI include it freely.
//
// Randomness comes from a generator seeded by (seed, sample id) per call, so a store of
// generated samples does not depend on the thread count. Test-time adaptation is a system of its
// own (tta_system.hpp).
//
// The refiner: when the checkpoint's run has trained it (its state.json stage is "refiner"),
// the sampled tokens go through it once (refiner(x, step 0), touch_batch.hpp) before they are
// returned, as the paper's single forward pass that corrects the global placement.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "components/mano_params.hpp"
#include "components/object_points.hpp"
#include "systems/touch/touch_config.hpp"

namespace freehoi {

struct TouchGenerated {
  ManoParams hand;                           // metres, in the object's frame (beta zero)
  std::vector<std::uint8_t> object_contact;  // (N_O,) the object CVAE's map
  std::vector<std::uint8_t> hand_contact;    // (N_H,) the hand CVAE's map
  int diffusion_steps = 0;
  bool refined = false;  // the refiner's pass was applied
};

// The features of a sample's captions computed outside (systems/data/feature_file.hpp), for
// a run trained with them: TouchConfig::external_text_dim values each, or for per-token features
// (external_text_tokens) the caption's tokens one after the other, (tokens * external_text_dim).
struct CaptionFeatures {
  std::vector<float> ssc, dsc;
};

// Text features missing, not wanted, or of the wrong size for the run.
struct TextFeaturesError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

class TouchGenerator {
 public:
  // Loads RUN/config.json and the model of RUN/latest (or of `checkpoint`, a folder under
  // RUN/checkpoints). Throws std::runtime_error naming the file when it is missing or corrupt,
  // or when the run was made for another hand model.
  TouchGenerator(const std::string& run_dir, const std::string& hand = "builtin-right",
                 const std::string& checkpoint = "");
  ~TouchGenerator();

  // points: the sample's ObjectPoints (N_O rows, as the run was trained on); hand_parts: the
  // 17 parts the DSC names (the hand CVAE's part mask). Throws std::invalid_argument on a
  // point count the model was not made for. Safe to call from several threads at once.
  // `features`: the captions' features from outside; required by a run trained with them (the
  // texts are then unused), refused by one that was not (TextFeaturesError).
  // `refine`: pass the sample through the refiner when the run has trained one.
  // `guidance`: the classifier-free guidance weight w on the text (touch_model.hpp's
  // guided_x0): 1 the conditional sampler, 0 the text dropped, above 1 pushed towards it.
  TouchGenerated generate(const ObjectPoints& points, const std::string& ssc,
                          const std::string& dsc, const std::array<bool, 17>& hand_parts,
                          std::uint64_t seed, const CaptionFeatures* features = nullptr,
                          bool refine = true, double guidance = 1) const;

  // The contact CVAEs' maps alone (object_contact and hand_contact; hand left at zero,
  // diffusion_steps 0): the contact-only baseline's model. The same maps as generate() gives
  // for the same inputs and seed. Throws as generate() does.
  TouchGenerated contacts(const ObjectPoints& points, const std::string& dsc,
                          const std::array<bool, 17>& hand_parts, std::uint64_t seed,
                          const CaptionFeatures* features = nullptr) const;

  // Whether the checkpoint's run trained the refiner.
  bool has_refiner() const;

  const TouchConfig& config() const;

 private:
  TouchGenerated run(const ObjectPoints& points, const std::string& ssc, const std::string& dsc,
                     const std::array<bool, 17>& hand_parts, std::uint64_t seed,
                     const CaptionFeatures* features, bool refine, bool diffuse,
                     double guidance) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace freehoi
