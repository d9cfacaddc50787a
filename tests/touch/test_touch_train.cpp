// `freehoi train` (systems/touch/touch_train.*) on a small store the HOI demo graph makes from
// two spheres: the loss falls on a tiny set, the same seed gives the same run, a resumed run
// equals an uninterrupted one, and bad inputs are clear errors.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "components/captions.hpp"
#include "components/catalog.hpp"
#include "components/contact_maps.hpp"
#include "components/hand_vertices.hpp"
#include "components/mano_params.hpp"
#include "components/object_points.hpp"
#include "components/predicted_contacts.hpp"
#include "components/split.hpp"
#include "engine/cancellation.hpp"
#include "engine/entity_record.hpp"
#include "engine/failure.hpp"
#include "engine/provenance.hpp"
#include "engine/registry.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "graphs/generate.hpp"
#include "graphs/hoi_demo.hpp"
#include "graphs/import_meshes.hpp"
#include "product_util.hpp"
#include "systems/data/feature_file.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/hand_model.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/mesh/seal.hpp"
#include "systems/touch/touch_config_json.hpp"
#include "systems/touch/touch_data.hpp"
#include "systems/touch/touch_model.hpp"
#include "systems/touch/touch_train.hpp"

namespace freehoi {
namespace {
namespace fs = std::filesystem;

constexpr int kPoints = 256;

// Six samples: two spheres (3 and 5 cm) x poke, push, lift, with captions. Made once per build
// of this binary and shared by its test processes (test::build_once): under AddressSanitizer
// the HOI demo graph takes most of a minute.
class TouchTrain : public ::testing::Test {
 protected:
  // The folder with `objects` (the imported spheres) and `hoi` (the captioned samples).
  static const fs::path& set() {
    static const fs::path dir = test::build_once("touch-set", [](const std::string& tmp) {
      const fs::path d = tmp;
      fs::create_directories(d / "meshes");
      test::write_sphere_obj(d / "meshes/small.obj", 0.03, 2);
      test::write_sphere_obj(d / "meshes/large.obj", 0.05, 2);
      ImportMeshesOptions imp;
      imp.input_dir = d / "meshes";
      imp.store_dir = d / "objects";
      imp.run.progress = false;
      imp.sample.num_points = kPoints;
      if (import_meshes(imp).failed != 0) throw std::runtime_error("import of the spheres failed");
      HoiDemoOptions h;
      h.objects_store = d / "objects";
      h.out_store = d / "hoi";
      h.run.progress = false;
      if (build_hoi_demo(h).written != 6u) throw std::runtime_error("the HOI demo wrote != 6");
    });
    return dir;
  }

  // Generation from RUN for every sample of the set (both splits), without progress, and
  // without settling (push-out and contact closing have tests of their own; on a tiny model's
  // hands they take most of the time under the sanitizers).
  static GenerateOptions every_sample(const std::string& run) {
    GenerateOptions g;
    g.model_run = run;
    g.captions_store = set() / "hoi";
    g.split = "all";
    g.run.progress = false;
    g.push_out.enabled = false;
    g.contact_closing.enabled = false;
    return g;
  }

