// System: ObjectPoints + Captions -> ManoParams and PredictedContacts (the contact CVAEs' maps),
// by TOUCH's generation (touch_generator.hpp).
// The hand CVAE's part mask is the parts Captions.dsc_hand_contact names (the 17 part names);
// SSC and DSC as in training (touch_data.hpp). Seeded by (seed, entity id).
#pragma once

#include <cstdint>
#include <memory>

#include "engine/system.hpp"
#include "systems/touch/touch_generator.hpp"

namespace freehoi {

System make_touch_generate_system(std::shared_ptr<const TouchGenerator> generator,
                                  std::uint64_t seed);

}  // namespace freehoi
