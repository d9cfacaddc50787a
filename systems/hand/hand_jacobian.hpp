// Jacobians of the hand model for optimizers (Ceres' solvers, refinement's test-time
// adaptation), by forward-mode automatic differentiation of the same templated forward
// equations (hand_forward.hpp) with ceres::Jet, and a Ceres fit of the parameters to target
// vertices built on it. Ceres headers stay in the .cpp.
#pragma once

#include <array>
#include <string>

#include "systems/hand/hand_model.hpp"

namespace freehoi {

// The 61 parameters in one vector: beta (10), hand pose (45), global rotation (3),
// translation (3, metres).
constexpr int kHandParameters = 61;
using HandParameterVector = Eigen::Matrix<double, kHandParameters, 1>;
HandParameterVector pack_hand_parameters(const ManoParams& params);
ManoParams unpack_hand_parameters(const HandParameterVector& x, HandSide side = HandSide::kRight);

// d(outputs)/d(parameters) at `params`: rows 0 .. 3V-1 are the vertices (x, y, z each), rows
// 3V .. 3V+62 the 21 keypoints; columns as in HandParameterVector. Metres per unit parameter.
Eigen::MatrixXd hand_jacobian(const HandModel& model, const ManoParams& params);
Eigen::MatrixXd hand_jacobian(const HandModel& model, const HandParameterVector& params);

// J^T g without forming J: g holds one value per output of hand_jacobian (3V + 63: the
// vertices, then the keypoints), for example a loss's gradient with respect to the outputs;
// the result is that loss's gradient with respect to the 61 parameters. Only the outputs with
// a non-zero g are differentiated (a vertex with g = 0 is not skinned), so a loss that touches
// few vertices costs few. Equal to hand_jacobian(model, params).transpose() * g up to rounding.
// Throws std::invalid_argument when g has the wrong size.
HandParameterVector hand_vjp(const HandModel& model, const HandParameterVector& params,
                             const Eigen::VectorXd& g);

// The 21 keypoints alone: values (63, metres) into `keypoints` and their Jacobian (63 x 61),
// without skinning the mesh (the rows 3V .. 3V+62 of hand_jacobian, much faster).
Eigen::Matrix<double, 63, kHandParameters> keypoint_jacobian(const HandModel& model,
                                                             const HandParameterVector& params,
                                                             double* keypoints = nullptr);

struct HandFitOptions {
  int max_iterations = 100;
  bool fit_shape = false;          // keep beta fixed unless set
  bool fit_pose = true;            // the 45 hand-pose values
  bool fit_global = true;          // global rotation and translation
  double pose_prior_weight = 0.0;  // weight of |hand_pose|^2 (rad^2) against vertex error (m^2)
  int threads = 1;
};

struct HandFitReport {
  double initial_rms_m = 0, final_rms_m = 0;  // root-mean-square vertex error
  int iterations = 0;
  bool converged = false;
  std::string summary;  // Ceres' brief report
};

// Levenberg-Marquardt (Ceres) on the vertex residuals, starting from and updating `params`.
// target: (V, 3) metres, the model's vertex order. Throws std::invalid_argument on a size mismatch.
HandFitReport fit_hand_to_vertices(const HandModel& model, const PointsXd& target,
                                   ManoParams& params, const HandFitOptions& options = {});

}  // namespace freehoi
