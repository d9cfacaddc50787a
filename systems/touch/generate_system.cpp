#include "systems/touch/generate_system.hpp"

#include "components/captions.hpp"
#include "components/predicted_contacts.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/touch/touch_data.hpp"

namespace freehoi {

System make_touch_generate_system(std::shared_ptr<const TouchGenerator> generator,
                                  std::uint64_t seed,
                                  std::shared_ptr<CaptionFeatureHandoff> features, bool refine) {
  System s = make_system("touch_generate", [generator, seed, features, refine](
                                               EntityId id, const ObjectPoints& pts,
                                               const Captions& caps, ManoParams& hand,
                                               PredictedContacts& contacts) {
    const std::array<bool, kHandParts> parts = hand_parts_named(caps.dsc_hand_contact);
    std::optional<CaptionFeatures> f;
    if (features) {
      f = features->take(id);
      if (!f)
        throw ComponentError("TextFeatures",
                             "the features file has no ssc and dsc rows for this sample's source");
    }
    try {
      TouchGenerated g =
          generator->generate(pts, caps.ssc, dsc_text(caps), parts,
                              seed ^ (id * 0x9E3779B97F4A7C15ull), f ? &*f : nullptr, refine);
      hand = g.hand;
      contacts.model = "touch-cvae";
      contacts.object = std::move(g.object_contact);
      contacts.hand = std::move(g.hand_contact);
    } catch (const TextFeaturesError& e) {
      throw ComponentError("TextFeatures", e.what());
    } catch (const std::invalid_argument& e) {
      throw ComponentError("ObjectPoints", e.what());
    }
  });
  s.settings = {{"seed", seed},
                {"diffusion_steps", generator->config().diffusion_steps},
                {"sampler", "ddpm-ancestral-x0"},
                {"refiner", refine && generator->has_refiner()}};
  return s;
}

}  // namespace freehoi
