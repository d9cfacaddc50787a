#include "systems/touch/touch_batch.hpp"

#include <stdexcept>

#include "systems/touch/hand_autograd.hpp"
#include "systems/touch/physics_autograd.hpp"
#include "systems/touch/random_draws.hpp"
#include "systems/touch/text_hash.hpp"

namespace freehoi::touch {
namespace {

using torch::indexing::Slice;

void text_tokens(const std::vector<std::string>& texts, int buckets, torch::Tensor& tokens,
                 torch::Tensor& offsets) {
  std::vector<std::int64_t> all, starts;
  for (const auto& t : texts) {
    starts.push_back(static_cast<std::int64_t>(all.size()));
    const auto ids = text_hash_tokens(t, buckets);
    all.insert(all.end(), ids.begin(), ids.end());
  }
  tokens = torch::tensor(all, torch::kInt64);
  offsets = torch::tensor(starts, torch::kInt64);
}

}  // namespace

torch::Tensor hand_rest_vertices(const HandModel& hand) {
  auto rest = torch::from_blob(const_cast<double*>(hand.v_template.data()),
                               {hand.num_vertices(), 3}, torch::kFloat64)
                  .to(torch::kFloat32);
  return (rest - rest.mean(0, true)) / 0.1;
}

std::vector<torch::Tensor> stage_parameters(TouchNetImpl& net, const std::string& stage) {
  std::vector<torch::Tensor> p;
  auto add = [&](const torch::nn::Module& m) {
    for (const auto& t : m.parameters()) p.push_back(t);
  };
  if (stage == "cvae") {
    if (net.text_pooling)
      add(*net.text_pooling);
    else if (net.text_projection)
      add(*net.text_projection);
    else
      add(*net.text);
    add(*net.object_cvae);
    add(*net.hand_cvae);
  } else if (stage == "refiner") {
    add(*net.refiner);
  } else {
    add(*net.diffusion);
  }
  return p;
}

TouchBatch collate(const std::vector<const TouchSample*>& samples, const HandModel& hand,
                   const TouchConfig& config, const RefinerObjects* objects) {
  const auto b = static_cast<std::int64_t>(samples.size());
  const std::int64_t n = config.object_points, v = hand.num_vertices();
  if (b == 0) throw std::invalid_argument("collate: an empty batch");
  TouchBatch out;
  out.object = torch::empty({b, n, 6});
  out.object_contact = torch::empty({b, n});
  out.scale = torch::empty({b, 1});
  out.hand_part_mask = torch::empty({b, v});
  out.hand_contact = torch::empty({b, v});
  out.centre = torch::empty({b, 3});
  auto params = torch::empty({b, 61});
  std::vector<std::string> ssc, dsc;
  for (std::int64_t i = 0; i < b; ++i) {
    const TouchSample& s = *samples[static_cast<std::size_t>(i)];
    if (static_cast<std::int64_t>(s.points.size()) != 3 * n ||
        static_cast<std::int64_t>(s.hand_contact.size()) != v)
      throw std::invalid_argument("collate: sample " + std::to_string(s.id) +
                                  " does not match the model's point or vertex count");
    auto obj = out.object[i];
    obj.index_put_({Slice(), Slice(0, 3)},
                   torch::from_blob(const_cast<float*>(s.points.data()), {n, 3}).clone());
    obj.index_put_({Slice(), Slice(3, 6)},
                   torch::from_blob(const_cast<float*>(s.normals.data()), {n, 3}).clone());
    out.object_contact[i] =
        torch::from_blob(const_cast<std::uint8_t*>(s.object_contact.data()), {n}, torch::kUInt8)
            .to(torch::kFloat32);
    out.hand_contact[i] =
        torch::from_blob(const_cast<std::uint8_t*>(s.hand_contact.data()), {v}, torch::kUInt8)
            .to(torch::kFloat32);
    out.hand_part_mask[i] =
        torch::from_blob(const_cast<std::uint8_t*>(s.hand_part_mask.data()), {v}, torch::kUInt8)
            .to(torch::kFloat32);
    out.scale[i][0] = s.scale_m;
    auto p = torch::from_blob(const_cast<float*>(s.hand.data()), {61}).clone();
    for (int k = 0; k < 3; ++k) {
      p[58 + k] -= s.centre_m[static_cast<std::size_t>(k)];
      out.centre[i][k] = s.centre_m[static_cast<std::size_t>(k)];
    }
    params[i] = p;
    if (objects) out.scenes.push_back(objects->scene(s));
    ssc.push_back(s.ssc);
    dsc.push_back(s.dsc);
  }
  out.hand_rest = hand_rest_vertices(hand).unsqueeze(0).expand({b, v, 3}).contiguous();
  out.beta = params.index({Slice(), Slice(0, 10)}).contiguous();
  auto pose = params.index({Slice(), Slice(10, 55)}).reshape({b, 15, 3});
  auto rot = params.index({Slice(), Slice(55, 58)}).unsqueeze(1);
  auto transl = (params.index({Slice(), Slice(58, 61)}) / out.scale).unsqueeze(1);
  out.x0 = torch::cat({pose, rot, transl}, 1).contiguous();
  text_tokens(ssc, config.hash_buckets, out.ssc_tokens, out.ssc_offsets);
  text_tokens(dsc, config.hash_buckets, out.dsc_tokens, out.dsc_offsets);
  if (config.external_text_dim > 0) {
    std::vector<const std::vector<float>*> ssc_f, dsc_f;
    for (const TouchSample* s : samples) {
      ssc_f.push_back(&s->ssc_features);
      dsc_f.push_back(&s->dsc_features);
    }
    std::tie(out.ssc_features, out.ssc_padding) = outside_text_batch(ssc_f, config, samples);
    std::tie(out.dsc_features, out.dsc_padding) = outside_text_batch(dsc_f, config, samples);
  }
  return out;
}

std::pair<torch::Tensor, torch::Tensor> outside_text_batch(
    const std::vector<const std::vector<float>*>& rows, const TouchConfig& config,
    const std::vector<const TouchSample*>& samples) {
  const std::int64_t d = config.external_text_dim, b = static_cast<std::int64_t>(rows.size());
  auto who = [&](std::size_t i) {
    return i < samples.size() ? "collate: sample " + std::to_string(samples[i]->id) + " has "
                              : std::string("the caption has ");
  };
  std::int64_t longest = 1;
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto size = static_cast<std::int64_t>(rows[i]->size());
    const bool ok = config.external_text_tokens ? size > 0 && size % d == 0 : size == d;
    if (!ok)
      throw std::invalid_argument(
          who(i) + std::to_string(size) + " text feature values, the model takes " +
          (config.external_text_tokens ? "a positive multiple of " + std::to_string(d) +
                                             " (tokens of " + std::to_string(d) + ")"
                                       : std::to_string(d)));
    longest = std::max(longest, size / d);
  }
  if (!config.external_text_tokens) {
    auto features = torch::empty({b, d});
    for (std::int64_t i = 0; i < b; ++i)
      features[i] =
          torch::from_blob(const_cast<float*>(rows[static_cast<std::size_t>(i)]->data()), {d});
    return {features, torch::Tensor()};
  }
  auto features = torch::zeros({b, longest, d});
  auto padding = torch::ones({b, longest}, torch::kBool);
  for (std::int64_t i = 0; i < b; ++i) {
    const auto& r = *rows[static_cast<std::size_t>(i)];
    const auto l = static_cast<std::int64_t>(r.size()) / d;
    features[i].slice(0, 0, l) = torch::from_blob(const_cast<float*>(r.data()), {l, d});
    padding[i].slice(0, 0, l) = false;
  }
  return {features, padding};
}

