// `freehoi train`: TOUCH trained on a sample store (systems/touch/touch_train.hpp; libtorch
// stays behind its torch-free header).
#pragma once

#include "systems/touch/touch_train.hpp"

namespace freehoi {

inline TouchTrainResult train(const TouchTrainOptions& options) { return train_touch(options); }

}  // namespace freehoi
