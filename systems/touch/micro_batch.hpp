// One training step's loss and gradients over fixed micro-batches, computed side by side.
// Includes torch/torch.h.
//
// At the paper's sizes one libtorch op on a batch of 32 does not keep two cores busy (its
// intra-op threads scale 1.3x from 1 to 2 here). A step therefore cuts its mini-batch of B
// samples, in order, into M = `parts` slices (the first B mod M one sample longer; M at most
// B) and computes each slice's loss and gradient as its own oneTBB task, its libtorch and
// OpenBLAS ops on one thread (intra_op_threads.hpp): as many cores as slices are used. The
// step's loss is
//   L = sum_k (B_k / B) L_k,
// the whole batch's loss up to rounding, since every TOUCH loss term is a mean over the batch's
// samples (touch_losses.hpp, touch_batch.hpp). Its gradient dL/dp, summed in slice order, is
// written to each parameter's grad (replacing what was there; zeroed where no slice reaches
// the parameter), ready for the optimiser's step.
//
// Random draws: with M > 1, slice k draws from its own generator (random_draws.hpp), seeded by
// a draw from the caller's generator before the tasks start. So with M > 1 the step's numbers
// follow from the seed and M, whatever the thread count and order. M = 1 runs on the calling
// thread with its generator and intra-op threads, as a plain forward and backward would (its
// last bits then depend on those threads).
#pragma once

#include <torch/torch.h>

#include <functional>
#include <vector>

#include "systems/touch/touch_batch.hpp"

namespace freehoi::touch {

// Samples [begin, end) of a batch (0 <= begin < end <= B): every per-sample tensor sliced, the
// text tokens with their offsets rebased, the scenes copied (their meshes shared, not owned).
TouchBatch slice_batch(const TouchBatch& batch, std::int64_t begin, std::int64_t end);

// A slice's loss: `total` (a scalar with a graph to the parameters) and the terms to report.
struct MicroBatchLoss {
  torch::Tensor total;
  std::vector<torch::Tensor> terms;
};
using MicroBatchLossFn = std::function<MicroBatchLoss(const TouchBatch&)>;

// L and its terms, each the (B_k / B)-weighted sum over the slices.
struct StepLoss {
  double total = 0;
  std::vector<double> terms;
};

// Sets the gradients of `parameters` (kept by the caller) for one step; `loss` is called once
// per slice, from several threads at once when M > 1, so it must not change shared state.
StepLoss micro_batch_step(const TouchBatch& batch, int parts,
                          const std::vector<torch::Tensor>& parameters,
                          const MicroBatchLossFn& loss);

}  // namespace freehoi::touch
