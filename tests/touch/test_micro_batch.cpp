// A training step over micro-batches (systems/touch/micro_batch.*) and the draws it routes
// (random_draws.*), with the attention they need (touch_model.hpp's Attention): the slices of a
// batch, the gradient of the whole batch from its slices, the same numbers whatever the threads,
// and Attention against libtorch's own MultiheadAttention.
#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <torch/torch.h>

#include "systems/touch/micro_batch.hpp"
#include "systems/touch/random_draws.hpp"
#include "systems/touch/touch_batch.hpp"
#include "systems/touch/touch_model.hpp"

namespace freehoi::touch {
namespace {

using torch::indexing::Slice;

TouchConfig small_config() {
  TouchConfig c;
  c.object_points = 40;
  c.hand_vertices = 30;
  c.text_dim = 16;
  c.hash_buckets = 64;
  c.point_width = 16;
  c.cvae_latent = 4;
  c.latent = 32;
  c.layers = 2;
  c.first_local_block = 1;
  c.feed_forward = 64;
  c.local_object = 8;
  c.local_hand = 4;
  c.diffusion_steps = 50;
  c.lambda_dmap = 0;  // no hand model here
  return c;
}

// B samples with captions of 1, 2, 3, ... tokens.
TouchBatch random_batch(int b, const TouchConfig& c) {
  TouchBatch x;
  x.object = torch::rand({b, c.object_points, 6});
  x.object_contact = (torch::rand({b, c.object_points}) > 0.7).to(torch::kFloat32);
  x.scale = torch::rand({b, 1}) * 0.1 + 0.05;
  x.hand_rest = torch::rand({b, c.hand_vertices, 3});
  x.hand_part_mask = (torch::rand({b, c.hand_vertices}) > 0.5).to(torch::kFloat32);
  x.hand_contact = (torch::rand({b, c.hand_vertices}) > 0.7).to(torch::kFloat32);
  x.x0 = torch::randn({b, kHandTokens, 3}) * 0.3;
  x.beta = torch::zeros({b, 10});
  x.centre = torch::rand({b, 3});
  std::vector<std::int64_t> offsets;
  std::int64_t n = 0;
  for (int i = 0; i < b; ++i) offsets.push_back(n), n += i + 1;
  x.ssc_tokens = torch::randint(0, c.hash_buckets, {n}, torch::kInt64);
  x.ssc_offsets = torch::tensor(offsets, torch::kInt64);
  x.dsc_tokens = torch::randint(0, c.hash_buckets, {n}, torch::kInt64);
  x.dsc_offsets = x.ssc_offsets.clone();
  return x;
}

std::vector<torch::Tensor> grads_of(const std::vector<torch::Tensor>& params) {
  std::vector<torch::Tensor> g;
  for (const auto& p : params) g.push_back(p.grad().clone());
  return g;
}

TEST(MicroBatch, SliceTakesTheSamplesAndRebasesTheTokens) {
  const TouchConfig c = small_config();
  torch::manual_seed(1);
  const TouchBatch x = random_batch(4, c);  // tokens 1 + 2 + 3 + 4: offsets 0, 1, 3, 6
  const TouchBatch s = slice_batch(x, 1, 3);
  EXPECT_TRUE(torch::equal(s.object, x.object.index({Slice(1, 3)})));
  EXPECT_TRUE(torch::equal(s.x0, x.x0.index({Slice(1, 3)})));
  EXPECT_TRUE(torch::equal(s.centre, x.centre.index({Slice(1, 3)})));
  EXPECT_TRUE(torch::equal(s.ssc_offsets, torch::tensor({0, 2}, torch::kInt64)));
  EXPECT_TRUE(torch::equal(s.ssc_tokens, x.ssc_tokens.index({Slice(1, 6)})));
  const TouchBatch last = slice_batch(x, 3, 4);  // to the end of the tokens
  EXPECT_TRUE(torch::equal(last.dsc_tokens, x.dsc_tokens.index({Slice(6, 10)})));
  EXPECT_FALSE(last.ssc_features.defined());
  EXPECT_THROW(slice_batch(x, 2, 2), std::invalid_argument);
  EXPECT_THROW(slice_batch(x, 0, 5), std::invalid_argument);
}

// A loss with no random draw (the diffusion in eval mode at fixed steps and x_t): the step's
// gradient from 2 or 3 slices equals the whole batch's.
TEST(MicroBatch, SlicesGiveTheWholeBatchsLossAndGradient) {
  const TouchConfig c = small_config();
  torch::manual_seed(2);
  TouchNet net(c);
  net->eval();
  const TouchBatch x = random_batch(5, c);
  const auto params = stage_parameters(*net, "diffusion");
  const auto loss = [&](const TouchBatch& b) -> MicroBatchLoss {
    DenoiserInputs in = denoiser_inputs(*net, b, b.object_contact, b.hand_contact);
    in.step = (b.scale.squeeze(1) * 1000).to(torch::kInt64) % c.diffusion_steps;  // per sample
    in.x_t = b.x0 * 0.5 + 0.1;
    auto err = (net->diffusion(in) - b.x0).pow(2);
    return {err.mean(), {err.mean(), b.scale.mean()}};
  };
  const StepLoss whole = micro_batch_step(x, 1, params, loss);
  const auto g1 = grads_of(params);
  EXPECT_NEAR(whole.terms[1], x.scale.mean().item<double>(), 1e-7);
  double g_norm = 0;
  for (const auto& g : g1) g_norm += g.pow(2).sum().item<double>();
  ASSERT_GT(g_norm, 0);
  for (int parts : {2, 3, 9}) {  // 9 > B: one sample a slice
    const StepLoss split = micro_batch_step(x, parts, params, loss);
    EXPECT_NEAR(split.total, whole.total, 1e-6 * whole.total) << parts;
    EXPECT_NEAR(split.terms[1], whole.terms[1], 1e-7) << parts;
    const auto g = grads_of(params);
    for (std::size_t i = 0; i < g.size(); ++i)
      EXPECT_LT((g[i] - g1[i]).abs().max().item<double>(),
                1e-5 * (1 + g1[i].abs().max().item<double>()))
          << parts << " parts, parameter " << i;
  }
  EXPECT_THROW(micro_batch_step(x, 0, params, loss), std::invalid_argument);
}

// The diffusion's training loss draws noise, steps, condition drops and dropout masks: with two
// slices on one thread or two, the same loss and the same gradient, bit for bit.
TEST(MicroBatch, TheSameNumbersWhateverTheThreads) {
  const TouchConfig c = small_config();
  const NoiseSchedule schedule(c.diffusion_steps);
  const HandModel unused_hand;  // lambda_dmap 0: the loss does not call the hand model
  std::vector<std::vector<torch::Tensor>> grads;
  std::vector<double> totals;
  for (int threads : {1, 2, 2}) {
    at::set_num_threads(threads);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                              static_cast<std::size_t>(threads));
    torch::manual_seed(3);
    TouchNet net(c);
    net->train();
    const TouchBatch x = random_batch(6, c);
    const auto params = stage_parameters(*net, "diffusion");
    const StepLoss l = micro_batch_step(x, 2, params, [&](const TouchBatch& b) -> MicroBatchLoss {
      auto d = diffusion_loss(*net, b, schedule, unused_hand);
      return {d.total, {d.diff}};
    });
    totals.push_back(l.total);
    grads.push_back(grads_of(params));
  }
  at::set_num_threads(1);
  for (std::size_t r = 1; r < grads.size(); ++r) {
    EXPECT_EQ(totals[r], totals[0]) << "run " << r;
    for (std::size_t i = 0; i < grads[0].size(); ++i)
      EXPECT_TRUE(torch::equal(grads[r][i], grads[0][i])) << "run " << r << ", parameter " << i;
  }
}

TEST(RandomDraws, AScopeDrawsFromItsGeneratorAndOutsideFromTheDefault) {
  const auto x = torch::zeros({4, 5});
  torch::manual_seed(7);
  const auto outside = draw_normal_like(x);
  torch::manual_seed(7);
  EXPECT_TRUE(torch::equal(outside, torch::randn_like(x)));  // as libtorch's own draw
  torch::manual_seed(7);
  const auto p = 0.3;
  const auto mine = draw_dropout(torch::ones({200, 50}), p, true);
  torch::manual_seed(7);
  EXPECT_TRUE(torch::equal(mine, torch::dropout(torch::ones({200, 50}), p, true)));
  const double kept = (mine > 0).to(torch::kFloat64).mean().item<double>();
  EXPECT_NEAR(kept, 1 - p, 0.02);
  EXPECT_NEAR(mine.max().item<double>(), 1 / (1 - p), 1e-6);
  EXPECT_TRUE(torch::equal(draw_dropout(x + 1, p, false), x + 1));

  torch::Tensor in_scope, again;
  {
    DrawScope scope(at::detail::createCPUGenerator(11));
    in_scope = draw_normal_like(x);
    auto i = draw_integers(0, 10, {100});
    EXPECT_GE(i.min().item<std::int64_t>(), 0);
    EXPECT_LT(i.max().item<std::int64_t>(), 10);
    EXPECT_EQ(i.scalar_type(), torch::kInt64);
  }
  {
    DrawScope scope(at::detail::createCPUGenerator(11));
    again = draw_normal_like(x);
  }
  EXPECT_TRUE(torch::equal(in_scope, again));
  auto gen = at::detail::createCPUGenerator(11);
  EXPECT_TRUE(torch::equal(in_scope, torch::randn({4, 5}, gen)));
  EXPECT_FALSE(draw_generator().has_value());  // the scopes are gone
}

TEST(Attention, EqualsLibtorchsMultiheadAttention) {
  torch::manual_seed(4);
  Attention mine(24, 4, 0.1);
  torch::nn::MultiheadAttention ref(torch::nn::MultiheadAttentionOptions(24, 4).dropout(0.1));
  {
    torch::NoGradGuard no_grad;
    ref->in_proj_weight.copy_(mine->in_proj_weight);
    ref->in_proj_bias.copy_(torch::randn({72}));
    mine->in_proj_bias.copy_(ref->in_proj_bias);
    ref->out_proj->weight.copy_(mine->out_proj->weight);
    ref->out_proj->bias.copy_(torch::randn({24}));
    mine->out_proj->bias.copy_(ref->out_proj->bias);
  }
  mine->eval();
  ref->eval();
  EXPECT_EQ(parameter_count(*mine), parameter_count(*ref));
  const auto q = torch::randn({3, 5, 24}), kv = torch::randn({3, 7, 24});
  const auto seq = [](const torch::Tensor& t) { return t.transpose(0, 1); };  // (L, B, E)
  const auto cross = std::get<0>(ref->forward(seq(q), seq(kv), seq(kv))).transpose(0, 1);
  EXPECT_LT((mine(q, kv) - cross).abs().max().item<float>(), 1e-5);
  const auto self = std::get<0>(ref->forward(seq(q), seq(q), seq(q))).transpose(0, 1);
  EXPECT_LT((mine(q, q) - self).abs().max().item<float>(), 1e-5);
  // Initialised as libtorch's: Xavier-uniform in_proj_weight within sqrt(6 / (E + 3E)), zero
  // biases.
  Attention fresh(24, 4, 0.1);
  EXPECT_LE(fresh->in_proj_weight.abs().max().item<double>(), std::sqrt(6.0 / (24 + 72)));
  EXPECT_EQ(fresh->in_proj_bias.abs().max().item<double>(), 0);
  EXPECT_THROW(Attention(24, 5, 0.1), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi::touch
