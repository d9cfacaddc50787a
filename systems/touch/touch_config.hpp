// The sizes of TOUCH (paper §4 and its appendix), in one place. Torch-free: the CLI, the store
// code and the tests read it without libtorch's headers.
//
// Defaults are the paper's: latent 512, 8 transformer blocks of 4 heads with a 1024-wide GELU
// feed-forward and dropout 0.1, N_O = 3000 object points, N_loc^O = 128 and N_loc^H = 64 local
// contact features kept by the Adaptive Feature Selector, blocks 0-3 without and 4-7 with the
// local condition, each global condition dropped with probability 0.1 in training. The open
// choices the paper leaves (PointNet widths, CVAE latent size, the hashed text vocabulary, the
// number of diffusion steps and the noise schedule) are documented in docs/touch.md.
#pragma once

#include <cstdint>

namespace freehoi {

struct TouchConfig {
  // Inputs.
  int object_points = 3000;  // N_O
  int hand_vertices = 0;     // N_H, from the hand model (never assumed to be MANO's 778)

  // Text features (built-in encoder: hashed words and word bigrams into a learned table).
  int text_dim = 512;
  int hash_buckets = 8192;
  // Text features computed outside instead (a feature file, systems/data/feature_file.hpp: one
  // D-dimensional vector per caption, e.g. Qwen-7B's 4096): D, projected to text_dim by
  // TextProjection (Linear, GELU, LayerNorm). 0: the built-in encoder.
  int external_text_dim = 0;
  // The features from outside are per token (BERT / MPNet's 768-d hidden states, a feature file
  // of (N, L, D) with lengths): TokenPooling (a learned query attending over the tokens with
  // text_pool_heads heads, then Linear, GELU, LayerNorm) makes one text_dim vector per caption.
  bool external_text_tokens = false;
  int text_pool_heads = 8;  // must divide external_text_dim

  // PointNet (shared per-point MLP 64-128-width, max pooling) and the contact CVAEs.
  int point_width = 256;
  int cvae_latent = 64;     // z
  double kl_weight = 0.01;  // beta of L_contact = L_focal + L_dice + beta L_KL

  // The multi-level diffusion transformer.
  int latent = 512;
  int layers = 8;
  int heads = 4;
  int feed_forward = 1024;
  double dropout = 0.1;
  int local_object = 128;     // N_loc^O
  int local_hand = 64;        // N_loc^H
  int first_local_block = 4;  // blocks [0, 4) global only; [4, layers) global + local
  double condition_drop = 0.1;
  int diffusion_steps = 100;  // T of the cosine schedule (documented choice)

  // Loss weights of the diffusion stage (L_total = lambda_simple L_diff + lambda_global
  // (|r^ - r| + |T^ - T|) + lambda_dmap |d^_map - d_map|).
  double lambda_simple = 1.0;
  double lambda_global = 0.1;
  double lambda_dmap = 0.1;

  // Loss weights of the refiner stage (the paper's loss-weight table, "Refiner Network"):
  // L = refiner_simple |x_ref - x0|^2 + refiner_global (|r^ - r| + |T^ - T|)
  //     + refiner_physics L_refiner, with
  // L_refiner = refiner_pene L_pen + refiner_contact L_contact + refiner_cycle L_cyc
  // + refiner_self L_self + refiner_anatomy L_anatomy (refinement_loss.hpp, metres).
  // refiner_physics is ours, not the paper's (1 reads its table literally): the paper does not
  // give its losses' units, and with ours (mean squared metres, L1 metres) at 1 the physical
  // term dominated and neither it nor the accuracy fell on the tests' tiny set (docs/touch.md).
  double refiner_simple = 5.0;
  double refiner_global = 0.1;
  double refiner_physics = 0.1;
  double refiner_pene = 100.0;
  double refiner_contact = 100.0;
  double refiner_cycle = 10.0;
  double refiner_self = 10000.0;
  double refiner_anatomy = 0.1;

  // Ablations (the paper's ablation rows; `train --ablate`): each false takes one input away
  // from the model, in training and in generation alike.
  bool contact_guidance = true;  // false (w/o hoc): the denoiser sees no contact maps
  bool ssc_condition = true;     // false (w/o T_SSC): no F^SSC in any block's condition
  bool dsc_condition = true;     // false (w/o T_DSC): no F^DSC, in the denoiser nor the CVAEs

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("object_points", s.object_points, "N_O");
    v("hand_vertices", s.hand_vertices,
      "N_H, from the hand model (never assumed to be MANO's 778)");
    v("text_dim", s.text_dim, "text feature width");
    v("hash_buckets", s.hash_buckets, "the built-in encoder's hashed vocabulary");
    v("external_text_dim", s.external_text_dim,
      "D of text features from outside; 0 = built-in encoder");
    v("external_text_tokens", s.external_text_tokens,
      "the outside features are per token (pooled by attention)");
    v("text_pool_heads", s.text_pool_heads, "must divide external_text_dim");
    v("point_width", s.point_width, "PointNet's width");
    v("cvae_latent", s.cvae_latent, "z");
    v("kl_weight", s.kl_weight, "beta of L_contact = L_focal + L_dice + beta L_KL");
    v("latent", s.latent, "transformer width");
    v("layers", s.layers, "transformer blocks");
    v("heads", s.heads, "attention heads");
    v("feed_forward", s.feed_forward, "transformer feed-forward width");
    v("dropout", s.dropout, "transformer dropout");
    v("local_object", s.local_object, "N_loc^O");
    v("local_hand", s.local_hand, "N_loc^H");
    v("first_local_block", s.first_local_block,
      "blocks [0, 4) global only; [4, layers) global + local");
    v("condition_drop", s.condition_drop, "probability a global condition is dropped in training");
    v("diffusion_steps", s.diffusion_steps, "T of the cosine schedule (documented choice)");
    v("lambda_simple", s.lambda_simple, "diffusion stage: L_diff's weight");
    v("lambda_global", s.lambda_global,
      "diffusion stage: global rotation and translation terms' weight");
    v("lambda_dmap", s.lambda_dmap, "diffusion stage: |d_map| term's weight");
    v("refiner_simple", s.refiner_simple, "refiner stage: |x_ref - x0|^2's weight");
    v("refiner_global", s.refiner_global, "refiner stage: global terms' weight");
    v("refiner_physics", s.refiner_physics,
      "L_refiner's weight in the refiner's loss (ours: the paper's reads 1)");
    v("refiner_pene", s.refiner_pene, "L_refiner's penetration weight");
    v("refiner_contact", s.refiner_contact, "L_refiner's contact weight");
    v("refiner_cycle", s.refiner_cycle, "L_refiner's L_cyc weight");
    v("refiner_self", s.refiner_self, "L_refiner's self-penetration weight");
    v("refiner_anatomy", s.refiner_anatomy, "L_refiner's anatomy weight");
    v("contact_guidance", s.contact_guidance,
      "the denoiser sees the contact maps (false: the w/o hoc ablation)");
    v("ssc_condition", s.ssc_condition, "F^SSC conditions the denoiser (false: w/o T_SSC)");
    v("dsc_condition", s.dsc_condition,
      "F^DSC conditions the denoiser and the contact CVAEs (false: w/o T_DSC)");
  }
};

// The hand tokens the transformer denoises: the 15 joint rotations (axis-angle, radians),
// the global rotation (axis-angle, radians) and the translation of the hand relative to the
// object centre divided by the object scale s_O (unitless): 17 tokens of 3 values.
constexpr int kHandTokens = 17;
constexpr int kGlobalRotToken = 15;
constexpr int kTranslToken = 16;

}  // namespace freehoi
