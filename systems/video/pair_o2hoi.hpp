// O2HOI pairing as a system: SourceFile + ClipMeta + Quality (the clip passed the filter) ->
// FramePair (both frames as PNG, A_hoi, the angle and IoU series) and Masks (reference and
// interaction masks, M_inpaint). Decodes the clip, asks the mask provider for masks on demand
// and runs pair_frames (o2hoi_pairing.hpp). A clip without a pair fails on FramePair with the
// pairing's reason.
#pragma once

#include <memory>

#include "engine/system.hpp"
#include "systems/video/masks.hpp"
#include "systems/video/o2hoi_pairing.hpp"
#include "systems/video/something_else_index.hpp"

namespace freehoi {

// The providers are shared by the workers and must be safe to call concurrently.
System make_pair_o2hoi_system(std::shared_ptr<const SomethingElseIndex> boxes,
                              std::shared_ptr<const MaskProvider> masks,
                              std::shared_ptr<const CorrespondenceProvider> matcher,
                              const PairingSettings& settings = {});

}  // namespace freehoi
