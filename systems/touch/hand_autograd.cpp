#include "systems/touch/hand_autograd.hpp"

#include <tbb/parallel_for.h>

#include <stdexcept>
#include <string>

#include "systems/hand/hand_jacobian.hpp"

namespace freehoi::touch {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

struct HandForwardFunction : torch::autograd::Function<HandForwardFunction> {
  static torch::Tensor forward(AutogradContext* ctx, torch::Tensor params, const HandModel* model,
                               bool with_vertices) {
    const auto b = params.size(0);
    const Eigen::Index v = model->num_vertices();
    const Eigen::Index rows = with_vertices ? 3 * v + 63 : 63;
    auto x = params.detach().to(torch::kFloat64).contiguous();
    auto out = torch::empty({b, rows / 3, 3}, torch::kFloat64);
    auto jac = torch::empty({b, rows, kHandParameters}, torch::kFloat64);
    const double* xp = x.data_ptr<double>();
    double* op = out.data_ptr<double>();
    double* jp = jac.data_ptr<double>();
    tbb::parallel_for(std::int64_t{0}, b, [&](std::int64_t i) {
      const double* p = xp + i * kHandParameters;
      double* o = op + i * rows;
      using RowJ = Eigen::Matrix<double, Eigen::Dynamic, kHandParameters, Eigen::RowMajor>;
      Eigen::Map<RowJ> J(jp + i * rows * kHandParameters, rows, kHandParameters);
      const Eigen::Map<const HandParameterVector> x_i(p);
      if (with_vertices) {
        pose_hand_d(*model, p, p + 10, p + 55, p + 58, o, o + 3 * v);
        J = hand_jacobian(*model, x_i);
      } else {
        J = keypoint_jacobian(*model, x_i, o);  // no skinning of the mesh
      }
    });
    ctx->save_for_backward({jac});
    ctx->saved_data["dtype"] = static_cast<std::int64_t>(params.scalar_type());
    return out.to(params.scalar_type());
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    auto jac = ctx->get_saved_variables()[0];
    auto g = grads[0].to(torch::kFloat64).reshape({jac.size(0), 1, jac.size(1)});
    const auto dtype = static_cast<c10::ScalarType>(ctx->saved_data["dtype"].toInt());
    auto grad_params = torch::bmm(g, jac).squeeze(1).to(dtype);
    return {grad_params, torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor hand_forward(const HandModel& model, const torch::Tensor& params,
                           bool with_vertices) {
  if (params.dim() != 2 || params.size(1) != kHandParameters)
    throw std::invalid_argument("hand_forward: params must be (B, 61), got " +
                                c10::str(params.sizes()));
  return HandForwardFunction::apply(params, &model, with_vertices);
}

}  // namespace freehoi::touch
