#include "systems/touch/micro_batch.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "systems/touch/intra_op_threads.hpp"
#include "systems/touch/random_draws.hpp"

namespace freehoi::touch {
namespace {

using torch::indexing::Slice;

torch::Tensor rows(const torch::Tensor& t, std::int64_t begin, std::int64_t end) {
  return t.defined() ? t.index({Slice(begin, end)}) : t;
}

// Tokens of samples [begin, end) and their offsets from 0 (EmbeddingBag's layout).
void slice_tokens(const torch::Tensor& tokens, const torch::Tensor& offsets, std::int64_t begin,
                  std::int64_t end, torch::Tensor& out_tokens, torch::Tensor& out_offsets) {
  if (!tokens.defined() || !offsets.defined()) return;
  const auto b = offsets.size(0);
  const std::int64_t first = offsets[begin].item<std::int64_t>();
  const std::int64_t last = end < b ? offsets[end].item<std::int64_t>() : tokens.size(0);
  out_tokens = tokens.index({Slice(first, last)});
  out_offsets = offsets.index({Slice(begin, end)}) - first;
}

}  // namespace

TouchBatch slice_batch(const TouchBatch& batch, std::int64_t begin, std::int64_t end) {
  const auto b = batch.x0.size(0);
  if (begin < 0 || end > b || begin >= end)
    throw std::invalid_argument("slice_batch: samples [" + std::to_string(begin) + ", " +
                                std::to_string(end) + ") of a batch of " + std::to_string(b));
  TouchBatch s;
  for (auto [from, to] : {std::pair{&batch.object, &s.object},
                          {&batch.object_contact, &s.object_contact},
                          {&batch.scale, &s.scale},
                          {&batch.hand_rest, &s.hand_rest},
                          {&batch.hand_part_mask, &s.hand_part_mask},
                          {&batch.hand_contact, &s.hand_contact},
                          {&batch.x0, &s.x0},
                          {&batch.beta, &s.beta},
                          {&batch.ssc_features, &s.ssc_features},
                          {&batch.dsc_features, &s.dsc_features},
                          {&batch.ssc_padding, &s.ssc_padding},
                          {&batch.dsc_padding, &s.dsc_padding},
                          {&batch.centre, &s.centre}})
    *to = rows(*from, begin, end);
  slice_tokens(batch.ssc_tokens, batch.ssc_offsets, begin, end, s.ssc_tokens, s.ssc_offsets);
  slice_tokens(batch.dsc_tokens, batch.dsc_offsets, begin, end, s.dsc_tokens, s.dsc_offsets);
  if (!batch.scenes.empty())
    s.scenes.assign(batch.scenes.begin() + begin, batch.scenes.begin() + end);
  return s;
}

StepLoss micro_batch_step(const TouchBatch& batch, int parts,
                          const std::vector<torch::Tensor>& parameters,
                          const MicroBatchLossFn& loss) {
  const auto b = batch.x0.size(0);
  if (b < 1) throw std::invalid_argument("micro_batch_step: an empty batch");
  if (parts < 1)
    throw std::invalid_argument("micro_batch_step: parts must be >= 1, not " +
                                std::to_string(parts));
  const int m = static_cast<int>(std::min<std::int64_t>(parts, b));
  std::vector<std::int64_t> begin(static_cast<std::size_t>(m) + 1, 0);
  for (int k = 0; k < m; ++k) begin[k + 1] = begin[k] + b / m + (k < b % m ? 1 : 0);

  struct Part {
    std::vector<torch::Tensor> grads;
    double total = 0;
    std::vector<double> terms;
  };
  std::vector<Part> out(static_cast<std::size_t>(m));
  const auto run_part = [&](int k, const TouchBatch& slice) {
    const double w = static_cast<double>(begin[k + 1] - begin[k]) / static_cast<double>(b);
    MicroBatchLoss l = loss(slice);
    Part& p = out[static_cast<std::size_t>(k)];
    p.grads = torch::autograd::grad({l.total * w}, parameters, {}, /*retain_graph=*/false,
                                    /*create_graph=*/false, /*allow_unused=*/true);
    p.total = w * l.total.item<double>();
    for (const torch::Tensor& t : l.terms) p.terms.push_back(w * t.item<double>());
  };
  if (m == 1) {
    run_part(0, batch);  // the batch itself: no copy
  } else {
    const auto seeds = draw_integers(0, std::numeric_limits<std::int64_t>::max(), {m});
    tbb::parallel_for(
        0, m,
        [&](int k) {
          IntraOpThreads one_thread(1);
          DrawScope draws(at::detail::createCPUGenerator(
              static_cast<std::uint64_t>(seeds[k].item<std::int64_t>())));
          run_part(k, slice_batch(batch, begin[k], begin[k + 1]));
        },
        tbb::simple_partitioner());
  }

  StepLoss step;
  step.terms.assign(out[0].terms.size(), 0.0);
  for (const Part& p : out) {
    step.total += p.total;
    for (std::size_t i = 0; i < p.terms.size() && i < step.terms.size(); ++i)
      step.terms[i] += p.terms[i];
  }
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < parameters.size(); ++i) {
    torch::Tensor g;
    for (const Part& p : out)
      if (p.grads[i].defined()) g = g.defined() ? g + p.grads[i] : p.grads[i];
    torch::Tensor param = parameters[i];
    if (g.defined()) {
      if (param.grad().defined())
        param.mutable_grad().copy_(g);
      else
        param.mutable_grad() = g.clone();
    } else if (param.grad().defined()) {
      param.mutable_grad().zero_();
    }
  }
  return step;
}

}  // namespace freehoi::touch
