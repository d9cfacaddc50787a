// The TOUCH networks (paper §4, appendix) as libtorch modules. This header includes
// torch/torch.h: only the files of systems/touch/ and their tests include it.
//
// Shapes (B batch, N_O object points, N_H hand vertices, T text_dim, W point_width, D latent):
//   TextEncoder        tokens (sum of lengths,) int64 + offsets (B,) int64 -> (B, T)
//   TextProjection     (B, in) external features (Qwen-7B: 4096) -> (B, T): Linear, GELU, LayerNorm
//   TokenPooling       tokens (B, L, in) external token features (BERT / MPNet: 768), padding
//                      (B, L) bool (true: not a token) -> (B, T): a learned query q (1, in)
//                      attends over the tokens, MultiHeadAttention(q, tokens, tokens) with
//                      text_pool_heads heads, then Linear, GELU, LayerNorm
//   PointNet           (B, N, in) -> local (B, N, W), global (B, W) (max pooling)
//   ContactCvae        points (B, N, in), scale (B, 1) or none, text (B, T), contact (B, N)
//                      -> logits (B, N), mu and logvar (B, z)
//   DiffusionTransformer  x_t (B, 17, 3), step (B,) int64, object (B, N_O, 7) = xyz, normal,
//                      contact; hand (B, N_H, 4) = zero-pose xyz, contact; scale (B, 1);
//                      ssc, dsc (B, T); keep (B, 5) -> x^0 (B, 17, 3)
// Object coordinates are ObjectPoints' normalized ones; hand vertices are the model's rest
// vertices in metres divided by the object scale, so both are unitless.
//
// The global conditions and their keep column in `keep` (1 keeps, 0 drops: classifier-free
// dropout, drawn by the trainer with probability condition_drop):
//   0 F^O_glb, 1 F^H_glb, 2 s_O, 3 F^SSC, 4 F^DSC.
// Blocks [0, first_local_block): y_glb = [F^O_glb, F^H_glb, s_O, F^SSC, t], no local condition;
// blocks [first_local_block, layers): y_glb = [F^H_glb, s_O, F^DSC, t], y_loc = [F~^O_loc,
// F~^H_loc] (the Adaptive Feature Selector's N_loc^O + N_loc^H features).
// A block: x = LN(x) (1 + gamma(y_glb)) + beta(y_glb)  (FiLM)
//          x = x + Dropout(CrossAttention(LN(x), y_loc))   (local blocks only)
//          x = x + Dropout(SelfAttention(LN(x)))
//          x = x + Dropout(W2 Dropout(GELU(W1 LN(x))))
// bench/python/touch_reference.py is the same network in Python; tests/touch check the two
// give the same outputs from the same weights.
#pragma once

#include <torch/torch.h>

#include <tuple>

#include "systems/touch/touch_config.hpp"

