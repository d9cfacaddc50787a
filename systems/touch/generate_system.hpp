// Systems: ObjectPoints + Captions -> ManoParams and PredictedContacts (the contact CVAEs' maps),
// by TOUCH's generation (touch_generator.hpp), or by the contact-only baseline.
// The hand CVAE's part mask is the parts Captions.dsc_hand_contact names (the 17 part names);
// SSC and DSC as in training (touch_data.hpp). Seeded by (seed, entity id).
// For a run trained on text features from outside, each entity's CaptionFeatures come from a
// CaptionFeatureHandoff that the entity source filled for it.
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/touch/touch_generator.hpp"

namespace freehoi {

// Caption features handed from an entity source to the generate system, by entity id; each is
// taken (and forgotten) once. Thread-safe.
class CaptionFeatureHandoff {
 public:
  void put(EntityId id, CaptionFeatures features) {
    std::lock_guard<std::mutex> lock(mutex_);
    waiting_[id] = std::move(features);
  }
  std::optional<CaptionFeatures> take(EntityId id) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = waiting_.find(id);
    if (it == waiting_.end()) return std::nullopt;
    CaptionFeatures f = std::move(it->second);
    waiting_.erase(it);
    return f;
  }

 private:
  std::mutex mutex_;
  std::unordered_map<EntityId, CaptionFeatures> waiting_;
};

// features: null for a run with the built-in text encoder. refine: the refiner's pass, when the
// run has trained one (settings "refiner": whether it is applied). guidance: the
// classifier-free guidance weight on the text (TouchGenerator::generate).
System make_touch_generate_system(std::shared_ptr<const TouchGenerator> generator,
                                  std::uint64_t seed,
                                  std::shared_ptr<CaptionFeatureHandoff> features = nullptr,
                                  bool refine = true, double guidance = 1);

// The ContactGen-style baseline (Table 1's contact-only row): the same run's contact CVAEs give
// the maps (PredictedContacts, model "touch-cvae"), and fit_hand_to_contacts
// (contact_fit.hpp) places the hand on them (ManoParams); the optimisation that completes it is
// the tta system with contactgen_settings() after this one. No diffusion, no refiner.
// `model`: the hand model the run was trained for.
System make_contactgen_system(std::shared_ptr<const TouchGenerator> generator,
                              std::shared_ptr<const HandModel> model, std::uint64_t seed,
                              std::shared_ptr<CaptionFeatureHandoff> features = nullptr);

}  // namespace freehoi