  static TouchTrainOptions tiny(const std::string& run) {
    TouchTrainOptions o;
    o.data_store = set() / "hoi";
    o.run_dir = run;
    o.config.object_points = kPoints;
    o.config.text_dim = 32;
    o.config.hash_buckets = 256;
    o.config.point_width = 32;
    o.config.cvae_latent = 8;
    o.config.latent = 64;
    o.config.layers = 2;
    o.config.first_local_block = 1;
    o.config.feed_forward = 128;
    o.config.local_object = 16;
    o.config.local_hand = 8;
    o.batch = 3;
    o.lr = 3e-3;
    o.refiner_lr = 1e-4;  // at 3e-3 the refiner loses the diffusion's weights it starts from
    o.run.progress = false;
    return o;
  }
};

const FacesXi& hand_faces() {
  static const HandModel model = load_hand_model("builtin-right");
  return model.faces;
}

double mean_last(const TouchTrainResult& r, const std::string& stage, int n) {
  double s = 0;
  int k = 0;
  for (auto it = r.curve.rbegin(); it != r.curve.rend() && k < n; ++it)
    if (it->stage == stage) s += it->loss, ++k;
  return s / k;
}

// The model of RUN's latest checkpoint, in a net of `config`.
touch::TouchNet load_latest(const std::string& run, const TouchConfig& config) {
  touch::TouchNet net(config);
  std::ifstream latest(run + "/latest");
  std::string name;
  latest >> name;
  torch::load(net, run + "/checkpoints/" + name + "/model.pt");
  return net;
}

double first_of(const TouchTrainResult& r, const std::string& stage) {
  for (const auto& s : r.curve)
    if (s.stage == stage) return s.loss;
  return NAN;
}

// A numeric run of ~45 s: not under the sanitizers (the other tests here run the same training
// and generation code under them, on fewer steps).
TEST_F(TouchTrain, TinySetIsLearned) {
  if (FREEHOI_SANITIZED)
    GTEST_SKIP()
        << "a long numeric run; the sanitizers cover this code in the other TouchTrain tests";
  test::TempDir run;
  auto o = tiny(run / "run");
  o.stage = "all";
  o.epochs = 250;  // 2 steps an epoch: 500 steps a stage
  o.checkpoint_every = 1000;
  const TouchTrainResult r = train_touch(o);
  ASSERT_TRUE(r.finished);
  EXPECT_EQ(r.samples, 6u);
  EXPECT_EQ(r.steps_done, 1500);
  const double c0 = first_of(r, "cvae"), c1 = mean_last(r, "cvae", 10);
  const double d0 = first_of(r, "diffusion"), d1 = mean_last(r, "diffusion", 10);
  const double f0 = first_of(r, "refiner"), f1 = mean_last(r, "refiner", 10);
  // The refiner's terms over its first and last 100 steps (the batches' random diffusion steps
  // make single steps noisy).
  double phys0 = 0, phys1 = 0, simple0 = 0, simple1 = 0;
  for (int i = 0; i < 100; ++i) {
    phys0 += r.curve[1000 + i].terms[2] / 100;
    simple0 += r.curve[1000 + i].terms[0] / 100;
    phys1 += r.curve[r.curve.size() - 1 - i].terms[2] / 100;
    simple1 += r.curve[r.curve.size() - 1 - i].terms[0] / 100;
  }
  std::printf(
      "cvae loss %.4g -> %.4g, diffusion loss %.4g -> %.4g, refiner loss %.4g -> %.4g "
      "(physics %.4g -> %.4g, simple %.4g -> %.4g)\n",
      c0, c1, d0, d1, f0, f1, phys0, phys1, simple0, simple1);
  EXPECT_LT(c1, c0 / 3) << "cvae " << c0 << " -> " << c1;
  EXPECT_LT(d1, d0 / 10) << "diffusion " << d0 << " -> " << d1;
  EXPECT_TRUE(fs::exists(run / "run/loss.png"));
  EXPECT_GT(fs::file_size(run / "run/loss.png"), 1000u);
  std::ifstream csv(run / "run/loss.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "step,stage,loss,term0,term1,term2");

  // Generated hands on the training objects, against their targets (vertex error, mm), with
  // PD and PV: the model's own hands, with and without the refiner's pass, no test-time
  // adaptation.
  StoreReader gt(set() / "hoi", component_catalog());
  struct Quality {
    double mpvpe_mm = 0, pd_cm = 0, pv_cm3 = 0;
  };
  auto measure = [&](const std::string& store) {
    StoreReader gen(store, component_catalog());
    Quality q;
    for (EntityId id : gt.ids()) {
      EXPECT_TRUE(gen.contains(id)) << id;
      EntityRecord a(id), b(id);
      gen.read(id, a);
      gt.read(id, b);
      const auto& va = a.find<HandVertices>()->vertices;
      const auto& vb = b.find<HandVertices>()->vertices;
      const ObjectMesh object = seal_mesh(*b.find<ObjectMesh>());
      q.mpvpe_mm += 1000.0 * (va - vb).rowwise().norm().mean() / 6;
      q.pd_cm += penetration_depth_cm(va, object) / 6;
      q.pv_cm3 += penetration_volume_cm3(seal_mesh(ObjectMesh{va, hand_faces(), {}}), object) / 6;
    }
    return q;
  };
  GenerateOptions g;
  g.model_run = run / "run";
  g.captions_store = set() / "hoi";
  g.split = "all";
  g.run.progress = false;
  g.tta = false;
  g.refiner = false;
  g.out_store = run / "generated-norefiner";
  ASSERT_EQ(generate_store(g).written, 6u);
  g.refiner = true;
  g.out_store = run / "generated";
  const GenerateResult gr = generate_store(g);
  ASSERT_EQ(gr.written, 6u);
  EXPECT_TRUE(gr.refined);
  const Quality raw = measure(run / "generated-norefiner"), refined = measure(run / "generated");
  std::printf(
      "generated hands against their training targets: without the refiner MPVPE %.2f mm, "
      "PD %.3f cm, PV %.3f cm3; with it %.2f mm, %.3f cm, %.3f cm3\n",
      raw.mpvpe_mm, raw.pd_cm, raw.pv_cm3, refined.mpvpe_mm, refined.pd_cm, refined.pv_cm3);
  EXPECT_LT(raw.mpvpe_mm, 10.0);  // 7.7 mm here; the targets span several cm
  // The refiner's pass does no harm here (measured: 6.75 mm, PD 0.007 -> 0.000 cm, PV 0.003 ->
  // 0.000 cm3; at refiner_physics 1 it moved the hands to 19.8 mm, PD 0.63 cm, PV 16 cm3).
  EXPECT_LT(refined.mpvpe_mm, 10.0);
  EXPECT_LE(refined.pd_cm, raw.pd_cm + 1e-3);
  EXPECT_LE(refined.pv_cm3, raw.pv_cm3 + 1e-3);
  StoreReader gen(run / "generated", component_catalog());

  // The same with test-time adaptation (200 iterations; the default is the paper's 500). These
  // hands barely penetrate (PD ~0.006 cm), so this checks that it does no harm: no deeper, still
  // near the targets; its lowering of PD and PV is tested on the bunny (test_refine_hand.cpp). The
  // contact CVAEs' maps are kept beside the computed ones.
  g.tta = true;
  g.tta_refinement.iterations = 200;
  g.out_store = run / "generated-tta";
  ASSERT_EQ(generate_store(g).written, 6u);
  StoreReader tta(g.out_store, component_catalog());
  double pd[2] = {0, 0}, pv[2] = {0, 0}, tta_mm = 0;
  for (EntityId id : gt.ids()) {
    EntityRecord r[2] = {EntityRecord(id), EntityRecord(id)}, b(id);
    gen.read(id, r[0]);
    tta.read(id, r[1]);
    gt.read(id, b);
    const ObjectMesh object = seal_mesh(*b.find<ObjectMesh>());
    for (int k = 0; k < 2; ++k) {
      const PointsXf& v = r[k].find<HandVertices>()->vertices;
      pd[k] += penetration_depth_cm(v, object) / 6;
      pv[k] += penetration_volume_cm3(seal_mesh(ObjectMesh{v, hand_faces(), {}}), object) / 6;
    }
    tta_mm += 1000.0 *
              (r[1].find<HandVertices>()->vertices - b.find<HandVertices>()->vertices)
                  .rowwise()
                  .norm()
                  .mean() /
              6;
    const auto* predicted = r[1].find<PredictedContacts>();
    ASSERT_NE(predicted, nullptr);
    EXPECT_EQ(predicted->model, "touch-cvae");
    EXPECT_EQ(predicted->object.size(), static_cast<std::size_t>(kPoints));
    EXPECT_EQ(predicted->hand.size(),
              static_cast<std::size_t>(r[1].find<HandVertices>()->vertices.rows()));
  }
  std::printf("test-time adaptation: PD %.3f -> %.3f cm, PV %.3f -> %.3f cm3, MPVPE %.2f mm\n",
              pd[0], pd[1], pv[0], pv[1], tta_mm);
  EXPECT_LE(pd[1], pd[0] + 1e-3);
  EXPECT_LE(pv[1], pv[0] + 1e-3);
  EXPECT_LT(tta_mm, 12.0);  // 8.6 mm here
}

// The training set is streamed: the index pass keeps ids (and one mesh per distinct object);
// read() gives the samples at the positions asked, as the store holds them.
TEST_F(TouchTrain, SampleSourceReadsTheBatchesSamplesFromTheStore) {
  const auto labelled = labelled_hand("builtin-right");
  const std::vector<int>& labels = labelled->labels;
  TouchSampleSource all((set() / "hoi").string(), kPoints, labels, 0, true);
  ASSERT_EQ(all.size(), 6u);
  EXPECT_TRUE(all.skipped().empty());
  EXPECT_EQ(all.meshes().size(), 2u);  // six interactions, two spheres

  StoreReader store(set() / "hoi", component_catalog());
  std::size_t train = 0;
  for (EntityId id : store.ids()) {
    EntityRecord r(id);
    store.read(id, r);
    const auto* sp = r.find<Split>();
    if (!sp || sp->split == static_cast<std::uint8_t>(SplitKind::kTrain)) ++train;
  }
  TouchSampleSource train_only((set() / "hoi").string(), kPoints, labels,
                               static_cast<std::uint8_t>(SplitKind::kTrain));
  EXPECT_EQ(train_only.size(), train);
  EXPECT_TRUE(train_only.meshes().empty());  // not asked for

  Registry batch;
  const std::vector<EntityId> ids = all.read({4, 1, 4}, batch);
  ASSERT_EQ(ids, (std::vector<EntityId>{all.id(4), all.id(1), all.id(4)}));
  EXPECT_EQ(batch.size(), 2u);
  std::vector<TouchSample> got;
  for (EntityId id : ids) got.push_back(all.sample(RegistryAccess(batch, batch.slot(id))));
  for (std::size_t k = 0; k < got.size(); ++k) {
    const TouchSample& s = got[k];
    EXPECT_EQ(s.id, all.id(k == 1 ? 1 : 4));
    EntityRecord r(s.id);
    store.read(s.id, r);
    ASSERT_TRUE(r.find<ObjectPoints>() && r.find<ManoParams>() && r.find<ContactMaps>() &&
                r.find<Captions>() && r.find<ObjectMesh>());
    const auto& pts = *r.find<ObjectPoints>();
    const auto& mano = *r.find<ManoParams>();
    const auto& maps = *r.find<ContactMaps>();
    ASSERT_EQ(s.points.size(), 3u * kPoints);
    for (int i = 0; i < kPoints; ++i)
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(s.points[3 * i + c], pts.points(i, c));
        EXPECT_EQ(s.normals[3 * i + c], pts.normals(i, c));
      }
    EXPECT_EQ(s.scale_m, pts.scale_m);
    EXPECT_EQ(s.object_contact, maps.object);
    EXPECT_EQ(s.hand_contact, maps.hand);
    for (int i = 0; i < 10; ++i) EXPECT_EQ(s.hand[i], mano.beta[i]);
    for (int i = 0; i < 45; ++i) EXPECT_EQ(s.hand[10 + i], mano.hand_pose[i]);
    for (int i = 0; i < 3; ++i) EXPECT_EQ(s.hand[58 + i], mano.transl[i]);
    // The part mask: the vertices of the parts the DSC names.
    const auto& caps = *r.find<Captions>();
    EXPECT_EQ(s.ssc, caps.ssc);
    const std::array<bool, kHandParts> named = hand_parts_named(caps.dsc_hand_contact);
    std::size_t on = 0;
    for (std::size_t v = 0; v < labels.size(); ++v) {
      EXPECT_EQ(s.hand_part_mask[v], named[static_cast<std::size_t>(labels[v])] ? 1 : 0);
      on += s.hand_part_mask[v];
    }
    EXPECT_GT(on, 0u);
    ASSERT_TRUE(s.mesh);
    EXPECT_EQ(s.mesh->vertices.rows(), r.find<ObjectMesh>()->vertices.rows());
  }
  EXPECT_EQ(got[0].mesh, got[2].mesh);  // the same sample, the same pooled mesh
  EXPECT_THROW(all.read({6}, batch), std::out_of_range);
  // An entity that is not the sample the index pass found (here: its contact maps gone) is a
  // clear error naming it, not a crash.
  batch.remove<ContactMaps>(ids[1]);
  try {
    all.sample(RegistryAccess(batch, batch.slot(ids[1])));
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("entity " + std::to_string(ids[1])), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ContactMaps missing"), std::string::npos) << e.what();
  }
}

TEST_F(TouchTrain, ResumeEqualsAnUninterruptedRunAndTheSameSeedTheSameRun) {
  test::TempDir run;
  auto whole = tiny(run / "whole");
  whole.epochs = 3;  // 6 steps a stage, 18 in all (cvae, diffusion, refiner)
  whole.checkpoint_every = 4;
  // With the rate's warm-up and decay and the weights' average, whose state a resumed run
  // must restore (ema.pt) or recompute (the step's rate).
  whole.lr_warmup = 0.2;
  whole.lr_decay = "cosine";
  whole.ema_decay = 0.99;
  const TouchTrainResult a = train_touch(whole);
  ASSERT_TRUE(a.finished);
  ASSERT_EQ(a.curve.size(), 18u);
  EXPECT_EQ(a.curve[17].stage, "refiner");
  EXPECT_EQ(a.curve[17].terms.size(), 3u);
  // The training graph, from the systems' declarations: the store's reader serial and apart,
  // collate apart (both overlap the step), the checkpoint with the step whose model it reads.
  EXPECT_EQ(a.graph, (std::vector<std::vector<std::string>>{
                         {"read_batch"}, {"collate"}, {"train_step", "checkpoint"}}));

  // Interrupted after 11 steps: the last checkpoint is at step 8, inside the diffusion stage
  // (checkpoints at 4, 6 = the end of the cvae stage, 8), so the optimizer's state is restored.
  // Resumed, then interrupted again after step 17: the checkpoint at 16 is inside the refiner
  // stage (started at 12), which must not start over from the diffusion's weights.
  // On two threads where the whole run had one: each step's two micro-batches side by side,
  // drawing from their own generators, give the same numbers.
  auto cut = tiny(run / "cut");
  cut.epochs = 3;
  cut.checkpoint_every = 4;
  cut.lr_warmup = whole.lr_warmup;
  cut.lr_decay = whole.lr_decay;
  cut.ema_decay = whole.ema_decay;
  cut.stop_after = 11;
  cut.run.threads = 2;
  const TouchTrainResult b1 = train_touch(cut);
  EXPECT_FALSE(b1.finished);
  cut.run.resume = true;
  cut.epochs = 99;  // not in `given`: a resumed run keeps its own settings
  cut.stop_after = 9;
  const TouchTrainResult b2 = train_touch(cut);
  EXPECT_FALSE(b2.finished);
  EXPECT_EQ(b2.steps_done, 17);
  cut.stop_after = -1;
  const TouchTrainResult b = train_touch(cut);
  ASSERT_TRUE(b.finished);
  ASSERT_EQ(b.curve.size(), a.curve.size());
  for (std::size_t i = 0; i < a.curve.size(); ++i) {
    EXPECT_EQ(a.curve[i].loss, b.curve[i].loss) << "step " << a.curve[i].step;
    EXPECT_EQ(a.curve[i].stage, b.curve[i].stage);
  }
  // The same weights at the end.
  auto load = [](const std::string& run_dir) {
    std::ifstream in(run_dir + "/latest");
    std::string name;
    in >> name;
    touch::TouchNet net(tiny("").config);
    torch::load(net, run_dir + "/checkpoints/" + name + "/model.pt");
    return net;
  };
  auto wa = load(run / "whole"), wb = load(run / "cut");
  auto pa = wa->named_parameters(), pb = wb->named_parameters();
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
  // Only the last two checkpoints are kept.
  int kept = 0;
  for (const auto& e : fs::directory_iterator(run / "whole/checkpoints")) kept += e.is_directory();
  EXPECT_EQ(kept, 2);

  // Generation from the run: deterministic whatever the thread count.
  std::string bytes[2];
  for (int threads : {1, 2}) {
    GenerateOptions g;
    g.model_run = run / "whole";
    g.captions_store = set() / "hoi";
    g.split = "all";
    g.samples = 2;
    // Cheap under the sanitizers (TinySetIsLearned runs the paper's 500), settling included.
    g.tta_refinement.iterations = 5;
    g.push_out.refine.iterations = 5;
    g.contact_closing.refine.iterations = 5;
    g.run.threads = threads;
    g.out_store = run / ("gen" + std::to_string(threads));
    g.run.progress = false;
    const GenerateResult gr = generate_store(g);
    ASSERT_EQ(gr.written, 12u);
    EXPECT_TRUE(gr.refined);  // the run trained its refiner
    StoreReader r(g.out_store, component_catalog());
    auto ids = r.ids();
    std::sort(ids.begin(), ids.end());
    ASSERT_EQ(ids.size(), 12u);
    for (EntityId id : ids) {
      EntityRecord e(id);
      r.read(id, e);
      const auto* m = e.find<ManoParams>();
      bytes[threads - 1].append(reinterpret_cast<const char*>(m), sizeof(ManoParams));
    }
  }
  EXPECT_EQ(bytes[0], bytes[1]);

  // Guidance reaches the sampler: w = 0 (the text dropped) and w = 3 give other hands than
  // the conditional sampler (w = 1, the default), and Provenance records w.
  {
    std::string hands[3];
    const double weights[3] = {1, 0, 3};
    for (int k = 0; k < 3; ++k) {
      GenerateOptions g = every_sample(run / "whole");
      g.tta = false;
      g.guidance = weights[k];
      g.out_store = run / ("gen-guidance" + std::to_string(k));
      ASSERT_EQ(generate_store(g).written, 6u);
      StoreReader r(g.out_store, component_catalog());
      auto ids = r.ids();
      std::sort(ids.begin(), ids.end());
      for (EntityId id : ids) {
        EntityRecord e(id);
        r.read(id, e);
        hands[k].append(reinterpret_cast<const char*>(e.find<ManoParams>()), sizeof(ManoParams));
        if (id != ids[0]) continue;
        bool recorded = false;
        for (const std::string& p : e.find<Provenance>()->params) {
          const auto j = nlohmann::json::parse(p);
          if (!j.contains("guidance")) continue;
          recorded = true;
          EXPECT_EQ(j["guidance"].get<double>(), weights[k]) << p;
        }
        EXPECT_TRUE(recorded) << "no system recorded guidance";
      }
    }
    EXPECT_NE(hands[1], hands[0]);
    EXPECT_NE(hands[2], hands[0]);
    EXPECT_NE(hands[2], hands[1]);
  }

  // Interrupted (SIGINT's flag set before it starts): generate says so, and the command exits
  // 130 on it.
  {
    GenerateOptions g = every_sample(run / "whole");
    g.tta = false;
    g.out_store = run / "gen-interrupted";
    request_interrupt();
    const GenerateResult gr = generate_store(g);
    clear_interrupt();
    EXPECT_TRUE(gr.interrupted);
    EXPECT_LT(gr.written, 6u);
  }

  // From an objects store and one text: the parts the text names are the hand's part mask.
  {
    GenerateOptions g;
    g.model_run = run / "whole";
    g.objects_store = set() / "objects";
    g.text = "press the ball with the index pad and zorbify it";
    g.out_store = run / "gen-text";
    g.run.progress = false;
    const GenerateResult gr = generate_store(g);
    ASSERT_EQ(gr.written, 2u);
    // The run kept its captions' words (RUN/vocabulary.json); generation names those of the
    // text outside them. Both against the words split here with a regular expression from the
    // training store's captions.
    std::set<std::string> trained;
    {
      StoreReader hoi(set() / "hoi", component_catalog());
      const std::regex word("[A-Za-z0-9_\\[\\]]+");
      for (EntityId id : hoi.ids()) {
        EntityRecord e(id);
        hoi.read(id, e);
        const Captions& c = *e.find<Captions>();
        std::string text =
            c.ssc + " " + c.dsc_general + " " + c.dsc_physical + " " + c.dsc_obj_contact;
        for (const auto& h : c.dsc_hand_contact) text += " " + h;
        for (std::sregex_iterator it(text.begin(), text.end(), word), end; it != end; ++it) {
          std::string w = it->str();
          std::transform(w.begin(), w.end(), w.begin(), ::tolower);
          trained.insert(w);
        }
      }
    }
    std::ifstream vocabulary_file(run / "whole/vocabulary.json");
    ASSERT_TRUE(vocabulary_file) << "the run kept no vocabulary.json";
    EXPECT_EQ(nlohmann::json::parse(vocabulary_file).at("words").get<std::set<std::string>>(),
              trained);
    std::set<std::string> unseen;
    for (const char* w : {"press", "the", "ball", "with", "index", "pad", "and", "zorbify", "it"})
      if (!trained.count(w)) unseen.insert(w);
    EXPECT_TRUE(unseen.count("zorbify"));
    EXPECT_TRUE(gr.unseen.known);
    EXPECT_EQ(gr.unseen.words, unseen);
    EXPECT_EQ(gr.unseen.captions, 2u);  // one per object
    EXPECT_EQ(gr.unseen.with_unseen, 2u);
    StoreReader r(g.out_store, component_catalog());
    for (EntityId id : r.ids()) {
      EntityRecord e(id);
      r.read(id, e);
      ASSERT_NE(e.find<HandVertices>(), nullptr);
      EXPECT_EQ(e.find<Captions>()->dsc_hand_contact, std::vector<std::string>{"index pad"});
      EXPECT_NE(e.find<SourceFile>()->key.find("#text:press the ball"), std::string::npos);
    }
    g.objects_store.clear();
    EXPECT_THROW(generate_store(g), std::runtime_error);  // neither --captions nor --objects
  }

  // A run with another seed differs.
  auto other = tiny(run / "other");
  other.epochs = 1;
  other.seed = 7;
  const TouchTrainResult c = train_touch(other);
  EXPECT_NE(c.curve[0].loss, a.curve[0].loss);
}

// The rate schedule reaches Adam, and a stage with ema_decay ends on its weights' average
// (lr_schedule.hpp, weight_average.hpp), four steps of the cvae stage. Adam's first step moves
// each parameter by lr · g / (|g| + 1e-8), about lr, whatever its gradient g: a warm-up over two
// steps halves it, so the first weights of two runs from the same seed are lr / 2 apart at
// most. The average, written again from its formula over the weights after each step (one
// resumed call a step), is what the stage keeps; training itself (the losses) is unchanged.
TEST_F(TouchTrain, WarmUpSetsEachStepsRateAndAStageKeepsItsWeightAverage) {
  test::TempDir run;
  auto cvae = [&](const std::string& name) {
    auto o = tiny(run / name);
    o.stage = "cvae";
    o.epochs = 2;  // 6 samples, batch 3: 4 steps
    o.checkpoint_every = 1;
    return o;
  };
  auto plain = cvae("plain");
  plain.stop_after = 1;
  std::vector<std::vector<torch::Tensor>> after;  // the weights after steps 1 .. 4
  TouchTrainResult p;
  for (int k = 0; k < 4; ++k) {
    p = train_touch(plain);
    plain.run.resume = true;
    std::vector<torch::Tensor> w;
    for (const auto& t : load_latest(run / "plain", tiny("").config)->parameters())
      w.push_back(t.detach().to(torch::kDouble));
    after.push_back(w);
  }
  ASSERT_TRUE(p.finished);
  ASSERT_EQ(p.curve.size(), 4u);

  auto warm = cvae("warm");
  warm.lr_warmup = 0.5;
  warm.stop_after = 1;
  ASSERT_EQ(train_touch(warm).steps_done, 1);
  double apart = 0;
  {
    std::size_t i = 0;
    for (const auto& t : load_latest(run / "warm", tiny("").config)->parameters())
      apart = std::max(apart,
                       (after[0][i++] - t.detach().to(torch::kDouble)).abs().max().item<double>());
  }
  EXPECT_NEAR(apart, 0.5 * warm.lr, 1e-3 * warm.lr);

  auto averaged = cvae("ema");
  averaged.ema_decay = 0.9;
  const TouchTrainResult e = train_touch(averaged);
  ASSERT_EQ(e.curve.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_EQ(e.curve[k].loss, p.curve[k].loss) << "step " << k + 1;
  std::vector<torch::Tensor> want = after[0];
  for (std::size_t u = 2; u <= 4; ++u) {
    const double d = std::min(0.9, (1.0 + u) / (10.0 + u));
    for (std::size_t i = 0; i < want.size(); ++i) want[i] = d * want[i] + (1 - d) * after[u - 1][i];
  }
  double off = 0, from_last = 0;
  std::size_t i = 0;
  for (const auto& t : load_latest(run / "ema", tiny("").config)->parameters()) {
    const torch::Tensor got = t.detach().to(torch::kDouble);
    off = std::max(off, (got - want[i]).abs().max().item<double>());
    from_last = std::max(from_last, (got - after[3][i]).abs().max().item<double>());
    ++i;
  }
  EXPECT_LT(off, 1e-6);
  EXPECT_GT(from_last, 1e-4);  // not the last weights
}

TEST_F(TouchTrain, CorruptCheckpointIsAClearError) {
  test::TempDir run;
  auto o = tiny(run / "run");
  o.epochs = 1;
  o.stage = "cvae";
  train_touch(o);
  std::ifstream in(run / "run/latest");
  std::string name;
  in >> name;
  const std::string model = run / ("run/checkpoints/" + name + "/model.pt");
  fs::resize_file(model, fs::file_size(model) / 2);
  o.run.resume = true;
  try {
    train_touch(o);
    FAIL() << "a truncated checkpoint was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("model.pt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("is corrupt"), std::string::npos) << e.what();
  }
}

// Bytes flipped inside a checkpoint's files load silently in libtorch (it does not check its
// archive's CRCs): the checksums state.json records catch them, naming the file, for --resume
// and for generate alike; an empty rng.pt is named too. A resumed run refuses a setting given
// again with another value instead of ignoring it.
TEST_F(TouchTrain, FlippedCheckpointBytesAndChangedSettingsAreRefused) {
  test::TempDir run;
  auto o = tiny(run / "run");
  o.epochs = 1;
  o.stage = "cvae";
  train_touch(o);
  std::ifstream in(run / "run/latest");
  std::string name;
  in >> name;
  const fs::path ckpt = fs::path(run / "run/checkpoints") / name;
  const nlohmann::json state = nlohmann::json::parse(std::ifstream(ckpt / "state.json"));
  for (const char* f : {"model.pt", "optimizer.pt", "rng.pt"})
    EXPECT_EQ(state["sha256"][f].get<std::string>().size(), 64u) << f;
  auto read = [](const fs::path& p) {
    std::ifstream i(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(i), {});
  };
  auto refused = [&](const std::function<void()>& run_it, const std::string& file,
                     const std::string& why) {
    try {
      run_it();
      ADD_FAILURE() << file << ": accepted (" << why << ")";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  };
  auto resume = [&] {
    auto r = o;
    r.run.resume = true;
    train_touch(r);
  };
  auto generate = [&] {
    GenerateOptions g = every_sample(run / "run");
    g.out_store = run / "gen";
    g.samples = 1;
    g.tta_refinement.iterations = 1;
    fs::remove_all(g.out_store);
    generate_store(g);
  };
  for (const char* f : {"model.pt", "optimizer.pt"}) {
    const std::string original = read(ckpt / f);
    std::string bytes = original;
    for (std::size_t k = 0; k < 256; ++k) bytes[bytes.size() / 2 + k] ^= static_cast<char>(0x5a);
    std::ofstream(ckpt / f, std::ios::binary) << bytes;
    refused(resume, (ckpt / f).string(), "is corrupt");
    if (std::string(f) == "model.pt") refused(generate, (ckpt / f).string(), "is corrupt");
    std::ofstream(ckpt / f, std::ios::binary) << original;
  }
  const std::string rng = read(ckpt / "rng.pt");
  std::ofstream(ckpt / "rng.pt", std::ios::trunc);  // empty
  refused(resume, (ckpt / "rng.pt").string(), "is corrupt");
  std::ofstream(ckpt / "rng.pt", std::ios::binary) << rng;
  generate();  // restored: generation reads it again

  // Settings given again on --resume: the same value is fine, another is refused by name.
  auto again = o;
  again.run.resume = true;
  again.epochs = 1;
  again.given = {"epochs", "model/latent", "data"};
  EXPECT_NO_THROW(train_touch(again));
  again.epochs = 5;
  refused([&] { train_touch(again); }, "epochs", "was 1 there");
  again.epochs = 1;
  again.config.latent = 32;
  refused([&] { train_touch(again); }, "model/latent", "but is 32 here");
}

// The refiner stage: it trains the refiner alone, started from a copy of the trained
// diffusion transformer, with everything else frozen; generation applies it when the run
// trained it (not with --no-refiner, nor from a checkpoint before the stage); --stage refiner
// --from RUN starts a new run from RUN's model.
TEST_F(TouchTrain, RefinerStageTrainsOnlyTheRefinerFromTheFrozenDiffusion) {
  test::TempDir run;
  auto o = tiny(run / "run");
  o.epochs = 2;  // 4 steps a stage: checkpoints 8 (end of diffusion) and 12 (end of refiner) kept
  o.checkpoint_every = 4;
  const TouchTrainResult r = train_touch(o);
  ASSERT_TRUE(r.finished);
  ASSERT_EQ(r.curve.size(), 12u);
  for (std::size_t i = 8; i < 12; ++i) {
    EXPECT_EQ(r.curve[i].stage, "refiner");
    ASSERT_EQ(r.curve[i].terms.size(), 3u);
    EXPECT_GT(r.curve[i].terms[2], 0) << "the physical losses are part of the refiner's loss";
    EXPECT_NEAR(r.curve[i].loss,
                5.0 * r.curve[i].terms[0] + 0.1 * r.curve[i].terms[1] + 0.1 * r.curve[i].terms[2],
                1e-5 * r.curve[i].loss);
  }
  auto load = [](const fs::path& file) {
    touch::TouchNet net(tiny("").config);
    torch::load(net, file.string());
    return net;
  };
  auto before = load(run / "run/checkpoints/step-00000008/model.pt");
  auto after = load(run / "run/checkpoints/step-00000012/model.pt");
  auto pb = before->named_parameters(), pa = after->named_parameters();
  int refiner_changed = 0;
  for (const auto& item : pb) {
    if (item.key().rfind("refiner.", 0) == 0) {
      refiner_changed += !torch::equal(item.value(), pa[item.key()]);
      continue;
    }
    EXPECT_TRUE(torch::equal(item.value(), pa[item.key()])) << item.key() << " is not frozen";
  }
  EXPECT_GT(refiner_changed, 10);
  // It started from the diffusion's weights: 4 Adam steps at the refiner's lr move a weight by
  // at most 4 * 3.2 * lr (Kingma & Ba's bound on a step, lr (1 - b1) / sqrt(1 - b2)), while a
  // fresh refiner is far from the diffusion.
  auto distance = [](touch::TouchNet& net) {
    auto d = net->diffusion->named_parameters(), f = net->refiner->named_parameters();
    double worst = 0;
    for (const auto& item : d)
      worst = std::max(worst, (item.value() - f[item.key()]).abs().max().item<double>());
    return worst;
  };
  std::printf("refiner: at most %.4g from the diffusion after 4 steps (untrained: %.3g)\n",
              distance(after), distance(before));
  EXPECT_LT(distance(after), 4 * 3.2 * o.refiner_lr);
  EXPECT_GT(distance(after), 0);
  EXPECT_GT(distance(before), 0.1);  // the untrained refiner of the diffusion stage's checkpoint

  // Generation applies the trained refiner; --no-refiner and an earlier checkpoint do not.
  auto generate = [&](const std::string& out, bool refiner, const std::string& checkpoint) {
    GenerateOptions g;
    g.model_run = run / "run";
    g.checkpoint = checkpoint;
    g.captions_store = set() / "hoi";
    g.split = "all";
    g.tta = false;
    g.refiner = refiner;
    g.out_store = run / out;
    g.run.progress = false;
    const GenerateResult res = generate_store(g);
    EXPECT_EQ(res.written, 6u);
    std::vector<ManoParams> hands;
    StoreReader rd(g.out_store, component_catalog());
    auto ids = rd.ids();
    std::sort(ids.begin(), ids.end());
    for (EntityId id : ids) {
      EntityRecord e(id);
      rd.read(id, e);
      hands.push_back(*e.find<ManoParams>());
    }
    return std::make_pair(res.refined, hands);
  };
  const auto with = generate("with", true, ""), without = generate("without", false, ""),
             early = generate("early", true, "step-00000008");
  EXPECT_TRUE(with.first);
  EXPECT_FALSE(without.first);
  EXPECT_FALSE(early.first);
  ASSERT_EQ(with.second.size(), without.second.size());
  double moved = 0;
  for (std::size_t i = 0; i < with.second.size(); ++i)
    for (int k = 0; k < 3; ++k)
      moved = std::max(
          moved, std::abs(double(with.second[i].transl[k]) - double(without.second[i].transl[k])));
  EXPECT_GT(moved, 1e-6) << "the refiner's pass changed nothing";

  // --stage refiner --from RUN: a new run whose first model is RUN's; only the refiner trains.
  auto from = tiny(run / "from");
  from.stage = "refiner";
  from.init_from = run / "run";
  from.epochs = 1;
  from.config.latent = 999;  // ignored: the model config is RUN's
  const TouchTrainResult rf = train_touch(from);
  ASSERT_TRUE(rf.finished);
  ASSERT_EQ(rf.curve.size(), 2u);
  EXPECT_EQ(rf.curve[0].stage, "refiner");
  auto fresh = load(run / "from/checkpoints/step-00000002/model.pt");
  auto pf = fresh->named_parameters();
  for (const auto& item : pa) {
    if (item.key().rfind("refiner.", 0) != 0) {
      EXPECT_TRUE(torch::equal(item.value(), pf[item.key()])) << item.key();
    }
  }
}

TEST_F(TouchTrain, TextFeaturesFromOutsideTrainTheProjectionAndDriveGeneration) {
  // A feature file as h5py writes it (24-d rows by entity id; one sample has no dsc row): the
  // run projects them (TextProjection) instead of the built-in encoder, skips the sample
  // without features, learns the projection, and generation needs the same kind of file.
  test::TempDir run;
  StoreReader in(set() / "hoi", component_catalog());
  const std::vector<EntityId> ids = in.ids();
  {
    std::ofstream f(run / "ids.txt");
    for (EntityId id : ids) f << id << "\n";
  }
  std::string out;
  ASSERT_EQ(test::run_python("write_text_features.py",
                             (run / "ids.txt") + " " + (run / "text.h5") + " 24 2", &out),
            0)
      << out;
  auto o = tiny(run / "run");
  o.text_features = run / "text.h5";
  o.epochs = 2;
  o.run.resume = true;  // on a new run folder, as a requeued job starts: a fresh run
  testing::internal::CaptureStderr();
  const TouchTrainResult r = train_touch(o);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.samples, 5u);
  EXPECT_EQ(r.skipped, 1u);
  EXPECT_NE(err.find(std::to_string(ids[2]) + " "), std::string::npos) << err;
  EXPECT_NE(err.find("TextFeatures no dsc features"), std::string::npos) << err;
  std::ifstream cfg(run / "run/config.json");
  const auto config = nlohmann::json::parse(cfg);
  EXPECT_EQ(config["model"]["external_text_dim"], 24);
  EXPECT_EQ(config["text_features"], run / "text.h5");

  // The projection's weights moved from their initial values (same seed, same init).
  auto c = tiny("").config;
  c.external_text_dim = 24;
  torch::manual_seed(o.seed);
  touch::TouchNet init(c);
  touch::TouchNet trained = load_latest(run / "run", c);
  ASSERT_TRUE(trained->text_projection);
  EXPECT_EQ(trained->text_projection->parameters().front().size(1), 24);
  EXPECT_GT(
      (trained->text_projection->parameters().front() - init->text_projection->parameters().front())
          .abs()
          .max()
          .item<float>(),
      1e-4);

  GenerateOptions g = every_sample(run / "run");
  g.tta = false;
  g.text_features = run / "text.h5";
  g.out_store = run / "gen";
  const GenerateResult with = generate_store(g);
  EXPECT_EQ(with.written, 6u);
  EXPECT_EQ(with.failed, 1u);  // the sample without a dsc row
  g.text_features.clear();
  g.out_store = run / "gen-without";
  const GenerateResult without = generate_store(g);
  EXPECT_EQ(without.failed, 6u);
  StoreReader gen(run / "gen-without", component_catalog());
  EntityRecord e(gen.ids().front());
  gen.read(e.id(), e);
  ASSERT_TRUE(e.find<Failure>());
  EXPECT_EQ(e.find<Failure>()->component, "TextFeatures");
  EXPECT_NE(e.find<Failure>()->message.find("--text-features"), std::string::npos);
}

TEST_F(TouchTrain, TokenFeaturesFromOutsideArePooledByAttention) {
  // BERT-style token features as h5py writes them: features (N, 5, 16) with lengths, NaN in the
  // padding. The reader gives each id its own tokens (checked against what numpy wrote); the run
  // pools them (TokenPooling: 16-d, 8 heads) and learns the pooling; generation takes the same
  // kind of file (or vectors: one token a caption); --from it with vectors is refused.
  test::TempDir run;
  const std::vector<EntityId> ids = StoreReader(set() / "hoi", component_catalog()).ids();
  {
    std::ofstream f(run / "ids.txt");
    for (EntityId id : ids) f << id << "\n";
  }
  std::string out, vec_out;
  ASSERT_EQ(
      test::run_python("write_text_features.py",
                       (run / "ids.txt") + " " + (run / "tokens.h5") + " 16 -1 --tokens 5", &out),
      0)
      << out;
  ASSERT_EQ(test::run_python("write_text_features.py",
                             (run / "ids.txt") + " " + (run / "vectors.h5") + " 16", &vec_out),
            0)
      << vec_out;
  const auto expected = nlohmann::json::parse(out.substr(out.find('{')));
  for (const char* group : {"ssc", "dsc"}) {
    const FeatureSequences s = read_feature_sequences(run / "tokens.h5", group);
    EXPECT_TRUE(s.tokens);
    EXPECT_EQ(s.dim, 16);
    ASSERT_EQ(s.rows.size(), ids.size());
    for (EntityId id : ids) {
      const auto& want = expected[group][std::to_string(id)];
      const Eigen::VectorXd& got = s.rows.at(id);
      EXPECT_EQ(got.size(), want[0].get<int>() * 16) << group << " " << id;
      EXPECT_NEAR(got.sum(), want[1].get<double>(), 1e-4) << group << " " << id;
    }
  }
  EXPECT_THROW(read_feature_group(run / "tokens.h5", "ssc"), std::runtime_error);

  auto o = tiny(run / "run");
  o.text_features = run / "tokens.h5";
  o.epochs = 2;
  const TouchTrainResult r = train_touch(o);
  EXPECT_EQ(r.samples, 6u);
  std::ifstream cfg(run / "run/config.json");
  const auto config = nlohmann::json::parse(cfg);
  EXPECT_EQ(config["model"]["external_text_dim"], 16);
  EXPECT_EQ(config["model"]["external_text_tokens"], true);
  auto c = tiny("").config;
  c.external_text_dim = 16;
  c.external_text_tokens = true;
  torch::manual_seed(o.seed);
  touch::TouchNet init(c);
  touch::TouchNet trained = load_latest(run / "run", c);
  ASSERT_TRUE(trained->text_pooling);
  EXPECT_GT((trained->text_pooling->attention->in_proj_weight -
             init->text_pooling->attention->in_proj_weight)
                .abs()
                .max()
                .item<float>(),
            1e-4)
      << "the pooling did not learn";

  GenerateOptions g = every_sample(run / "run");
  g.tta = false;
  g.text_features = run / "tokens.h5";
  g.out_store = run / "gen";
  EXPECT_EQ(generate_store(g).written, 6u);
  g.text_features = run / "vectors.h5";  // 16 values a caption: one token, also valid
  g.out_store = run / "gen-vectors";
  EXPECT_EQ(generate_store(g).written, 6u);

  // A run --from this one with vector features is refused, naming both kinds.
  auto from = tiny(run / "from");
  from.init_from = run / "run";
  from.text_features = run / "vectors.h5";
  try {
    train_touch(from);
    ADD_FAILURE() << "--from a token-feature run with vector features was accepted";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("has 16-d text features"), std::string::npos) << what;
    EXPECT_NE(what.find("made with 16-d token text features"), std::string::npos) << what;
  }
}

TEST_F(TouchTrain, TableOneBaselinesRunFromTheSameCode) {
  // The two baselines of Table 1 on a briefly trained run. ContactGen-style: the run's contact
  // maps, the hand placed on them and optimised; its predicted contact vertices end on the
  // object, and the maps are the full model's for the same seed. Text2HOI-style: --from the
  // run, single-level transformer (no local blocks), the run's CVAEs kept, and it generates.
  test::TempDir run;
  auto o = tiny(run / "run");
  o.stage = "all";
  o.epochs = 2;
  ASSERT_TRUE(train_touch(o).finished);

  GenerateOptions g = every_sample(run / "run");
  g.tta_refinement.iterations = 40;
  g.baseline = "contactgen";
  g.out_store = run / "contactgen";
  ASSERT_EQ(generate_store(g).written, 6u);
  g.baseline.clear();
  g.tta = false;
  g.out_store = run / "touch";
  ASSERT_EQ(generate_store(g).written, 6u);
  StoreReader cg(run / "contactgen", component_catalog()), full(run / "touch", component_catalog()),
      in(set() / "hoi", component_catalog());
  int with_contacts = 0;
  for (EntityId id : in.ids()) {
    EntityRecord a(id), b(id), src(id);
    cg.read(id, a);
    full.read(id, b);
    in.read(id, src);
    const auto* pa = a.find<PredictedContacts>();
    ASSERT_TRUE(pa && b.find<PredictedContacts>());
    EXPECT_EQ(pa->object, b.find<PredictedContacts>()->object) << id;
    EXPECT_EQ(pa->hand, b.find<PredictedContacts>()->hand) << id;
    // The hand's predicted-contact vertices lie on the object (mean distance under 1 cm); with
    // no vertex predicted in contact (this briefly trained CVAE often predicts none) the whole
    // hand was fitted, and it touches the object.
    const PointsXd object = src.find<ObjectPoints>()->points_m();
    const PointsXf& v = a.find<HandVertices>()->vertices;
    const bool any = std::count(pa->hand.begin(), pa->hand.end(), 1) > 0;
    double sum = 0, nearest = 1e9;
    int count = 0;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const double d = (object.rowwise() - v.row(i).cast<double>()).rowwise().norm().minCoeff();
      nearest = std::min(nearest, d);
      if (any && !pa->hand[static_cast<std::size_t>(i)]) continue;
      sum += d;
      ++count;
    }
    if (any) {
      EXPECT_LT(sum / count, 0.01) << id << ": mean distance (m) of " << count << " vertices";
      ++with_contacts;
    }
    EXPECT_LT(nearest, 0.01) << id;
    const auto* prov = a.find<Provenance>();
    ASSERT_NE(prov, nullptr);
    EXPECT_NE(std::find(prov->systems.begin(), prov->systems.end(), "contactgen_style"),
              prov->systems.end());
  }
  std::printf("contactgen-style: %d of 6 samples with predicted hand contacts\n", with_contacts);

