// System: ManoParams -> HandVertices + Joints21 with a hand model (shared, read-only).
#pragma once

#include <memory>

#include "engine/system.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

System make_pose_hand_system(std::shared_ptr<const HandModel> model);

}  // namespace freehoi
