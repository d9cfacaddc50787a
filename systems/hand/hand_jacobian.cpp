#include "systems/hand/hand_jacobian.hpp"

#include <ceres/ceres.h>
#include <ceres/jet.h>

#include <memory>
#include <stdexcept>

#include "systems/hand/hand_forward.hpp"

namespace freehoi {

HandParameterVector pack_hand_parameters(const ManoParams& p) {
  HandParameterVector x;
  for (int i = 0; i < 10; ++i) x[i] = p.beta[static_cast<std::size_t>(i)];
  for (int i = 0; i < 45; ++i) x[10 + i] = p.hand_pose[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) x[55 + i] = p.global_rot[static_cast<std::size_t>(i)];
  for (int i = 0; i < 3; ++i) x[58 + i] = p.transl[static_cast<std::size_t>(i)];
  return x;
}

ManoParams unpack_hand_parameters(const HandParameterVector& x, HandSide side) {
  ManoParams p;
  for (int i = 0; i < 10; ++i) p.beta[static_cast<std::size_t>(i)] = static_cast<float>(x[i]);
  for (int i = 0; i < 45; ++i)
    p.hand_pose[static_cast<std::size_t>(i)] = static_cast<float>(x[10 + i]);
  for (int i = 0; i < 3; ++i)
    p.global_rot[static_cast<std::size_t>(i)] = static_cast<float>(x[55 + i]);
  for (int i = 0; i < 3; ++i) p.transl[static_cast<std::size_t>(i)] = static_cast<float>(x[58 + i]);
  p.side = static_cast<std::uint8_t>(side);
  return p;
}

namespace {

using Jet = ceres::Jet<double, kHandParameters>;

// Fills the Jacobian (outputs x 61) at parameter vector x; values too when `values` is set.
void jacobian_at(const HandModel& m, const double* x, Eigen::MatrixXd& J, double* values) {
  std::array<Jet, kHandParameters> in;
  for (int i = 0; i < kHandParameters; ++i) in[static_cast<std::size_t>(i)] = Jet(x[i], i);
  const Eigen::Index nv = m.num_vertices();
  std::vector<Jet> out(static_cast<std::size_t>(3 * nv + 63));
  hand_detail::hand_forward<Jet>(m, &in[0], &in[10], &in[55], &in[58], out.data(),
                                 out.data() + 3 * nv);
  J.resize(3 * nv + 63, kHandParameters);
  for (Eigen::Index r = 0; r < J.rows(); ++r) {
    J.row(r) = out[static_cast<std::size_t>(r)].v.transpose();
    if (values) values[r] = out[static_cast<std::size_t>(r)].a;
  }
}

// Vertex residuals (model - target), in metres, over the four parameter blocks.
class VertexCost : public ceres::CostFunction {
 public:
  VertexCost(const HandModel& m, const PointsXd& target) : m_(m), target_(target) {
    set_num_residuals(static_cast<int>(3 * m.num_vertices()));
    for (int size : {10, 45, 3, 3}) mutable_parameter_block_sizes()->push_back(size);
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    double x[kHandParameters];
    std::copy(p[0], p[0] + 10, x);
    std::copy(p[1], p[1] + 45, x + 10);
    std::copy(p[2], p[2] + 3, x + 55);
    std::copy(p[3], p[3] + 3, x + 58);
    const Eigen::Index n = 3 * m_.num_vertices();
    if (!jacobians) {
      pose_hand_d(m_, x, x + 10, x + 55, x + 58, residuals, nullptr);
    } else {
      Eigen::MatrixXd J;
      std::vector<double> values(static_cast<std::size_t>(n + 63));
      jacobian_at(m_, x, J, values.data());
      std::copy(values.begin(), values.begin() + n, residuals);
      const int offset[4] = {0, 10, 55, 58}, size[4] = {10, 45, 3, 3};
      for (int b = 0; b < 4; ++b)
        if (jacobians[b])
          for (Eigen::Index r = 0; r < n; ++r)
            for (int c = 0; c < size[b]; ++c) jacobians[b][r * size[b] + c] = J(r, offset[b] + c);
    }
    for (Eigen::Index r = 0; r < n; ++r) residuals[r] -= target_.data()[r];
    return true;
  }