  auto t2h = tiny(run / "text2hoi");
  t2h.init_from = run / "run";
  t2h.baseline = "text2hoi";
  t2h.stage = "diffusion";
  t2h.epochs = 1;
  ASSERT_TRUE(train_touch(t2h).finished);
  std::ifstream cfg(run / "text2hoi/config.json");
  const auto config = nlohmann::json::parse(cfg);
  EXPECT_EQ(config["baseline"], "text2hoi");
  EXPECT_EQ(config["model"]["first_local_block"], config["model"]["layers"]);
  auto base_config =
      nlohmann::json::parse(std::ifstream(run / "run/config.json"))["model"].get<TouchConfig>();
  auto single = config["model"].get<TouchConfig>();
  auto src_net = load_latest(run / "run", base_config),
       t2h_net = load_latest(run / "text2hoi", single);
  auto sp = src_net->named_parameters();
  int kept = 0;
  for (const auto& p : t2h_net->named_parameters())
    if (p.key().rfind("object_cvae.", 0) == 0 || p.key().rfind("text.", 0) == 0) {
      EXPECT_TRUE(torch::equal(p.value(), sp[p.key()])) << p.key();
      ++kept;
    }
  EXPECT_GT(kept, 4);
  for (std::size_t i = 0; i < t2h_net->diffusion->blocks->size(); ++i)
    EXPECT_FALSE(t2h_net->diffusion->blocks->ptr<touch::DitBlockImpl>(i)->has_local) << i;
  g.model_run = run / "text2hoi";
  g.out_store = run / "text2hoi-gen";
  g.refiner = false;
  EXPECT_EQ(generate_store(g).written, 6u);
}

