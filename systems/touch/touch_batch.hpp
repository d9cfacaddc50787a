// A mini-batch of TouchSamples as tensors, and the per-stage losses computed on it.
// Includes torch/torch.h.
//
// Shapes (B samples, N_O object points, N_H hand vertices):
//   object (B, N_O, 6)  normalized xyz and normal; object_contact (B, N_O) 0/1 float
//   scale (B, 1) s_O in metres
//   hand_rest (B, N_H, 3) the hand model's rest vertices, centred, in units of 10 cm
//   hand_part_mask, hand_contact (B, N_H) 0/1 float
//   x0 (B, 17, 3) the hand tokens (touch_config.hpp); beta (B, 10)
//   ssc_tokens / dsc_tokens (sum of lengths,) int64 with their offsets (B,) int64
//   ssc_features / dsc_features (B, D) float: features from outside (external_text_dim D > 0);
//   per token (external_text_tokens): (B, L, D) padded to the batch's longest caption, with
//   ssc_padding / dsc_padding (B, L) bool, true where a row is padding
//   centre (B, 3) ObjectPoints.centre_m, metres; scenes (B) the physics side of each sample
//   (refiner_scene.hpp), only when collate is given the RefinerObjects
#pragma once

#include <torch/torch.h>

#include <vector>

#include "systems/hand/hand_model.hpp"
#include "systems/physics/hand_physics.hpp"
#include "systems/touch/refiner_scene.hpp"
#include "systems/touch/touch_data.hpp"
#include "systems/touch/touch_losses.hpp"
#include "systems/touch/touch_model.hpp"

namespace freehoi::touch {

struct TouchBatch {
  torch::Tensor object, object_contact, scale, hand_rest, hand_part_mask, hand_contact, x0, beta;
  torch::Tensor ssc_tokens, ssc_offsets, dsc_tokens, dsc_offsets;
  torch::Tensor ssc_features, dsc_features, ssc_padding, dsc_padding;
  torch::Tensor centre;
  std::vector<HoiScene> scenes;
};

// F_SSC and F_DSC (B, text_dim): the built-in encoder over the tokens, or TextProjection of the
// features from outside when the model takes them.
std::pair<torch::Tensor, torch::Tensor> caption_features(TouchNetImpl& net,
                                                         const TouchBatch& batch);

// The hand model's rest vertices, centred, in units of 10 cm: (N_H, 3).
torch::Tensor hand_rest_vertices(const HandModel& hand);

// The parameters a stage trains: "cvae" the text encoder (or projection) and both CVAEs,
// "refiner" the refiner, else the diffusion transformer.
std::vector<torch::Tensor> stage_parameters(TouchNetImpl& net, const std::string& stage);

// `objects`: the refiner stage's object physics (else no scenes); it must outlive the batch.
TouchBatch collate(const std::vector<const TouchSample*>& samples, const HandModel& hand,
                   const TouchConfig& config, const RefinerObjects* objects = nullptr);

// Caption features from outside as the model takes them: rows[i] is one caption's
// (tokens * D) values (D = config.external_text_dim); gives (B, D) and an undefined padding, or
// for per-token features (B, L, D) zero-padded to the longest with padding (B, L) bool.
// `samples` (may be empty) name the rows in the error thrown (std::invalid_argument) for a row
// of the wrong size.
std::pair<torch::Tensor, torch::Tensor> outside_text_batch(
    const std::vector<const std::vector<float>*>& rows, const TouchConfig& config,
    const std::vector<const TouchSample*>& samples = {});

// x0 tokens -> the 61 hand parameters (metres, relative to the object centre) and back.
torch::Tensor tokens_to_hand_parameters(const torch::Tensor& x0, const torch::Tensor& beta,
                                        const torch::Tensor& scale);

struct CvaeLoss {
  torch::Tensor total, focal, dice, kl;  // object + hand terms summed
};
// Both contact CVAEs and the text encoder (F_DSC), training mode.
CvaeLoss cvae_loss(TouchNetImpl& net, const TouchBatch& batch);

struct DiffusionLoss {
  torch::Tensor total, diff, global, dmap;
};
// The diffusion transformer: a random step per sample, noise, classifier-free condition
// dropout, x^0 prediction; L_total of touch_config.hpp with d_map in units of s_O through the
// hand model (hand_autograd.hpp). The text encoder is not trained here (no gradient).
DiffusionLoss diffusion_loss(TouchNetImpl& net, const TouchBatch& batch,
                             const NoiseSchedule& schedule, const HandModel& hand);

struct RefinerLoss {
  torch::Tensor total, simple, global, physics;  // physics: mean over the batch of L_refiner
                                                 // (before refiner_physics)
};
// The refiner (paper "Physical Constraints Refinement" and appendix), trained with the
// diffusion transformer frozen. Its input is what the frozen diffusion makes: the x^0 it
// predicts from x_t, x0 noised at a uniform random step (one denoising pass, no gradient; the
// caller puts the diffusion in eval mode, else std::logic_error); the refiner, the same
// architecture called at step 0 with all conditions kept, returns the corrected tokens x_ref. With
// the config's refiner weights:
//   L = refiner_simple mean|x_ref - x0|^2 + refiner_global (|r^ - r| + |T^ - T|)
//       + refiner_physics mean_b L_refiner(hand(x_ref)_b; scene_b)
// L_refiner through physics_autograd.hpp, against the samples' own contact maps, the hands in
// their mesh frames. Needs batch.scenes.
RefinerLoss refiner_loss(TouchNetImpl& net, const TouchBatch& batch, const NoiseSchedule& schedule,
                         const HandModel& hand, const HandPhysics& physics);

// The refiner's correction of the diffusion's tokens x (B, 17, 3): refiner(x, step 0).
torch::Tensor refine_tokens(TouchNetImpl& net, const DenoiserInputs& in, const torch::Tensor& x);

// The refiner starts as a copy of the trained diffusion transformer (same architecture): its
// first output is the diffusion's own one-step x^0 at step 0.
void init_refiner_from_diffusion(TouchNetImpl& net);

// The physics weights of the refiner stage, from the config.
PhysicsWeights refiner_weights(const TouchConfig& config);

// The inputs of the denoiser for a batch (object contact from `object_contact`, hand contact
// from `hand_contact`: ground truth in training, the CVAEs' maps in generation).
DenoiserInputs denoiser_inputs(TouchNetImpl& net, const TouchBatch& batch,
                               const torch::Tensor& object_contact,
                               const torch::Tensor& hand_contact);

}  // namespace freehoi::touch
