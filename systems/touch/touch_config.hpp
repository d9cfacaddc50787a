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
  double lambda_simple = 1.0, lambda_global = 0.1, lambda_dmap = 0.1;

  // Loss weights of the refiner stage (the paper's loss-weight table, "Refiner Network"):
  // L = refiner_simple |x_ref - x0|^2 + refiner_global (|r^ - r| + |T^ - T|)
  //     + refiner_physics L_refiner, with
  // L_refiner = refiner_pene L_pen + refiner_contact L_contact + refiner_cycle L_cyc
  // + refiner_self L_self + refiner_anatomy L_anatomy (refinement_loss.hpp, metres).
  // refiner_physics is ours, not the paper's (1 reads its table literally): the paper does not
  // give its losses' units, and with ours (mean squared metres, L1 metres) at 1 the physical
  // term dominated and neither it nor the accuracy fell on the tests' tiny set (docs/touch.md).
  double refiner_simple = 5.0, refiner_global = 0.1, refiner_physics = 0.1;
  double refiner_pene = 100.0, refiner_contact = 100.0, refiner_cycle = 10.0,
         refiner_self = 10000.0, refiner_anatomy = 0.1;
};

// The hand tokens the transformer denoises: the 15 joint rotations (axis-angle, radians),
// the global rotation (axis-angle, radians) and the translation of the hand relative to the
// object centre divided by the object scale s_O (unitless): 17 tokens of 3 values.
constexpr int kHandTokens = 17;
constexpr int kGlobalRotToken = 15;
constexpr int kTranslToken = 16;

}  // namespace freehoi