TEST_F(TouchTrain, BadSamplesAreSkippedWithTheirNames) {
  test::TempDir run;
  // Copies of the set with the i-th sample changed by `edit`.
  const std::vector<EntityId> ids = StoreReader(set() / "hoi", component_catalog()).ids();
  auto copy_set = [&](const std::string& dir,
                      const std::function<void(std::size_t, EntityRecord&)>& edit) {
    StoreReader in(set() / "hoi", component_catalog());
    StoreWriter w(dir, component_catalog(), OpenMode::kCreate);
    for (std::size_t i = 0; i < ids.size(); ++i) {
      EntityRecord e(ids[i]);
      in.read(ids[i], e);
      edit(i, e);
      w.add(e);
    }
    w.close();
  };
  // One sample lost its Captions and one has too few points.
  copy_set(run / "store", [](std::size_t i, EntityRecord& e) {
    if (i == 0) e.remove(component_type_id<Captions>());
    if (i == 1) {
      auto* p = e.find<ObjectPoints>();
      p->points.conservativeResize(100, 3);
      p->normals.conservativeResize(100, 3);
    }
  });
  auto o = tiny(run / "run");
  o.data_store = run / "store";
  o.epochs = 1;
  o.stage = "cvae";
  testing::internal::CaptureStderr();
  const TouchTrainResult r = train_touch(o);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(r.samples, 4u);
  EXPECT_EQ(r.skipped, 2u);
  EXPECT_NE(err.find(std::to_string(ids[0]) + " "), std::string::npos) << err;
  EXPECT_NE(err.find("Captions missing"), std::string::npos) << err;
  EXPECT_NE(err.find("ObjectPoints has 100 points, the model needs 256"), std::string::npos) << err;

  // A store with no usable sample, and a missing store, stop with a reason.
  o.data_store = run / "nothing";
  EXPECT_THROW(train_touch(o), std::runtime_error);
  o.stage = "refiner";  // without a trained diffusion to start from
  o.data_store = run / "store";
  try {
    train_touch(o);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--from"), std::string::npos) << e.what();
  }
  o.init_from = run / "no-such-run";
  EXPECT_THROW(train_touch(o), std::runtime_error);

  // The refiner's physical losses need the object's mesh: a sample without one is skipped.
  copy_set(run / "meshless", [](std::size_t i, EntityRecord& e) {
    if (i == 2) e.remove(component_type_id<ObjectMesh>());
  });
  auto all = tiny(run / "run-all");
  all.data_store = run / "meshless";
  all.epochs = 1;
  testing::internal::CaptureStderr();
  const TouchTrainResult ra = train_touch(all);
  const std::string err_all = testing::internal::GetCapturedStderr();
  EXPECT_EQ(ra.samples, 5u);
  EXPECT_EQ(ra.skipped, 1u);
  EXPECT_NE(err_all.find(std::to_string(ids[2]) + " "), std::string::npos) << err_all;
  EXPECT_NE(err_all.find("ObjectMesh missing"), std::string::npos) << err_all;
}

}  // namespace
}  // namespace freehoi
