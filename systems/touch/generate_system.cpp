#include "systems/touch/generate_system.hpp"

#include "components/captions.hpp"
#include "components/predicted_contacts.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/touch/contact_fit.hpp"
#include "systems/touch/touch_data.hpp"

namespace freehoi {

namespace {

std::optional<CaptionFeatures> take_features(CaptionFeatureHandoff* features, EntityId id) {
  if (!features) return std::nullopt;
  auto f = features->take(id);
  if (!f)
    throw ComponentError("TextFeatures",
                         "the features file has no ssc and dsc rows for this sample's source");
  return f;
}

std::uint64_t entity_seed(std::uint64_t seed, EntityId id) {
  return seed ^ (id * 0x9E3779B97F4A7C15ull);
}

}  // namespace

System make_touch_generate_system(std::shared_ptr<const TouchGenerator> generator,
                                  std::uint64_t seed,
                                  std::shared_ptr<CaptionFeatureHandoff> features, bool refine,
                                  double guidance) {
  System s =
      make_system("touch_generate", [generator, seed, features, refine, guidance](
                                        EntityId id, const ObjectPoints& pts, const Captions& caps,
                                        ManoParams& hand, PredictedContacts& contacts) {
        const std::array<bool, kHandParts> parts = hand_parts_named(caps.dsc_hand_contact);
        const std::optional<CaptionFeatures> f = take_features(features.get(), id);
        try {
          TouchGenerated g =
              generator->generate(pts, caps.ssc, dsc_text(caps), parts, entity_seed(seed, id),
                                  f ? &*f : nullptr, refine, guidance);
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
                {"refiner", refine && generator->has_refiner()},
                {"guidance", guidance}};
  return s;
}

System make_contactgen_system(std::shared_ptr<const TouchGenerator> generator,
                              std::shared_ptr<const HandModel> model, std::uint64_t seed,
                              std::shared_ptr<CaptionFeatureHandoff> features) {
  System s = make_system("contactgen_style", [generator, model, seed, features](
                                                 EntityId id, const ObjectPoints& pts,
                                                 const Captions& caps, ManoParams& hand,
                                                 PredictedContacts& contacts) {
    const std::array<bool, kHandParts> parts = hand_parts_named(caps.dsc_hand_contact);
    const std::optional<CaptionFeatures> f = take_features(features.get(), id);
    TouchGenerated g;
    try {
      g = generator->contacts(pts, dsc_text(caps), parts, entity_seed(seed, id), f ? &*f : nullptr);
    } catch (const TextFeaturesError& e) {
      throw ComponentError("TextFeatures", e.what());
    } catch (const std::invalid_argument& e) {
      throw ComponentError("ObjectPoints", e.what());
    }
    hand = fit_hand_to_contacts(*model, pts.points_m(), g.object_contact, g.hand_contact).hand;
    contacts.model = "touch-cvae";
    contacts.object = std::move(g.object_contact);
    contacts.hand = std::move(g.hand_contact);
  });
  s.settings = {{"seed", seed}, {"model", "contactgen-style"}, {"placement", "icp-96-rotations"}};
  return s;
}

}  // namespace freehoi
