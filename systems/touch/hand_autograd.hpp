// The C++ hand model (systems/hand) reached from libtorch as a custom autograd function, so
// the training losses (d_map) and test-time adaptation differentiate through the same forward
// equations the rest of freehoi uses, not a second implementation. Includes torch/torch.h.
#pragma once

#include <torch/torch.h>

#include "systems/hand/hand_model.hpp"

namespace freehoi::touch {

// params: (B, 61), float32 or float64, as HandParameterVector (hand_jacobian.hpp): beta (10),
// hand pose (45, axis-angle, radians), global rotation (3, axis-angle, radians), translation
// (3, metres). Returns (B, 21, 3) keypoints, or with `with_vertices` (B, V + 21, 3): the V
// vertices then the 21 keypoints, metres, in params' dtype.
// Gradient: the exact Jacobian of hand_jacobian() (forward-mode autodiff of the same
// equations), evaluated in the forward pass and kept until backward.
// `model` must outlive the graph's backward pass. Hands are computed in parallel (oneTBB).
torch::Tensor hand_forward(const HandModel& model, const torch::Tensor& params,
                           bool with_vertices = false);

}  // namespace freehoi::touch