std::pair<torch::Tensor, torch::Tensor> caption_features(TouchNetImpl& net,
                                                         const TouchBatch& batch) {
  if (net.text_projection || net.text_pooling)
    return {net.outside_text(batch.ssc_features, batch.ssc_padding),
            net.outside_text(batch.dsc_features, batch.dsc_padding)};
  return {net.text(batch.ssc_tokens, batch.ssc_offsets),
          net.text(batch.dsc_tokens, batch.dsc_offsets)};
}

torch::Tensor tokens_to_hand_parameters(const torch::Tensor& x0, const torch::Tensor& beta,
                                        const torch::Tensor& scale) {
  const auto b = x0.size(0);
  return torch::cat(
      {beta, x0.index({Slice(), Slice(0, 15)}).reshape({b, 45}),
       x0.index({Slice(), kGlobalRotToken}), x0.index({Slice(), kTranslToken}) * scale},
      1);
}

CvaeLoss cvae_loss(TouchNetImpl& net, const TouchBatch& batch) {
  auto f_dsc = net.text_projection || net.text_pooling
                   ? net.outside_text(batch.dsc_features, batch.dsc_padding)
                   : net.text(batch.dsc_tokens, batch.dsc_offsets);
  auto [obj_logits, obj_mu, obj_logvar] =
      net.object_cvae(batch.object, batch.scale, f_dsc, batch.object_contact);
  auto hand_in = torch::cat({batch.hand_rest, batch.hand_part_mask.unsqueeze(-1)}, -1);
  auto [hand_logits, hand_mu, hand_logvar] =
      net.hand_cvae(hand_in, torch::Tensor(), f_dsc, batch.hand_contact);
  CvaeLoss l;
  l.focal =
      focal_loss(obj_logits, batch.object_contact) + focal_loss(hand_logits, batch.hand_contact);
  l.dice = dice_loss(obj_logits, batch.object_contact) + dice_loss(hand_logits, batch.hand_contact);
  l.kl = kl_loss(obj_mu, obj_logvar) + kl_loss(hand_mu, hand_logvar);
  l.total = l.focal + l.dice + net.config.kl_weight * l.kl;
  return l;
}

