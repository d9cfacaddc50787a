#include "systems/touch/physics_autograd.hpp"

#include <tbb/parallel_for.h>

#include <stdexcept>
#include <string>

namespace freehoi::touch {
namespace {

using torch::autograd::AutogradContext;
using torch::autograd::variable_list;

struct PhysicsLossFunction : torch::autograd::Function<PhysicsLossFunction> {
  static torch::Tensor forward(AutogradContext* ctx, torch::Tensor params, const HandModel* model,
                               const HandPhysics* physics,
                               const std::vector<const HoiScene*>* scenes,
                               const PhysicsWeights* weights, torch::Tensor* terms) {
    const auto b = params.size(0);
    const bool with_gradient = params.requires_grad();
    auto x = params.detach().to(torch::kFloat64).contiguous();
    auto loss = torch::empty({b}, torch::kFloat64);
    auto grad = torch::zeros({b, kHandParameters}, torch::kFloat64);
    auto parts = torch::empty({b, 5}, torch::kFloat64);
    const double* xp = x.data_ptr<double>();
    double* lp = loss.data_ptr<double>();
    double* gp = grad.data_ptr<double>();
    double* tp = parts.data_ptr<double>();
    tbb::parallel_for(std::int64_t{0}, b, [&](std::int64_t i) {
      const Eigen::Map<const HandParameterVector> x_i(xp + i * kHandParameters);
      const RefinementLoss L =
          refinement_loss(*model, *physics, HandParameterVector(x_i),
                          *(*scenes)[static_cast<std::size_t>(i)], *weights, with_gradient);
      lp[i] = L.total;
      if (with_gradient) Eigen::Map<HandParameterVector>(gp + i * kHandParameters) = L.gradient;
      const double t[5] = {L.penetration, L.contact, L.cycle, L.self, L.anatomy};
      for (int k = 0; k < 5; ++k) tp[i * 5 + k] = t[k];
    });
    if (terms) *terms = parts;
    ctx->save_for_backward({grad});
    ctx->saved_data["dtype"] = static_cast<std::int64_t>(params.scalar_type());
    return loss.to(params.scalar_type());
  }

  static variable_list backward(AutogradContext* ctx, variable_list grads) {
    auto grad = ctx->get_saved_variables()[0];
    const auto dtype = static_cast<c10::ScalarType>(ctx->saved_data["dtype"].toInt());
    auto g = (grads[0].to(torch::kFloat64).unsqueeze(1) * grad).to(dtype);
    return {g, torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

torch::Tensor physics_loss(const HandModel& model, const HandPhysics& physics,
                           const torch::Tensor& params, const std::vector<const HoiScene*>& scenes,
                           const PhysicsWeights& weights, torch::Tensor* terms) {
  if (params.dim() != 2 || params.size(1) != kHandParameters)
    throw std::invalid_argument("physics_loss: params must be (B, 61), got " +
                                c10::str(params.sizes()));
  if (static_cast<std::size_t>(params.size(0)) != scenes.size())
    throw std::invalid_argument("physics_loss: " + std::to_string(params.size(0)) + " hands for " +
                                std::to_string(scenes.size()) + " scenes");
  for (const HoiScene* s : scenes)
    if (!s || !s->object_surface)
      throw std::invalid_argument("physics_loss: a scene without an object surface");
  return PhysicsLossFunction::apply(params, &model, &physics, &scenes, &weights, terms);
}

}  // namespace freehoi::touch