namespace freehoi::touch {

struct TextEncoderImpl : torch::nn::Module {
  explicit TextEncoderImpl(const TouchConfig& config);
  torch::Tensor forward(const torch::Tensor& tokens, const torch::Tensor& offsets);
  torch::nn::EmbeddingBag table{nullptr};
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(TextEncoder);

struct TextProjectionImpl : torch::nn::Module {
  TextProjectionImpl(int in_features, const TouchConfig& config);
  torch::Tensor forward(const torch::Tensor& features);
  torch::nn::Linear linear{nullptr};
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(TextProjection);

struct TokenPoolingImpl : torch::nn::Module {
  TokenPoolingImpl(int in_features, const TouchConfig& config);
  torch::Tensor forward(const torch::Tensor& tokens, const torch::Tensor& padding);
  torch::Tensor query;
  torch::nn::MultiheadAttention attention{nullptr};
  torch::nn::Linear linear{nullptr};
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(TokenPooling);

struct PointNetImpl : torch::nn::Module {
  PointNetImpl(int in_channels, int width);
  std::tuple<torch::Tensor, torch::Tensor> forward(const torch::Tensor& points);
  torch::nn::Linear l1{nullptr}, l2{nullptr}, l3{nullptr};
};
TORCH_MODULE(PointNet);

struct ContactCvaeImpl : torch::nn::Module {
  ContactCvaeImpl(int in_channels, bool scale_input, const TouchConfig& config);
  // The conditioning: per-point features and the projected [global, s_O, text].
  std::tuple<torch::Tensor, torch::Tensor> condition(const torch::Tensor& points,
                                                     const torch::Tensor& scale,
                                                     const torch::Tensor& text);
  std::tuple<torch::Tensor, torch::Tensor> encode(const torch::Tensor& local,
                                                  const torch::Tensor& cond,
                                                  const torch::Tensor& contact);
  torch::Tensor decode(const torch::Tensor& local, const torch::Tensor& cond,
                       const torch::Tensor& z);
  // Training: z = mu + eps exp(logvar / 2), eps ~ N(0, I). Returns logits, mu, logvar.
  std::tuple<torch::Tensor, torch::Tensor, torch::Tensor> forward(const torch::Tensor& points,
                                                                  const torch::Tensor& scale,
                                                                  const torch::Tensor& text,
                                                                  const torch::Tensor& contact);
  bool scale_input;
  bool text_input;  // TouchConfig::dsc_condition: false conditions on zeros instead of the text
  int latent;
  PointNet pointnet{nullptr};
  torch::nn::Linear cond_proj{nullptr}, enc{nullptr}, enc_out{nullptr}, dec1{nullptr},
      dec2{nullptr};
};
TORCH_MODULE(ContactCvae);

// Multi-head attention over batch-first tokens, with the parameters of libtorch's
// MultiheadAttention (in_proj_weight (3E, E), in_proj_bias (3E), out_proj: E -> E) and its
// initialisation (Xavier-uniform in_proj_weight, zero biases):
//   Q = x_q W_q + b_q, K = x_kv W_k + b_k, V = x_kv W_v + b_v, each split into H heads of E / H,
//   A = Dropout(softmax(Q K^T / sqrt(E / H))), out = concat_h(A V) W_o + b_o.
// Written here rather than taken from torch::nn::MultiheadAttention because that draws its
// attention dropout from the process-wide generator with no way to pass another, and the
// micro-batches of a training step (micro_batch.hpp) need their own (random_draws.hpp).
struct AttentionImpl : torch::nn::Module {
  AttentionImpl(int embed, int heads, double dropout);
  // q (B, L_q, E), kv (B, L_kv, E) -> (B, L_q, E); self-attention when q and kv are one tensor.
  torch::Tensor forward(const torch::Tensor& q, const torch::Tensor& kv);
  int heads;
  double dropout;
  torch::Tensor in_proj_weight, in_proj_bias;
  torch::nn::Linear out_proj{nullptr};
};
TORCH_MODULE(Attention);

// Learned queries attending over per-point features and their contact value.
struct FeatureSelectorImpl : torch::nn::Module {
  FeatureSelectorImpl(int in_width, int count, const TouchConfig& config);
  torch::Tensor forward(const torch::Tensor& local, const torch::Tensor& contact);  // (B, count, D)
  torch::nn::Linear proj{nullptr};
  torch::Tensor queries;
  Attention attention{nullptr};
};
TORCH_MODULE(FeatureSelector);

struct DitBlockImpl : torch::nn::Module {
  DitBlockImpl(int cond_dim, bool local, const TouchConfig& config);
  torch::Tensor forward(torch::Tensor x, const torch::Tensor& y_glb, const torch::Tensor& y_loc);
  bool has_local;
  torch::nn::Linear film{nullptr};
  torch::nn::LayerNorm ln1{nullptr}, ln2{nullptr}, ln3{nullptr}, ln4{nullptr};
  Attention cross{nullptr}, self{nullptr};
  torch::nn::Linear ff1{nullptr}, ff2{nullptr};
  double dropout;  // drawn through random_draws.hpp
};
TORCH_MODULE(DitBlock);

struct DenoiserInputs {
  torch::Tensor x_t, step, object, hand, scale, ssc, dsc, keep;
};

// The conditioning of the denoiser, which does not change over the diffusion steps: computed
// once per sample in generation. y_first / y_second: the global conditions without t.
struct DenoiserConditions {
  torch::Tensor y_first, y_second, y_loc;
};

struct DiffusionTransformerImpl : torch::nn::Module {
  explicit DiffusionTransformerImpl(const TouchConfig& config);
  torch::Tensor forward(const DenoiserInputs& in);  // denoise(in.x_t, in.step, conditions(in))
  DenoiserConditions conditions(const DenoiserInputs& in);  // uses all but x_t and step
  torch::Tensor denoise(const torch::Tensor& x_t, const torch::Tensor& step,
                        const DenoiserConditions& cond);
  torch::Tensor step_embedding(const torch::Tensor& step) const;  // (B, D) sinusoidal
  TouchConfig config;
  PointNet object_net{nullptr}, hand_net{nullptr};
  FeatureSelector select_object{nullptr}, select_hand{nullptr};
  torch::nn::Linear token_in{nullptr}, time1{nullptr}, time2{nullptr};
  torch::Tensor position;
  torch::nn::ModuleList blocks{nullptr};
  torch::nn::LayerNorm out_norm{nullptr};
  torch::nn::Linear token_out{nullptr};
};
TORCH_MODULE(DiffusionTransformer);

// Classifier-free guidance on the text (Ho and Salimans 2022), for one denoising step:
//   x^0 = x^0_u + w (x^0_c - x^0_u)
// with x^0_c denoised under `cond` and x^0_u under `uncond`, the conditions of without_text(in).
// w = 1 gives x^0_c alone (uncond is not evaluated), w = 0 x^0_u alone, w > 1 pushes the sample
// further towards what the text asks. The trainer's condition dropout (condition_drop) is what
// teaches the denoiser the text-dropped case.
torch::Tensor guided_x0(DiffusionTransformerImpl& net, const torch::Tensor& x_t,
                        const torch::Tensor& step, const DenoiserConditions& cond,
                        const DenoiserConditions& uncond, double w);
// `in` with the text conditions dropped: keep columns 3 (F^SSC) and 4 (F^DSC) zero.
DenoiserInputs without_text(DenoiserInputs in);

// The whole model: the shared text encoder, the two contact CVAEs, the diffusion transformer
// and the refiner (the same architecture, trained after it with it frozen). With
// config.external_text_dim > 0 the captions' features come from outside through
// `text_projection`, or `text_pooling` when they are per token (external_text_tokens; each
// registered only then); the built-in encoder stays, unused.
struct TouchNetImpl : torch::nn::Module {
  explicit TouchNetImpl(const TouchConfig& config);
  // F_text (B, T) of caption features from outside: (B, L, D) tokens with their padding (B, L)
  // bool through text_pooling, or (B, D) vectors (padding undefined) through text_projection.
  torch::Tensor outside_text(const torch::Tensor& features, const torch::Tensor& padding);
  TouchConfig config;
  TextEncoder text{nullptr};
  TextProjection text_projection{nullptr};
  TokenPooling text_pooling{nullptr};
  ContactCvae object_cvae{nullptr}, hand_cvae{nullptr};
  DiffusionTransformer diffusion{nullptr}, refiner{nullptr};
};
TORCH_MODULE(TouchNet);

std::int64_t parameter_count(const torch::nn::Module& module);

}  // namespace freehoi::touch