PhysicsWeights refiner_weights(const TouchConfig& c) {
  PhysicsWeights w;
  w.penetration = c.refiner_pene;
  w.contact = c.refiner_contact;
  w.cycle = c.refiner_cycle;
  w.self = c.refiner_self;
  w.anatomy = c.refiner_anatomy;
  return w;
}

void init_refiner_from_diffusion(TouchNetImpl& net) {
  torch::NoGradGuard no_grad;
  auto from = net.diffusion->named_parameters(true), to = net.refiner->named_parameters(true);
  for (const auto& item : from) to[item.key()].copy_(item.value());
  auto from_b = net.diffusion->named_buffers(true), to_b = net.refiner->named_buffers(true);
  for (const auto& item : from_b) to_b[item.key()].copy_(item.value());
}

torch::Tensor refine_tokens(TouchNetImpl& net, const DenoiserInputs& in, const torch::Tensor& x) {
  return net.refiner->denoise(x, torch::zeros({x.size(0)}, torch::kInt64),
                              net.refiner->conditions(in));
}

RefinerLoss refiner_loss(TouchNetImpl& net, const TouchBatch& batch, const NoiseSchedule& schedule,
                         const HandModel& hand, const HandPhysics& physics) {
  const auto b = batch.x0.size(0);
  const auto& c = net.config;
  if (static_cast<std::int64_t>(batch.scenes.size()) != b)
    throw std::invalid_argument("refiner_loss: the batch has no object scenes");
  DenoiserInputs in = denoiser_inputs(net, batch, batch.object_contact, batch.hand_contact);
  torch::Tensor x_in;
  if (net.diffusion->is_training())
    throw std::logic_error("refiner_loss: the frozen diffusion transformer must be in eval mode");
  {
    torch::NoGradGuard no_grad;
    in.step = draw_integers(0, schedule.steps, {b});
    in.x_t = schedule.add_noise(batch.x0, in.step, draw_normal_like(batch.x0));
    x_in = net.diffusion(in);
  }
  auto x_ref = refine_tokens(net, in, x_in);

  RefinerLoss l;
  l.simple = (x_ref - batch.x0).pow(2).mean();
  l.global =
      (x_ref.index({Slice(), kGlobalRotToken}) - batch.x0.index({Slice(), kGlobalRotToken}))
          .abs()
          .mean() +
      (x_ref.index({Slice(), kTranslToken}) - batch.x0.index({Slice(), kTranslToken})).abs().mean();
  auto params = tokens_to_hand_parameters(x_ref, batch.beta, batch.scale);
  params = params + torch::cat({torch::zeros({b, 58}), batch.centre}, 1);  // the mesh frame
  std::vector<const HoiScene*> scenes;
  for (const HoiScene& s : batch.scenes) scenes.push_back(&s);
  const PhysicsWeights w = refiner_weights(c);
  l.physics = physics_loss(hand, physics, params, scenes, w).mean();
  l.total =
      c.refiner_simple * l.simple + c.refiner_global * l.global + c.refiner_physics * l.physics;
  return l;
}

