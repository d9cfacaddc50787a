#include "systems/touch/touch_model.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "systems/touch/random_draws.hpp"

namespace freehoi::touch {
namespace F = torch::nn::functional;
using torch::nn::Linear;
using torch::nn::LinearOptions;

namespace {

Attention attention(const TouchConfig& c) { return Attention(c.latent, c.heads, c.dropout); }

torch::nn::LayerNorm layer_norm(int width) {
  return torch::nn::LayerNorm(torch::nn::LayerNormOptions({width}));
}

}  // namespace

AttentionImpl::AttentionImpl(int embed, int h, double p) : heads(h), dropout(p) {
  if (h < 1 || embed % h != 0)
    throw std::invalid_argument("Attention: " + std::to_string(h) + " heads do not divide " +
                                std::to_string(embed) + " features");
  // libtorch's order: the output projection's default initialisation, then the input's.
  in_proj_weight = register_parameter("in_proj_weight", torch::empty({3 * embed, embed}));
  in_proj_bias = register_parameter("in_proj_bias", torch::empty({3 * embed}));
  out_proj = register_module("out_proj", Linear(embed, embed));
  torch::NoGradGuard no_grad;
  torch::nn::init::xavier_uniform_(in_proj_weight);
  in_proj_bias.zero_();
  out_proj->bias.zero_();
}

torch::Tensor AttentionImpl::forward(const torch::Tensor& q, const torch::Tensor& kv) {
  const auto b = q.size(0), lq = q.size(1), lk = kv.size(1), e = q.size(2), d = e / heads;
  torch::Tensor qp, kp, vp;
  if (q.is_same(kv)) {
    auto qkv = F::linear(q, in_proj_weight, in_proj_bias).chunk(3, -1);
    qp = qkv[0], kp = qkv[1], vp = qkv[2];
  } else {
    qp = F::linear(q, in_proj_weight.slice(0, 0, e), in_proj_bias.slice(0, 0, e));
    auto kv2 = F::linear(kv, in_proj_weight.slice(0, e), in_proj_bias.slice(0, e)).chunk(2, -1);
    kp = kv2[0], vp = kv2[1];
  }
  const auto heads_of = [&](const torch::Tensor& x, std::int64_t l) {
    return x.reshape({b, l, heads, d}).transpose(1, 2);  // (B, H, L, d)
  };
  auto a = torch::softmax(torch::matmul(heads_of(qp * (1 / std::sqrt(static_cast<double>(d))), lq),
                                        heads_of(kp, lk).transpose(-2, -1)),
                          -1);
  a = draw_dropout(a, dropout, is_training());
  return out_proj(torch::matmul(a, heads_of(vp, lk)).transpose(1, 2).reshape({b, lq, e}));
}

TextEncoderImpl::TextEncoderImpl(const TouchConfig& c) {
  table = register_module(
      "table", torch::nn::EmbeddingBag(
                   torch::nn::EmbeddingBagOptions(c.hash_buckets, c.text_dim).mode(torch::kMean)));
  norm = register_module("norm", layer_norm(c.text_dim));
}

torch::Tensor TextEncoderImpl::forward(const torch::Tensor& tokens, const torch::Tensor& offsets) {
  return norm(table(tokens, offsets));
}

TextProjectionImpl::TextProjectionImpl(int in_features, const TouchConfig& c) {
  linear = register_module("linear", Linear(in_features, c.text_dim));
  norm = register_module("norm", layer_norm(c.text_dim));
}

torch::Tensor TextProjectionImpl::forward(const torch::Tensor& features) {
  return norm(F::gelu(linear(features)));
}

TokenPoolingImpl::TokenPoolingImpl(int in_features, const TouchConfig& c) {
  if (c.text_pool_heads < 1 || in_features % c.text_pool_heads != 0)
    throw std::invalid_argument("TokenPooling: text_pool_heads " +
                                std::to_string(c.text_pool_heads) + " does not divide the " +
                                std::to_string(in_features) + " token features");
  query = register_parameter("query", torch::zeros({1, 1, in_features}));
  attention = register_module(
      "attention", torch::nn::MultiheadAttention(
                       torch::nn::MultiheadAttentionOptions(in_features, c.text_pool_heads)));
  linear = register_module("linear", Linear(in_features, c.text_dim));
  norm = register_module("norm", layer_norm(c.text_dim));
}

torch::Tensor TokenPoolingImpl::forward(const torch::Tensor& tokens, const torch::Tensor& padding) {
  auto q = query.expand({1, tokens.size(0), query.size(2)});
  auto kv = tokens.transpose(0, 1);  // (L, B, in): libtorch 1.13's attention is sequence-first
  auto pooled = std::get<0>(attention(q, kv, kv, padding, /*need_weights=*/false))[0];
  return norm(F::gelu(linear(pooled)));
}

PointNetImpl::PointNetImpl(int in_channels, int width) {
  l1 = register_module("l1", Linear(in_channels, 64));
  l2 = register_module("l2", Linear(64, 128));
  l3 = register_module("l3", Linear(128, width));
}

std::tuple<torch::Tensor, torch::Tensor> PointNetImpl::forward(const torch::Tensor& points) {
  auto local = l3(torch::relu(l2(torch::relu(l1(points)))));
  auto global = std::get<0>(local.max(1));
  return {local, global};
}

ContactCvaeImpl::ContactCvaeImpl(int in_channels, bool scale, const TouchConfig& c)
    : scale_input(scale), text_input(c.dsc_condition), latent(c.cvae_latent) {
  const int w = c.point_width;
  pointnet = register_module("pointnet", PointNet(in_channels, w));
  cond_proj = register_module("cond_proj", Linear(w + (scale ? 1 : 0) + c.text_dim, w));
  enc = register_module("enc", Linear(w + 1, w));
  enc_out = register_module("enc_out", Linear(2 * w, 2 * c.cvae_latent));
  dec1 = register_module("dec1", Linear(2 * w + c.cvae_latent, 128));
  dec2 = register_module("dec2", Linear(128, 1));
}

std::tuple<torch::Tensor, torch::Tensor> ContactCvaeImpl::condition(const torch::Tensor& points,
                                                                    const torch::Tensor& scale,
                                                                    const torch::Tensor& text) {
  auto [local, global] = pointnet(points);
  std::vector<torch::Tensor> parts{global};
  if (scale_input) parts.push_back(scale);
  parts.push_back(text_input ? text : torch::zeros_like(text));  // w/o T_DSC: no text
  return {local, torch::relu(cond_proj(torch::cat(parts, 1)))};
}

std::tuple<torch::Tensor, torch::Tensor> ContactCvaeImpl::encode(const torch::Tensor& local,
                                                                 const torch::Tensor& cond,
                                                                 const torch::Tensor& contact) {
  // enc(cat(local, contact)), computed without the (B, N, w + 1) concatenation: the linear
  // layer split by its input columns, local through the first w, the contact bit times the
  // last. The same function and parameters; the largest tensor of the step (B x N x w floats
  // per copy) is not made twice (one cvae step at batch 32 on one thread: docs/touch.md).
  const auto w = local.size(-1);
  const torch::Tensor& W = enc->weight;  // (w, w + 1)
  auto h = torch::relu(torch::addcmul(F::linear(local, W.narrow(1, 0, w), enc->bias),
                                      contact.unsqueeze(-1), W.select(1, w)));
  auto pooled = std::get<0>(h.max(1));
  auto out = enc_out(torch::cat({pooled, cond}, 1));
  auto parts = out.chunk(2, 1);
  return {parts[0], parts[1]};
}

torch::Tensor ContactCvaeImpl::decode(const torch::Tensor& local, const torch::Tensor& cond,
                                      const torch::Tensor& z) {
  // dec1(cat(local, cond, z) per point), with cond and z (the same for every point of a sample)
  // through their columns of dec1 once per sample instead of once per point: no (B, N, 2w + L)
  // concatenation. The same function and parameters.
  const auto w = local.size(-1), wc = cond.size(-1);
  const torch::Tensor& W = dec1->weight;  // (128, w + wc + L)
  auto per_sample = F::linear(cond, W.narrow(1, w, wc), dec1->bias) +
                    F::linear(z, W.narrow(1, w + wc, z.size(-1)));
  auto h = torch::relu(F::linear(local, W.narrow(1, 0, w)) + per_sample.unsqueeze(1));
  return dec2(h).squeeze(-1);
}

std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> ContactCvaeImpl::forward(
    const torch::Tensor& points, const torch::Tensor& scale, const torch::Tensor& text,
    const torch::Tensor& contact) {
  auto [local, cond] = condition(points, scale, text);
  auto [mu, logvar] = encode(local, cond, contact);
  auto z = mu + draw_normal_like(mu) * torch::exp(0.5 * logvar);
  return {decode(local, cond, z), mu, logvar};
}

FeatureSelectorImpl::FeatureSelectorImpl(int in_width, int count, const TouchConfig& c) {
  proj = register_module("proj", Linear(in_width + 1, c.latent));
  queries = register_parameter("queries", torch::randn({count, c.latent}) * 0.02);
  attention = register_module("attention", freehoi::touch::attention(c));
}

torch::Tensor FeatureSelectorImpl::forward(const torch::Tensor& local,
                                           const torch::Tensor& contact) {
  auto kv = proj(torch::cat({local, contact.unsqueeze(-1)}, -1));
  auto q = queries.unsqueeze(0).expand({local.size(0), -1, -1});
  return attention(q, kv);
}

DitBlockImpl::DitBlockImpl(int cond_dim, bool local, const TouchConfig& c) : has_local(local) {
  film = register_module("film", Linear(cond_dim, 2 * c.latent));
  ln1 = register_module("ln1", layer_norm(c.latent));
  if (local) {
    ln2 = register_module("ln2", layer_norm(c.latent));
    cross = register_module("cross", attention(c));
  }
  ln3 = register_module("ln3", layer_norm(c.latent));
  self = register_module("self", attention(c));
  ln4 = register_module("ln4", layer_norm(c.latent));
  ff1 = register_module("ff1", Linear(c.latent, c.feed_forward));
  ff2 = register_module("ff2", Linear(c.feed_forward, c.latent));
  dropout = c.dropout;
}

torch::Tensor DitBlockImpl::forward(torch::Tensor x, const torch::Tensor& y_glb,
                                    const torch::Tensor& y_loc) {
  auto gb = film(y_glb).unsqueeze(1).chunk(2, -1);
  x = ln1(x) * (1 + gb[0]) + gb[1];
  const bool t = is_training();
  if (has_local) x = x + draw_dropout(cross(ln2(x), y_loc), dropout, t);
  auto h = ln3(x);
  x = x + draw_dropout(self(h, h), dropout, t);
  return x + draw_dropout(ff2(draw_dropout(F::gelu(ff1(ln4(x))), dropout, t)), dropout, t);
}

DiffusionTransformerImpl::DiffusionTransformerImpl(const TouchConfig& c) : config(c) {
  if (c.first_local_block < 0 || c.first_local_block > c.layers)
    throw std::invalid_argument("TouchConfig: first_local_block must lie in [0, layers]");
  if (c.latent % c.heads != 0 || c.latent % 2 != 0)
    throw std::invalid_argument("TouchConfig: latent must be even and divisible by heads");
  const int w = c.point_width, d = c.latent, t = c.text_dim;
  object_net = register_module("object_net", PointNet(7, w));
  hand_net = register_module("hand_net", PointNet(4, w));
  select_object = register_module("select_object", FeatureSelector(w, c.local_object, c));
  select_hand = register_module("select_hand", FeatureSelector(w, c.local_hand, c));
  token_in = register_module("token_in", Linear(3, d));
  position = register_parameter("position", torch::randn({kHandTokens, d}) * 0.02);
  time1 = register_module("time1", Linear(d, d));
  time2 = register_module("time2", Linear(d, d));
  blocks = register_module("blocks", torch::nn::ModuleList());
  for (int i = 0; i < c.layers; ++i) {
    const bool local = i >= c.first_local_block;
    const int cond_dim = local ? w + 1 + t + d : 2 * w + 1 + t + d;
    blocks->push_back(DitBlock(cond_dim, local, c));
  }
  out_norm = register_module("out_norm", layer_norm(d));
  token_out = register_module("token_out", Linear(d, 3));
}

torch::Tensor DiffusionTransformerImpl::step_embedding(const torch::Tensor& step) const {
  const int half = config.latent / 2;
  auto freqs = torch::exp(torch::arange(half, torch::kFloat32) * (-std::log(10000.0) / half));
  auto args = step.to(torch::kFloat32).unsqueeze(1) * freqs.unsqueeze(0);
  return torch::cat({torch::cos(args), torch::sin(args)}, 1);
}

DenoiserConditions DiffusionTransformerImpl::conditions(const DenoiserInputs& in) {
  using torch::indexing::Slice;
  torch::Tensor object = in.object, hand = in.hand;
  if (!config.contact_guidance) {  // w/o hoc: the contact channels zero
    object = object.clone(), hand = hand.clone();
    object.index_put_({Slice(), Slice(), 6}, 0.0);
    hand.index_put_({Slice(), Slice(), 3}, 0.0);
  }
  auto obj_contact = object.index({Slice(), Slice(), 6});
  auto hand_contact = hand.index({Slice(), Slice(), 3});
  auto [obj_local, obj_global] = object_net(object);
  auto [hand_local, hand_global] = hand_net(hand);
  const auto keep = [&](int column) { return in.keep.index({Slice(), Slice(column, column + 1)}); };
  auto f_obj = obj_global * keep(0);
  auto f_hand = hand_global * keep(1);
  auto s = in.scale * keep(2);
  DenoiserConditions c;
  const double ssc_on = config.ssc_condition ? 1 : 0, dsc_on = config.dsc_condition ? 1 : 0;
  c.y_first = torch::cat({f_obj, f_hand, s, in.ssc * keep(3) * ssc_on}, 1);
  c.y_second = torch::cat({f_hand, s, in.dsc * keep(4) * dsc_on}, 1);
  c.y_loc =
      torch::cat({select_object(obj_local, obj_contact), select_hand(hand_local, hand_contact)}, 1);
  return c;
}

torch::Tensor DiffusionTransformerImpl::denoise(const torch::Tensor& x_t, const torch::Tensor& step,
                                                const DenoiserConditions& c) {
  auto t = time2(F::gelu(time1(step_embedding(step))));
  auto y_first = torch::cat({c.y_first, t}, 1);
  auto y_second = torch::cat({c.y_second, t}, 1);
  auto x = token_in(x_t) + position.unsqueeze(0);
  for (std::size_t i = 0; i < blocks->size(); ++i) {
    auto block = blocks->ptr<DitBlockImpl>(i);
    x = block->forward(x, block->has_local ? y_second : y_first, c.y_loc);
  }
  return token_out(out_norm(x));
}

torch::Tensor DiffusionTransformerImpl::forward(const DenoiserInputs& in) {
  return denoise(in.x_t, in.step, conditions(in));
}

TouchNetImpl::TouchNetImpl(const TouchConfig& c) : config(c) {
  text = register_module("text", TextEncoder(c));
  if (c.external_text_dim > 0 && c.external_text_tokens)
    text_pooling = register_module("text_pooling", TokenPooling(c.external_text_dim, c));
  else if (c.external_text_dim > 0)
    text_projection = register_module("text_projection", TextProjection(c.external_text_dim, c));
  object_cvae = register_module("object_cvae", ContactCvae(6, true, c));
  hand_cvae = register_module("hand_cvae", ContactCvae(4, false, c));
  diffusion = register_module("diffusion", DiffusionTransformer(c));
  refiner = register_module("refiner", DiffusionTransformer(c));
}

torch::Tensor TouchNetImpl::outside_text(const torch::Tensor& features,
                                         const torch::Tensor& padding) {
  if (text_pooling) return text_pooling(features, padding);
  if (text_projection) return text_projection(features);
  throw std::logic_error("TouchNet: this model takes no text features from outside");
}

std::int64_t parameter_count(const torch::nn::Module& module) {
  std::int64_t n = 0;
  for (const auto& p : module.parameters()) n += p.numel();
  return n;
}

torch::Tensor guided_x0(DiffusionTransformerImpl& net, const torch::Tensor& x_t,
                        const torch::Tensor& step, const DenoiserConditions& cond,
                        const DenoiserConditions& uncond, double w) {
  if (w == 1) return net.denoise(x_t, step, cond);
  auto u = net.denoise(x_t, step, uncond);
  if (w == 0) return u;
  return u + w * (net.denoise(x_t, step, cond) - u);
}

DenoiserInputs without_text(DenoiserInputs in) {
  in.keep = in.keep.clone();
  in.keep.index_put_({torch::indexing::Slice(), torch::indexing::Slice(3, 5)}, 0.0);
  return in;
}

}  // namespace freehoi::touch
