#include "systems/touch/touch_generator.hpp"

#include <ATen/CPUGeneratorImpl.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "systems/hand/hand_parts.hpp"
#include "systems/touch/checkpoint_files.hpp"
#include "systems/touch/intra_op_threads.hpp"
#include "systems/touch/text_hash.hpp"
#include "systems/touch/touch_batch.hpp"
#include "systems/touch/touch_config_json.hpp"
#include "systems/touch/touch_losses.hpp"
#include "systems/touch/touch_model.hpp"

namespace freehoi {
namespace fs = std::filesystem;

struct TouchGenerator::Impl {
  TouchConfig config;
  std::shared_ptr<const LabelledHand> hand;
  touch::TouchNet net{nullptr};
  std::unique_ptr<touch::NoiseSchedule> schedule;
  torch::Tensor hand_rest;  // (1, N_H, 3) centred, units of 10 cm
  bool refiner_trained = false;
};

TouchGenerator::TouchGenerator(const std::string& run_dir, const std::string& hand,
                               const std::string& checkpoint)
    : impl_(std::make_unique<Impl>()) {
  const fs::path run(run_dir);
  std::ifstream cfg(run / "config.json");
  if (!cfg)
    throw std::runtime_error("generate: " + (run / "config.json").string() +
                             " is missing: not a training run");
  try {
    impl_->config = nlohmann::json::parse(cfg).at("model").get<TouchConfig>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("generate: " + (run / "config.json").string() +
                             " is not a run config: " + e.what());
  }
  std::string name = checkpoint;
  if (name.empty()) {
    std::ifstream latest(run / "latest");
    if (!(latest >> name))
      throw std::runtime_error("generate: " + (run / "latest").string() +
                               " is missing: the run has no checkpoint");
  }
  const fs::path model = run / "checkpoints" / name / "model.pt";
  impl_->hand = labelled_hand(hand);
  if (impl_->config.hand_vertices != impl_->hand->model.num_vertices())
    throw std::runtime_error("generate: the run was trained for a hand of " +
                             std::to_string(impl_->config.hand_vertices) + " vertices, " +
                             impl_->hand->model.name + " has " +
                             std::to_string(impl_->hand->model.num_vertices()));
  impl_->net = touch::TouchNet(impl_->config);
  verify_checkpoint_file(model.parent_path(), "model.pt", "generate");
  try {
    torch::load(impl_->net, model.string());
  } catch (const c10::Error& e) {
    throw std::runtime_error(
        "generate: checkpoint " + model.string() +
        " cannot be read (missing, corrupt, or another model's): " + e.what_without_backtrace());
  }
  impl_->net->eval();
  // Checkpoints of the refiner stage (state.json "stage") hold a trained refiner.
  std::ifstream state(run / "checkpoints" / name / "state.json");
  try {
    impl_->refiner_trained =
        state && nlohmann::json::parse(state).value("stage", std::string()) == "refiner";
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("generate: " + (run / "checkpoints" / name / "state.json").string() +
                             " is not valid JSON: " + e.what());
  }
  impl_->schedule = std::make_unique<touch::NoiseSchedule>(impl_->config.diffusion_steps);
  impl_->hand_rest = touch::hand_rest_vertices(impl_->hand->model).unsqueeze(0);
}

TouchGenerator::~TouchGenerator() = default;

const TouchConfig& TouchGenerator::config() const { return impl_->config; }

bool TouchGenerator::has_refiner() const { return impl_->refiner_trained; }

TouchGenerated TouchGenerator::generate(const ObjectPoints& pts, const std::string& ssc,
                                        const std::string& dsc,
                                        const std::array<bool, 17>& hand_parts, std::uint64_t seed,
                                        const CaptionFeatures* features, bool refine,
                                        double guidance) const {
  return run(pts, ssc, dsc, hand_parts, seed, features, refine, true, guidance);
}

TouchGenerated TouchGenerator::contacts(const ObjectPoints& pts, const std::string& dsc,
                                        const std::array<bool, 17>& hand_parts, std::uint64_t seed,
                                        const CaptionFeatures* features) const {
  return run(pts, "", dsc, hand_parts, seed, features, false, false, 1);
}

TouchGenerated TouchGenerator::run(const ObjectPoints& pts, const std::string& ssc,
                                   const std::string& dsc, const std::array<bool, 17>& hand_parts,
                                   std::uint64_t seed, const CaptionFeatures* features, bool refine,
                                   bool diffuse, double guidance) const {
  using torch::indexing::Slice;
  const auto& c = impl_->config;
  auto& net = *impl_->net;
  const std::int64_t n = c.object_points, v = c.hand_vertices;
  if (pts.points.rows() != n || pts.normals.rows() != n)
    throw std::invalid_argument("ObjectPoints has " + std::to_string(pts.points.rows()) +
                                " points, the model was trained on " + std::to_string(n));
  torch::NoGradGuard no_grad;
  // One sample is one task of the run's oneTBB workers; its ops on one thread, so that their
  // numbers do not depend on the run's thread count (intra_op_threads.hpp).
  touch::IntraOpThreads one_thread(1);
  auto gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  if ((c.external_text_dim > 0) != (features != nullptr))
    throw TextFeaturesError(
        c.external_text_dim > 0
            ? "the run was trained on text features from outside (" +
                  std::to_string(c.external_text_dim) + " values); give them (--text-features)"
            : std::string("the run uses its built-in text encoder; it takes no text features"));
  auto text = [&](const std::string& s, const std::vector<float>* values) {
    if (values) {
      torch::Tensor features, padding;
      try {
        std::tie(features, padding) = touch::outside_text_batch({values}, c);
      } catch (const std::invalid_argument& e) {
        throw TextFeaturesError(e.what());
      }
      return net.outside_text(features, padding);
    }
    const auto ids = text_hash_tokens(s, c.hash_buckets);
    return net.text(torch::tensor(ids, torch::kInt64), torch::zeros({1}, torch::kInt64));
  };
  const auto f_ssc = text(ssc, features ? &features->ssc : nullptr),
             f_dsc = text(dsc, features ? &features->dsc : nullptr);
  auto object = torch::empty({1, n, 6});
  object.index_put_({0, Slice(), Slice(0, 3)},
                    torch::from_blob(const_cast<float*>(pts.points.data()), {n, 3}));
  object.index_put_({0, Slice(), Slice(3, 6)},
                    torch::from_blob(const_cast<float*>(pts.normals.data()), {n, 3}));
  auto scale = torch::full({1, 1}, pts.scale_m);

  // Contact maps from the CVAEs' priors.
  auto [o_local, o_cond] = net.object_cvae->condition(object, scale, f_dsc);
  auto obj_map = (torch::sigmoid(net.object_cvae->decode(
                      o_local, o_cond, torch::randn({1, c.cvae_latent}, gen))) > 0.5)
                     .to(torch::kFloat32);
  auto mask = torch::zeros({1, v});
  const auto& labels = impl_->hand->labels;
  for (std::int64_t i = 0; i < v; ++i)
    if (hand_parts[static_cast<std::size_t>(labels[static_cast<std::size_t>(i)])]) mask[0][i] = 1;
  auto hand_in = torch::cat({impl_->hand_rest, mask.unsqueeze(-1)}, -1);
  auto [h_local, h_cond] = net.hand_cvae->condition(hand_in, torch::Tensor(), f_dsc);
  auto hand_map = (torch::sigmoid(net.hand_cvae->decode(
                       h_local, h_cond, torch::randn({1, c.cvae_latent}, gen))) > 0.5)
                      .to(torch::kFloat32);

  TouchGenerated out;
  auto om = obj_map.to(torch::kUInt8).contiguous(), hm = hand_map.to(torch::kUInt8).contiguous();
  out.object_contact.assign(om.data_ptr<std::uint8_t>(), om.data_ptr<std::uint8_t>() + n);
  out.hand_contact.assign(hm.data_ptr<std::uint8_t>(), hm.data_ptr<std::uint8_t>() + v);
  out.hand.side = static_cast<std::uint8_t>(impl_->hand->model.side);
  if (!diffuse) return out;

  // Ancestral sampling with x^0 prediction.
  touch::DenoiserInputs in;
  in.object = torch::cat({object, obj_map.unsqueeze(-1)}, -1);
  in.hand = torch::cat({impl_->hand_rest, hand_map.unsqueeze(-1)}, -1);
  in.scale = scale;
  in.ssc = f_ssc;
  in.dsc = f_dsc;
  in.keep = torch::ones({1, 5});
  const auto& abar = impl_->schedule->alpha_bar;
  // The conditions once, not per step; the text-dropped ones only for guidance.
  const touch::DenoiserConditions cond = net.diffusion->conditions(in);
  const touch::DenoiserConditions uncond =
      guidance == 1 ? cond : net.diffusion->conditions(touch::without_text(in));
  auto x = torch::randn({1, kHandTokens, 3}, gen);
  for (int t = c.diffusion_steps - 1; t >= 0; --t) {
    auto x0 = touch::guided_x0(*net.diffusion, x, torch::full({1}, t, torch::kInt64), cond, uncond,
                               guidance);
    if (t == 0) {
      x = x0;
      break;
    }
    const double a_t = abar[t].item<double>(), a_prev = abar[t - 1].item<double>();
    const double alpha_t = a_t / a_prev, beta_t = 1 - alpha_t;
    const double c0 = std::sqrt(a_prev) * beta_t / (1 - a_t);
    const double ct = std::sqrt(alpha_t) * (1 - a_prev) / (1 - a_t);
    const double var = beta_t * (1 - a_prev) / (1 - a_t);
    x = c0 * x0 + ct * x + std::sqrt(var) * torch::randn({1, kHandTokens, 3}, gen);
  }

  out.diffusion_steps = c.diffusion_steps;
  if (refine && impl_->refiner_trained) {
    x = touch::refine_tokens(net, in, x);
    out.refined = true;
  }
  auto xa = x.contiguous();
  const float* xp = xa.data_ptr<float>();
  for (int i = 0; i < 45; ++i) out.hand.hand_pose[static_cast<std::size_t>(i)] = xp[i];
  for (int i = 0; i < 3; ++i) {
    out.hand.global_rot[static_cast<std::size_t>(i)] = xp[3 * kGlobalRotToken + i];
    out.hand.transl[static_cast<std::size_t>(i)] =
        xp[3 * kTranslToken + i] * pts.scale_m + pts.centre_m[i];
  }
  return out;
}

}  // namespace freehoi
