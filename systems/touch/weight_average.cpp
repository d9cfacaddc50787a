#include "systems/touch/weight_average.hpp"

#include <algorithm>
#include <stdexcept>

namespace freehoi::touch {

WeightAverage::WeightAverage(std::vector<torch::Tensor> params, double decay)
    : params_(std::move(params)), decay_(decay) {
  if (!(decay > 0 && decay < 1))
    throw std::invalid_argument("the weight average's decay is in (0, 1), not " +
                                std::to_string(decay));
  torch::NoGradGuard no_grad;
  for (const torch::Tensor& p : params_) average_.push_back(p.detach().clone());
}

double WeightAverage::decay_at(double decay, std::int64_t u) {
  return std::min(decay, static_cast<double>(1 + u) / static_cast<double>(10 + u));
}

void WeightAverage::update() {
  torch::NoGradGuard no_grad;
  ++updates_;
  if (updates_ == 1) {
    for (std::size_t i = 0; i < params_.size(); ++i) average_[i].copy_(params_[i]);
    return;
  }
  const double d = decay_at(decay_, updates_);
  for (std::size_t i = 0; i < params_.size(); ++i)
    average_[i].mul_(d).add_(params_[i].detach(), 1 - d);
}

void WeightAverage::copy_to_params() const {
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < params_.size(); ++i) params_[i].copy_(average_[i]);
}

void WeightAverage::save(const std::string& file) const {
  std::vector<torch::Tensor> all{torch::tensor({updates_}, torch::kInt64)};
  all.insert(all.end(), average_.begin(), average_.end());
  torch::save(all, file);
}

void WeightAverage::load(const std::string& file) {
  std::vector<torch::Tensor> all;
  torch::load(all, file);
  bool same = all.size() == average_.size() + 1 && all[0].numel() == 1;
  for (std::size_t i = 0; same && i < average_.size(); ++i)
    same = all[i + 1].sizes() == average_[i].sizes();
  if (!same)
    throw std::runtime_error("train: " + file +
                             " holds another model's weight average (another shape)");
  updates_ = all[0].item<std::int64_t>();
  torch::NoGradGuard no_grad;
  for (std::size_t i = 0; i < average_.size(); ++i) average_[i].copy_(all[i + 1]);
}

}  // namespace freehoi::touch
