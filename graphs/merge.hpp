// `freehoi merge`: the stores of a run's parts joined into one (engine/store/merge_stores.hpp)
// with the product's catalog.
#pragma once

#include "engine/store/merge_stores.hpp"

namespace freehoi {

MergeResult merge_parts(const MergeOptions& options);

}  // namespace freehoi