 private:
  const HandModel& m_;
  const PointsXd& target_;
};

// sqrt(weight) * hand_pose, a Tikhonov prior towards the flat hand.
struct PosePrior {
  double sqrt_weight;
  template <class T>
  bool operator()(const T* pose, T* r) const {
    for (int i = 0; i < 45; ++i) r[i] = T(sqrt_weight) * pose[i];
    return true;
  }
};

}  // namespace

Eigen::MatrixXd hand_jacobian(const HandModel& model, const ManoParams& params) {
  return hand_jacobian(model, pack_hand_parameters(params));
}

Eigen::MatrixXd hand_jacobian(const HandModel& model, const HandParameterVector& x) {
  Eigen::MatrixXd J;
  jacobian_at(model, x.data(), J, nullptr);
  return J;
}

HandParameterVector hand_vjp(const HandModel& m, const HandParameterVector& x,
                             const Eigen::VectorXd& g) {
  const Eigen::Index nv = m.num_vertices();
  if (g.size() != 3 * nv + 63)
    throw std::invalid_argument("hand_vjp: " + std::to_string(g.size()) + " output gradients for " +
                                std::to_string(3 * nv + 63) + " outputs");
  std::array<Jet, kHandParameters> in;
  for (int i = 0; i < kHandParameters; ++i) in[static_cast<std::size_t>(i)] = Jet(x[i], i);
  hand_detail::Kinematics<Jet> k;
  hand_detail::kinematics(m, &in[0], &in[10], &in[55], &in[58], k);
  HandParameterVector out = HandParameterVector::Zero();
  auto add_vertex = [&](Eigen::Index v, const double* gv) {
    Jet y[3];
    hand_detail::skin_vertex(m, k, v, hand_detail::blended_vertex(m, k, &in[0], v), y);
    for (int c = 0; c < 3; ++c) out += gv[c] * y[c].v;
  };
  for (Eigen::Index v = 0; v < nv; ++v)
    if (g[3 * v] != 0 || g[3 * v + 1] != 0 || g[3 * v + 2] != 0) add_vertex(v, g.data() + 3 * v);
  for (int i = 0; i < 21; ++i) {  // keypoints: joints, or the fingertip vertices
    const double* gk = g.data() + 3 * nv + 3 * i;
    if (gk[0] == 0 && gk[1] == 0 && gk[2] == 0) continue;
    const int j = HandModel::kKeypointOrder[static_cast<std::size_t>(i)];
    if (j < 16) {
      for (int c = 0; c < 3; ++c) out += gk[c] * k.joints[static_cast<std::size_t>(j)][c].v;
    } else {
      add_vertex(m.tip_vertices[static_cast<std::size_t>(j - 16)], gk);
    }
  }
  return out;
}

Eigen::Matrix<double, 63, kHandParameters> keypoint_jacobian(const HandModel& m,
                                                             const HandParameterVector& x,
                                                             double* keypoints) {
  std::array<Jet, kHandParameters> in;
  for (int i = 0; i < kHandParameters; ++i) in[static_cast<std::size_t>(i)] = Jet(x[i], i);
  std::array<Jet, 63> out;
  hand_detail::hand_keypoints<Jet>(m, &in[0], &in[10], &in[55], &in[58], out.data());
  Eigen::Matrix<double, 63, kHandParameters> J;
  for (int r = 0; r < 63; ++r) {
    J.row(r) = out[static_cast<std::size_t>(r)].v.transpose();
    if (keypoints) keypoints[r] = out[static_cast<std::size_t>(r)].a;
  }
  return J;
}

HandFitReport fit_hand_to_vertices(const HandModel& model, const PointsXd& target,
                                   ManoParams& params, const HandFitOptions& options) {
  if (target.rows() != model.num_vertices())
    throw std::invalid_argument("fit to " + std::to_string(target.rows()) +
                                " target vertices, model " + model.name + " has " +
                                std::to_string(model.num_vertices()));
  HandParameterVector x = pack_hand_parameters(params);
  double* beta = x.data();
  double* pose = x.data() + 10;
  double* rot = x.data() + 55;
  double* transl = x.data() + 58;
  ceres::Problem problem;
  problem.AddResidualBlock(new VertexCost(model, target), nullptr, beta, pose, rot, transl);
  if (options.pose_prior_weight > 0)
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PosePrior, 45, 45>(
                                 new PosePrior{std::sqrt(options.pose_prior_weight)}),
                             nullptr, pose);
  if (!options.fit_shape) problem.SetParameterBlockConstant(beta);
  if (!options.fit_pose) problem.SetParameterBlockConstant(pose);
  if (!options.fit_global) {
    problem.SetParameterBlockConstant(rot);
    problem.SetParameterBlockConstant(transl);
  }
  ceres::Solver::Options so;
  so.max_num_iterations = options.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;
  so.num_threads = options.threads;
  so.function_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  const double n = static_cast<double>(3 * model.num_vertices()) / 3.0;
  HandFitReport report;
  report.initial_rms_m = std::sqrt(2 * summary.initial_cost / n);
  report.final_rms_m = std::sqrt(2 * summary.final_cost / n);
  report.iterations = static_cast<int>(summary.iterations.size());
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  report.summary = summary.BriefReport();
  params = unpack_hand_parameters(x, static_cast<HandSide>(params.side));
  return report;
}

}  // namespace freehoi
