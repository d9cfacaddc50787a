// The refinement objective (systems/physics/refinement_loss.hpp) reached from libtorch as a
// custom autograd function, so the refiner network trains on the same physical losses that
// test-time adaptation and the reconstruction use, not on a second implementation:
//   L_refiner(b) = l_pene L_pen + l_contact L_contact + l_cyc L_cyc + l_self L_self
//                  + l_anatomy L_anatomy                      (the refiner's weights by default)
// for each hand b of a batch against its own scene. Includes torch/torch.h.
#pragma once

#include <torch/torch.h>

#include <vector>

#include "systems/physics/refinement_loss.hpp"

namespace freehoi::touch {

// params: (B, 61) float32 or float64 (HandParameterVector: beta 10, pose 45 and global
// rotation 3 in radians, translation 3 in metres), in the frame of scenes[b] (metres).
// scenes: B scenes, read during the call only (the gradient is computed in the forward pass).
// Returns (B,) L_refiner in params' dtype. Gradient: refinement_loss's exact parameter gradient
// (each term's vertex gradient chained through the hand Jacobian), evaluated in the forward pass.
// `terms`, when given, receives (B, 5) float64 of the unweighted L_pen, L_contact, L_cyc,
// L_self, L_anatomy. The hands are computed in parallel (oneTBB).
torch::Tensor physics_loss(const HandModel& model, const HandPhysics& physics,
                           const torch::Tensor& params, const std::vector<const HoiScene*>& scenes,
                           const PhysicsWeights& weights = {}, torch::Tensor* terms = nullptr);

}  // namespace freehoi::touch
