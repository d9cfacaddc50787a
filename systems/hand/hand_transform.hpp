// A rigid motion x' = R x + t applied to a hand's parameters: the posed vertices of the result
// are R v + t for the posed vertices v of the input (exactly: rotations act about the root
// joint, so G' = R G and transl' = R (j0 + transl) + t - j0, j0 the shaped rest root joint).
#pragma once

#include <Eigen/Core>

#include "components/mano_params.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

ManoParams transform_hand(const HandModel& model, const ManoParams& hand, const Eigen::Matrix3d& R,
                          const Eigen::Vector3d& t);

}  // namespace freehoi
