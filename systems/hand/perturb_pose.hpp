// Noise on a hand's pose, for making a "noisy prediction" of known samples (the demo's
// evaluation): every hand-pose value moves by u * pose_rad and every translation coordinate by
// u * transl_m, u uniform in [-1, 1], seeded by (entity id, seed) so the result does not depend
// on the thread count. ManoParams -> ManoParams.
#pragma once

#include <cstdint>

#include "engine/system.hpp"

namespace freehoi {

System make_perturb_pose_system(double pose_rad, double transl_m, std::uint64_t seed);

}  // namespace freehoi