DenoiserInputs denoiser_inputs(TouchNetImpl& net, const TouchBatch& batch,
                               const torch::Tensor& object_contact,
                               const torch::Tensor& hand_contact) {
  DenoiserInputs in;
  in.object = torch::cat({batch.object, object_contact.unsqueeze(-1)}, -1);
  in.hand = torch::cat({batch.hand_rest, hand_contact.unsqueeze(-1)}, -1);
  in.scale = batch.scale;
  {
    torch::NoGradGuard no_grad;
    std::tie(in.ssc, in.dsc) = caption_features(net, batch);
  }
  in.keep = torch::ones({batch.x0.size(0), 5});
  return in;
}

DiffusionLoss diffusion_loss(TouchNetImpl& net, const TouchBatch& batch,
                             const NoiseSchedule& schedule, const HandModel& hand) {
  const auto b = batch.x0.size(0);
  const auto& c = net.config;
  DenoiserInputs in = denoiser_inputs(net, batch, batch.object_contact, batch.hand_contact);
  in.keep = (draw_uniform({b, 5}) >= c.condition_drop).to(torch::kFloat32);
  in.step = draw_integers(0, schedule.steps, {b});
  in.x_t = schedule.add_noise(batch.x0, in.step, draw_normal_like(batch.x0));
  auto x0_hat = net.diffusion(in);

  DiffusionLoss l;
  l.diff = (x0_hat - batch.x0).pow(2).mean();
  l.global = (x0_hat.index({Slice(), kGlobalRotToken}) - batch.x0.index({Slice(), kGlobalRotToken}))
                 .abs()
                 .mean() +
             (x0_hat.index({Slice(), kTranslToken}) - batch.x0.index({Slice(), kTranslToken}))
                 .abs()
                 .mean();
  l.dmap = torch::zeros({});
  if (c.lambda_dmap == 0) {  // no d_map term: skip the hand model
    l.total = c.lambda_simple * l.diff + c.lambda_global * l.global;
    return l;
  }
  auto points = batch.object.index({Slice(), Slice(), Slice(0, 3)});
  auto scale3 = batch.scale.unsqueeze(-1);
  auto keys_hat =
      hand_forward(hand, tokens_to_hand_parameters(x0_hat, batch.beta, batch.scale)) / scale3;
  torch::Tensor keys;
  {
    torch::NoGradGuard no_grad;
    keys =
        hand_forward(hand, tokens_to_hand_parameters(batch.x0, batch.beta, batch.scale)) / scale3;
  }
  l.dmap = (torch::cdist(keys_hat, points) - torch::cdist(keys, points)).abs().mean();
  l.total = c.lambda_simple * l.diff + c.lambda_global * l.global + c.lambda_dmap * l.dmap;
  return l;
}

}  // namespace freehoi::touch
