// TOUCH's networks (systems/touch/touch_model.*): the paper's sizes, and the same outputs as
// the independent Python reference (bench/python/touch_reference.py) from the same weights.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include "systems/touch/text_hash.hpp"
#include "systems/touch/touch_batch.hpp"
#include "systems/touch/touch_config_json.hpp"
#include "systems/touch/touch_model.hpp"
#include "systems/touch/touch_train.hpp"
#include "test_util.hpp"

namespace freehoi::touch {
namespace {

// Closed-form parameter counts of the layers (weights + biases).
std::int64_t linear(std::int64_t in, std::int64_t out) { return in * out + out; }
std::int64_t mha(std::int64_t d) { return 4 * d * d + 4 * d; }  // in_proj (3D x D) + out_proj
std::int64_t ln(std::int64_t d) { return 2 * d; }
std::int64_t pointnet(std::int64_t in, std::int64_t w) {
  return linear(in, 64) + linear(64, 128) + linear(128, w);
}

std::int64_t expected_diffusion(const TouchConfig& c) {
  const std::int64_t w = c.point_width, d = c.latent, t = c.text_dim;
  std::int64_t n = pointnet(7, w) + pointnet(4, w);
  n += linear(w + 1, d) + c.local_object * d + mha(d);
  n += linear(w + 1, d) + c.local_hand * d + mha(d);
  n += linear(3, d) + kHandTokens * d + 2 * linear(d, d);
  for (int i = 0; i < c.layers; ++i) {
    const bool local = i >= c.first_local_block;
    n += linear(local ? w + 1 + t + d : 2 * w + 1 + t + d, 2 * d);
    n += 3 * ln(d) + mha(d) + linear(d, c.feed_forward) + linear(c.feed_forward, d);
    if (local) n += ln(d) + mha(d);
  }
  return n + ln(d) + linear(d, 3);
}

std::int64_t expected_cvae(const TouchConfig& c, int in, bool scale) {
  const std::int64_t w = c.point_width, z = c.cvae_latent;
  return pointnet(in, w) + linear(w + (scale ? 1 : 0) + c.text_dim, w) + linear(w + 1, w) +
         linear(2 * w, 2 * z) + linear(2 * w + z, 128) + linear(128, 1);
}

TEST(TouchModel, PaperSizes) {
  TouchConfig c;  // the paper's: latent 512, 8 blocks, 4 heads, feed-forward 1024, 128 / 64
  c.hand_vertices = 1360;
  TouchNet net(c);
  auto& dit = *net->diffusion;
  ASSERT_EQ(dit.blocks->size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    auto b = dit.blocks->ptr<DitBlockImpl>(i);
    EXPECT_EQ(b->has_local, i >= 4) << "block " << i;
    EXPECT_EQ(b->self->heads, 4);
    EXPECT_EQ(b->self->in_proj_weight.sizes(), (std::vector<std::int64_t>{3 * 512, 512}));
    EXPECT_EQ(b->ff1->weight.sizes(), (std::vector<std::int64_t>{1024, 512}));
    EXPECT_NEAR(b->dropout, 0.1, 1e-12);
    EXPECT_NEAR(b->self->dropout, 0.1, 1e-12);
  }
  EXPECT_EQ(dit.select_object->queries.sizes(), (std::vector<std::int64_t>{128, 512}));
  EXPECT_EQ(dit.select_hand->queries.sizes(), (std::vector<std::int64_t>{64, 512}));
  EXPECT_EQ(parameter_count(*net->diffusion), expected_diffusion(c));
  EXPECT_EQ(parameter_count(*net->refiner), expected_diffusion(c));
  EXPECT_EQ(parameter_count(*net->object_cvae), expected_cvae(c, 6, true));
  EXPECT_EQ(parameter_count(*net->hand_cvae), expected_cvae(c, 4, false));
  EXPECT_EQ(parameter_count(*net->text), c.hash_buckets * c.text_dim + ln(c.text_dim));

  // Shapes of one forward pass at N_O = 3000 and the hand's 1360 vertices.
  net->eval();
  torch::NoGradGuard no_grad;
  const int b = 2;
  DenoiserInputs in;
  in.x_t = torch::randn({b, kHandTokens, 3});
  in.step = torch::tensor({0, 99}, torch::kInt64);
  in.object = torch::rand({b, 3000, 7});
  in.hand = torch::rand({b, 1360, 4});
  in.scale = torch::full({b, 1}, 0.1);
  in.ssc = torch::randn({b, 512});
  in.dsc = torch::randn({b, 512});
  in.keep = torch::ones({b, 5});
  EXPECT_EQ(net->diffusion(in).sizes(), (std::vector<std::int64_t>{b, kHandTokens, 3}));
  auto [logits, mu, logvar] =
      net->object_cvae(torch::rand({b, 3000, 6}), in.scale, in.dsc, torch::zeros({b, 3000}));
  EXPECT_EQ(logits.sizes(), (std::vector<std::int64_t>{b, 3000}));
  EXPECT_EQ(mu.sizes(), (std::vector<std::int64_t>{b, 64}));

  // The text adapters for features from outside: Qwen-7B's 4096-d vectors through Linear, GELU,
  // LayerNorm; BERT's 768-d tokens through attention pooling (query, 8-head attention with its
  // in and out projections, then the same Linear and LayerNorm), both to 512.
  TouchConfig qwen = c, bert = c;
  qwen.external_text_dim = 4096;
  bert.external_text_dim = 768;
  bert.external_text_tokens = true;
  TouchNet q(qwen), t(bert);
  ASSERT_TRUE(q->text_projection && !q->text_pooling && t->text_pooling && !t->text_projection);
  EXPECT_EQ(parameter_count(*q->text_projection), 4096 * 512 + 512 + ln(512));
  EXPECT_EQ(t->text_pooling->attention->options.num_heads(), 8);
  EXPECT_EQ(parameter_count(*t->text_pooling),
            768 + (3 * 768 * 768 + 3 * 768) + (768 * 768 + 768) + (768 * 512 + 512) + ln(512));
  auto pooled = t->outside_text(torch::randn({b, 7, 768}), torch::zeros({b, 7}, torch::kBool));
  EXPECT_EQ(pooled.sizes(), (std::vector<std::int64_t>{b, 512}));
}

TEST(TouchModel, BadConfigIsAClearError) {
  TouchConfig c;
  c.first_local_block = 9;
  EXPECT_THROW(
      {
        try {
          TouchNet net(c);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("first_local_block"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  TouchConfig h;
  h.external_text_dim = 20;
  h.external_text_tokens = true;
  h.text_pool_heads = 8;  // does not divide 20
  EXPECT_THROW(
      {
        try {
          TouchNet net(h);
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("text_pool_heads 8"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
}

TEST(TouchModel, MatchesThePythonReference) {
  TouchConfig c;
  c.object_points = 200;
  c.hand_vertices = 50;
  c.text_dim = 32;
  c.hash_buckets = 512;
  c.point_width = 32;
  c.cvae_latent = 8;
  c.latent = 64;
  c.layers = 3;
  c.first_local_block = 1;
  c.feed_forward = 128;
  c.local_object = 16;
  c.local_hand = 8;
  c.external_text_dim = 16;  // token features from outside (BERT-like, 16-d here): TokenPooling
  c.external_text_tokens = true;
  c.text_pool_heads = 4;
  torch::manual_seed(3);
  TouchNet net(c);
  net->eval();
  {
    torch::NoGradGuard no_grad;  // a query that is not zero, so the tokens are not just averaged
    net->text_pooling->query.normal_();
  }
  test::TempDir dir;
  std::ofstream(dir / "config.json") << nlohmann::json(c).dump();
  torch::save(net, dir / "model.pt");

  const int b = 3;
  std::vector<std::int64_t> toks, offs;
  for (const char* t : {"lift the mug", "", "press [hand_contact] on the lid of the box"}) {
    offs.push_back(static_cast<std::int64_t>(toks.size()));
    for (auto k : text_hash_tokens(t, c.hash_buckets)) toks.push_back(k);
  }
  auto tokens = torch::tensor(toks, torch::kInt64), offsets = torch::tensor(offs, torch::kInt64);
  auto obj = torch::rand({b, 200, 7}), scale = torch::rand({b, 1}) * 0.2 + 0.05;
  auto contact = (torch::rand({b, 200}) > 0.7).to(torch::kFloat32);
  auto hand = torch::rand({b, 50, 4}), hand_contact = torch::rand({b, 50});
  auto z = torch::randn({b, 8}), x_t = torch::randn({b, kHandTokens, 3});
  auto step = torch::tensor({0, 17, 99}, torch::kInt64);
  auto ssc = torch::randn({b, 32}), dsc = torch::randn({b, 32});
  auto keep = torch::tensor(std::vector<float>{1, 1, 1, 1, 1, 0, 1, 1, 0, 1, 1, 0, 0, 1, 0})
                  .reshape({b, 5});

  torch::NoGradGuard no_grad;
  auto text = net->text(tokens, offsets);
  auto [local, cond] = net->object_cvae->condition(obj.slice(2, 0, 6), scale, text);
  auto [mu, logvar] = net->object_cvae->encode(local, cond, contact);
  auto logits = net->object_cvae->decode(local, cond, z);
  const DenoiserInputs din{x_t, step, obj, hand, scale, ssc, dsc, keep};
  auto x0 = net->diffusion(din);
  // Captions of 4, 1 and 6 tokens through outside_text_batch: padded rows must not count.
  std::vector<std::vector<float>> captions;
  for (int l : {4, 1, 6}) {
    auto t = torch::randn({l, 16});
    captions.emplace_back(t.data_ptr<float>(), t.data_ptr<float>() + t.numel());
  }
  auto [feats, padding] = outside_text_batch({&captions[0], &captions[1], &captions[2]}, c);
  ASSERT_EQ(feats.sizes(), (std::vector<std::int64_t>{3, 6, 16}));
  EXPECT_EQ(padding.sum().item<std::int64_t>(), (6 - 4) + (6 - 1));
  feats.index_put_({padding}, 1e3);  // garbage in the padding: masked, it changes nothing
  auto pooled = net->text_pooling(feats, padding);
  for (int i = 0; i < 3; ++i) {
    auto [alone, none] = outside_text_batch({&captions[static_cast<std::size_t>(i)]}, c);
    EXPECT_LT((net->text_pooling(alone, none) - pooled[i]).abs().max().item<float>(), 1e-5) << i;
  }
  EXPECT_THROW(outside_text_batch({&captions[0]},
                                  [&] {
                                    TouchConfig v = c;
                                    v.external_text_tokens = false;
                                    return v;
                                  }()),
               std::invalid_argument);  // 64 values for a model of 16-d vectors

  const auto save = [](const std::vector<torch::Tensor>& v, const std::string& path) {
    const std::vector<char> bytes = torch::pickle_save(c10::List<torch::Tensor>(v));
    std::ofstream(path, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  };
  save({tokens, offsets, obj, scale, contact, hand, hand_contact, z, x_t, step, ssc, dsc, keep,
        feats, padding},
       dir / "inputs.pt");
  save({text, mu, logvar, logits, x0, pooled}, dir / "outputs.pt");
  std::string out;
  ASSERT_EQ(test::run_python("touch_reference_check.py", dir.path(), &out), 0) << out;
  const auto r = nlohmann::json::parse(out.substr(out.find('{')));
  for (const char* k :
       {"text", "cvae_mu", "cvae_logvar", "cvae_logits", "diffusion_x0", "text_pooling"})
    EXPECT_LT(r[k].get<double>(), 1e-4) << k << ": " << out;
  EXPECT_GT(r["scale_of_x0"].get<double>(), 0.1);  // the outputs are not trivially zero
  EXPECT_EQ(r["parameters"].get<std::int64_t>(), parameter_count(*net));
}

// A network small enough to run in milliseconds (64 object points, 20 hand vertices, 16-d
// text, latent 32, blocks [1, layers) local), for the tests of what its inputs reach.
TouchConfig small_config(int layers) {
  TouchConfig c;
  c.object_points = 64;
  c.hand_vertices = 20;
  c.text_dim = 16;
  c.hash_buckets = 64;
  c.point_width = 16;
  c.cvae_latent = 4;
  c.latent = 32;
  c.layers = layers;
  c.first_local_block = 1;
  c.feed_forward = 32;
  c.local_object = 8;
  c.local_hand = 4;
  return c;
}

// Random denoiser inputs for small_config's sizes, every condition kept.
DenoiserInputs random_inputs(int b) {
  return {torch::randn({b, kHandTokens, 3}),
          torch::tensor({3, 40}, torch::kInt64).slice(0, 0, b),
          torch::rand({b, 64, 7}),
          torch::rand({b, 20, 4}),
          torch::rand({b, 1}) * 0.2 + 0.05,
          torch::randn({b, 16}),
          torch::randn({b, 16}),
          torch::ones({b, 5})};
}

// Classifier-free guidance (guided_x0): w = 1 the conditional denoiser, w = 0 the denoiser
// with the text's keep columns (3 F^SSC, 4 F^DSC) zeroed by hand, w = 2.5 the closed form
// u + w (c - u) between them.
TEST(TouchModel, GuidanceBlendsTheTextFreeAndTheConditionalDenoiser) {
  const TouchConfig c = small_config(2);
  torch::manual_seed(5);
  TouchNet net(c);
  net->eval();
  torch::NoGradGuard no_grad;
  const int b = 2;
  const DenoiserInputs in = random_inputs(b);
  DenoiserInputs dropped = in;
  dropped.keep = torch::tensor(std::vector<float>{1, 1, 1, 0, 0, 1, 1, 1, 0, 0}).reshape({b, 5});
  const auto x0_c = net->diffusion(in), x0_u = net->diffusion(dropped);
  ASSERT_GT((x0_c - x0_u).abs().max().item<float>(), 1e-4) << "the text changes nothing";
  const DenoiserConditions cond = net->diffusion->conditions(in),
                           uncond = net->diffusion->conditions(without_text(in));
  EXPECT_EQ(in.keep.sum().item<float>(), 10.f) << "without_text changed its argument";
  auto guided = [&](double w) {
    return guided_x0(*net->diffusion, in.x_t, in.step, cond, uncond, w);
  };
  EXPECT_LT((guided(1) - x0_c).abs().max().item<float>(), 1e-6);
  EXPECT_LT((guided(0) - x0_u).abs().max().item<float>(), 1e-6);
  EXPECT_LT((guided(2.5) - (x0_u + 2.5 * (x0_c - x0_u))).abs().max().item<float>(), 1e-5);
}

// Each ablation switch changes only what it names: the config keys it sets, the parameter
// set (the same but for mul's blocks), and which inputs reach the outputs.
TEST(TouchModel, EachAblationChangesOnlyWhatItNames) {
  const TouchConfig c = small_config(3);
  const nlohmann::json full = settings_to_json(c);
  const std::map<std::string, std::set<std::string>> names = {{"hoc", {"contact_guidance"}},
                                                              {"cyc", {"refiner_cycle"}},
                                                              {"mul", {"first_local_block"}},
                                                              {"dsc", {"dsc_condition"}},
                                                              {"ssc", {"ssc_condition"}}};
  auto shapes = [](TouchNet& net) {
    std::map<std::string, std::vector<std::int64_t>> out;
    for (const auto& p : net->named_parameters()) out[p.key()] = p.value().sizes().vec();
    return out;
  };
  torch::manual_seed(2);
  TouchNet full_net(c);
  full_net->eval();
  torch::NoGradGuard no_grad;
  const int b = 2;
  const DenoiserInputs in = random_inputs(b);
  // The same inputs with one of them changed: the SSC, the DSC, the contact channels.
  std::map<std::string, DenoiserInputs> changed = {{"ssc", in}, {"dsc", in}, {"hoc", in}};
  changed["ssc"].ssc = torch::randn({b, 16});
  changed["dsc"].dsc = torch::randn({b, 16});
  changed["hoc"].object = in.object.clone();
  changed["hoc"].object.index_put_({torch::indexing::Slice(), torch::indexing::Slice(), 6},
                                   (torch::rand({b, 64}) > 0.5).to(torch::kFloat32));
  auto moved = [&](TouchNet& net, const std::string& input) {
    return (net->diffusion(changed.at(input)) - net->diffusion(in)).abs().max().item<float>();
  };
  for (const char* input : {"ssc", "dsc", "hoc"})
    EXPECT_GT(moved(full_net, input), 1e-5) << "the full model ignores " << input;
  for (const auto& [name, keys] : names) {
    TouchConfig a = c;
    apply_ablations({name}, a);
    const nlohmann::json j = settings_to_json(a);
    std::set<std::string> differ;
    for (const auto& [key, value] : full.items())
      if (j.at(key) != value) differ.insert(key);
    EXPECT_EQ(differ, keys) << name;
    torch::manual_seed(2);
    TouchNet net(a);
    net->eval();
    if (name == "mul")
      EXPECT_NE(shapes(net), shapes(full_net)) << "mul keeps the local blocks";
    else
      EXPECT_EQ(shapes(net), shapes(full_net)) << name << " changed the parameters";
    // What the denoiser no longer sees: the input named; for mul the DSC, which only the
    // local blocks' condition carries.
    const std::string ignored = name == "mul" ? "dsc" : name;
    for (const char* input : {"ssc", "dsc", "hoc"}) {
      if (ignored == input)
        EXPECT_LT(moved(net, input), 1e-6) << "w/o " << name << " still sees " << input;
      else
        EXPECT_GT(moved(net, input), 1e-5) << "w/o " << name << " also took away " << input;
    }
  }
  // The contact CVAEs condition on the DSC's text: not without it.
  TouchConfig no_dsc = c;
  apply_ablations({"dsc"}, no_dsc);
  torch::manual_seed(2);
  TouchNet net(no_dsc);
  net->eval();
  const auto points = torch::rand({b, 64, 6}), scale = torch::rand({b, 1}),
             z = torch::randn({b, 4});
  auto logits = [&](TouchNet& n, const torch::Tensor& text) {
    auto [local, cond] = n->object_cvae->condition(points, scale, text);
    return n->object_cvae->decode(local, cond, z);
  };
  const auto t1 = torch::randn({b, 16}), t2 = torch::randn({b, 16});
  EXPECT_LT((logits(net, t1) - logits(net, t2)).abs().max().item<float>(), 1e-6);
  EXPECT_GT((logits(full_net, t1) - logits(full_net, t2)).abs().max().item<float>(), 1e-5);
  EXPECT_THROW(apply_ablations({"tta"}, no_dsc), std::invalid_argument);
}

TEST(TextHash, WordsBigramsAndPlaceholders) {
  const auto a = text_hash_tokens("Press [hand_contact] on the LID.", 1 << 20);
  ASSERT_EQ(a.size(), 2u * 5 - 1);  // 5 words, 4 bigrams
  EXPECT_EQ(a, text_hash_tokens("press   [hand_contact] on the lid", 1 << 20));
  EXPECT_EQ(text_hash_tokens("lid", 1 << 20)[0], a[8]);  // the word "lid", last
  EXPECT_NE(a[0], a[2]);
  EXPECT_TRUE(text_hash_tokens("  ,. ", 64).empty());
  for (auto t : text_hash_tokens("a b c d e f g", 7)) EXPECT_TRUE(t >= 0 && t < 7);
  EXPECT_THROW(text_hash_tokens("x", 0), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi::touch
