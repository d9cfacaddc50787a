// The order one training epoch visits its samples (`freehoi train`).
//
// Split.sampling_weight (systems/split/dataset_split.hpp) is N_train / (L * n_label) for a
// training sample of a label with n_label samples, L labels: drawing samples with probability
// proportional to it visits every 7-bit part-contact label equally often. With such weights an
// epoch is N draws with replacement, P(i) = w_i / sum(w); without them (a store without Split,
// a weight of 0, or every weight the same) it is a permutation of the N samples. Either way a
// pure function of the weights and the seed, so a step's batch is known ahead and a resumed
// run draws what the uninterrupted one did. Torch-free.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace freehoi {

// Whether `weights` (one per sample) call for weighted draws: every one positive and finite,
// and not all the same.
bool weighted_epochs(const std::vector<double>& weights);

// The positions (0 .. N-1, N = weights.size()) of one epoch, from `seed` (std::mt19937_64):
// N weighted draws when weighted_epochs(weights) and `use_weights`, else std::shuffle's
// permutation.
std::vector<std::size_t> epoch_positions(const std::vector<double>& weights, bool use_weights,
                                         std::uint64_t seed);

}  // namespace freehoi
