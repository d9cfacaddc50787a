// freehoi synth-hoi and the varied scripted placements it draws.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include "components/catalog.hpp"
#include "engine/entity_json.hpp"
#include "engine/failure.hpp"
#include "engine/source_file.hpp"
#include "engine/store/merge_stores.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/synth_hoi.hpp"
#include "product_util.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/hand/scripted_placement.hpp"
#include "systems/mesh/mesh_file.hpp"
#include "systems/mesh/seal.hpp"

namespace freehoi {
namespace {

Eigen::Matrix3d rotation_of(const ManoParams& p) {
  const Eigen::Vector3d r(p.global_rot[0], p.global_rot[1], p.global_rot[2]);
  return r.norm() > 0 ? Eigen::AngleAxisd(r.norm(), r.normalized()).toRotationMatrix()
                      : Eigen::Matrix3d::Identity();
}

ObjectMesh sphere(double radius_m, const test::TempDir& dir) {
  test::write_sphere_obj(dir / "sphere.obj", radius_m, 3);
  return load_mesh_file(dir / "sphere.obj", MeshLoadSettings{});
}

TEST(ScriptedPlacement, RandomVariationsCoverTheirRanges) {
  // cos(theta) to the script's direction is uniform in [cos 60 deg, 1]: mean 0.75, and never
  // below 0.5; poke uses the index finger 70 % of the time; the same seed, the same variation.
  for (const std::string action : {"poke", "push", "lift"}) {
    const Eigen::Vector3d axis =
        action == "push" ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    double cos_sum = 0, min_cos = 1;
    int index = 0;
    const int n = 4000;
    for (int s = 0; s < n; ++s) {
      const PlacementVariation v =
          random_placement_variation(action, static_cast<std::uint64_t>(s));
      ASSERT_NEAR(v.approach.norm(), 1.0, 1e-12);
      const double c = v.approach.dot(axis);
      cos_sum += c;
      min_cos = std::min(min_cos, c);
      index += v.contact_part == "index";
      ASSERT_GE(v.press_m, 0);
      ASSERT_LE(v.press_m, 3e-3);
      ASSERT_LE(std::abs(v.roll_rad), action == "lift" ? M_PI : M_PI / 4);
      if (action != "poke") {
        EXPECT_EQ(v.contact_part, "palm");
      }
    }
    EXPECT_NEAR(cos_sum / n, 0.75, 0.01) << action;
    EXPECT_GE(min_cos, 0.5 - 1e-12) << action;
    if (action == "poke") {
      EXPECT_NEAR(index / double(n), 0.7, 0.03);
    }
    EXPECT_EQ(random_placement_variation(action, 7).to_json(),
              random_placement_variation(action, 7).to_json());
  }
  EXPECT_THROW(random_placement_variation("spin", 1), ComponentError);
}

TEST(ScriptedPlacement, VariedPokeTouchesTheSphereWhereItIsAimed) {
  // On a sphere of radius 5 cm at the origin, the target of direction d is the vertex nearest
  // r d: the poking fingertip (keypoint 8 index, 12 middle) ends within a few mm of it, outside
  // or at most 2 mm in (the walk-out's limit).
  test::TempDir dir;
  const ObjectMesh ball = sphere(0.05, dir);
  const ObjectMesh sealed = seal_mesh(ball);
  const HandModel model = load_hand_model(test::right_hand_file());
  for (int s = 0; s < 6; ++s) {
    const PlacementVariation v = random_placement_variation("poke", 100 + s);
    const ManoParams p = scripted_placement(model, ball, "poke", v);
    const HandPose h = pose_hand(model, p);
    const Eigen::Vector3d tip = h.joints.row(v.contact_part == "index" ? 8 : 12).cast<double>();
    const Eigen::Vector3d aim = 0.05 * v.approach;
    EXPECT_LT((tip - aim).norm(), 6e-3) << "seed " << 100 + s << " " << v.to_json();
    EXPECT_LE(penetration_depth_cm(h.vertices, sealed), 0.21) << v.to_json();
  }
}

TEST(ScriptedPlacement, RollTurnsTheHandAboutTheSurfaceNormal) {
  // Same target, roll 0 against roll a: the two global rotations differ by the rotation of a
  // about the normal there (on a sphere, the radial direction of the target vertex).
  test::TempDir dir;
  const ObjectMesh ball = sphere(0.05, dir);
  const HandModel model = load_hand_model(test::right_hand_file());
  for (const std::string action : {"lift", "push"}) {
    PlacementVariation v;
    v.approach = Eigen::Vector3d(0.3, 1.0, 0.2);
    if (action == "push") v.approach = Eigen::Vector3d(1.0, 0.2, -0.3);
    v.curl = 0.5;
    const ManoParams a = scripted_placement(model, ball, action, v);
    v.roll_rad = 0.9;
    const ManoParams b = scripted_placement(model, ball, action, v);
    // The target vertex and its normal, as the script finds them.
    Eigen::Index target = 0;
    (ball.vertices.cast<double>() * v.approach.normalized()).maxCoeff(&target);
    const Eigen::Vector3d n = ball.vertices.row(target).cast<double>().normalized();
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(0.9, n).toRotationMatrix();
    const Eigen::Matrix3d got = rotation_of(b) * rotation_of(a).transpose();
    // The vertex normal of a tessellated sphere is within a degree of the radial direction.
    EXPECT_LT((got - expected).norm(), 0.03) << action << "\n" << got << "\n" << expected;
  }
  PlacementVariation wrong;
  wrong.contact_part = "thumb";
  EXPECT_THROW(scripted_placement(model, ball, "poke", wrong), std::invalid_argument);
}

struct SynthSet {
  test::TempDir dir;
  SynthHoiOptions options;
  SynthSet() {
    EXPECT_EQ(test::import_ball_store(dir, 0.04, 3, 3000), 0u);
    options.objects_store = dir / "objects";
    options.hand = test::right_hand_file();
    options.samples = 7;  // 3 actions, 2 full passes and one more
    options.run.progress = false;
    options.seed = 11;
  }
};

TEST(SynthHoi, MakesASplitTrainingSetOfTouchingHands) {
  SynthSet set;
  SynthHoiOptions& o = set.options;
  o.out_store = set.dir / "synth";
  o.run.threads = 2;
  const SynthHoiResult r = synth_hoi(o);
  EXPECT_EQ(r.written, 7u);
  ASSERT_FALSE(r.interrupted);
  EXPECT_EQ(r.split.train + r.split.test + r.split.failed, 7u);
  EXPECT_EQ(r.placed.samples, r.refined.samples);
  EXPECT_EQ(r.refined.samples, 7u - r.failed);
  EXPECT_GE(r.refined.samples, 5u) << "failures: " << nlohmann::json(r.failures).dump();
  // The refinement never leaves a hand deeper on average than its placement, and all touch.
  EXPECT_LE(r.refined.pd_cm, r.placed.pd_cm + 1e-9);
  EXPECT_LE(r.refined.max_pd_cm, o.max_pd_cm);
  EXPECT_DOUBLE_EQ(r.refined.contact, 1.0);

  StoreReader store(o.out_store, component_catalog());
  const auto ids = store.ids();
  ASSERT_EQ(ids.size(), 7u);
  std::set<std::string> keys, actions;
  std::vector<ManoParams> params;
  for (EntityId id : ids) {
    EntityRecord e(id);
    store.read(id, e);
    keys.insert(e.find<SourceFile>()->key);
    if (e.find<Failure>()) continue;
    ASSERT_TRUE(e.find<ManoParams>() && e.find<HandVertices>() && e.find<ContactMaps>() &&
                e.find<PartContacts>() && e.find<Captions>() && e.find<Split>() &&
                e.find<Quality>())
        << id;
    const Captions& c = *e.find<Captions>();
    EXPECT_FALSE(c.ssc.empty());
    EXPECT_EQ(c.dsc_source, "rule-based default");
    EXPECT_FALSE(c.dsc_hand_contact.empty()) << c.ssc;
    EXPECT_GT(e.find<PartContacts>()->label7, 0);
    actions.insert(e.find<ClipMeta>()->action_group);
    params.push_back(*e.find<ManoParams>());
    // The stored hand is the stored parameters' hand, and it touches: some object point within
    // a few mm is marked in contact.
    const HandModel model = load_hand_model(test::right_hand_file());
    const HandPose h = pose_hand(model, *e.find<ManoParams>());
    EXPECT_LT((h.vertices - e.find<HandVertices>()->vertices).cwiseAbs().maxCoeff(), 1e-6);
    const auto& om = e.find<ContactMaps>()->object;
    EXPECT_GT(std::count(om.begin(), om.end(), std::uint8_t{1}), 0);
  }
  EXPECT_EQ(keys.size(), 7u);
  EXPECT_EQ(actions, (std::set<std::string>{"lift", "poke", "push"}));
  // Samples of the same object and action in different passes are different interactions.
  for (std::size_t i = 0; i < params.size(); ++i)
    for (std::size_t j = i + 1; j < params.size(); ++j)
      EXPECT_NE(params[i].global_rot, params[j].global_rot) << i << " " << j;
}

TEST(SynthHoi, SameStoreWhateverTheThreadCount) {
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);  // Provenance's time, else the run's clock
  SynthSet set;
  set.options.samples = 4;
  set.options.out_store = set.dir / "one";
  set.options.run.threads = 1;
  synth_hoi(set.options);
  set.options.out_store = set.dir / "two";
  set.options.run.threads = 2;
  synth_hoi(set.options);
  unsetenv("SOURCE_DATE_EPOCH");
  std::string out;
  EXPECT_EQ(
      test::run_python("compare_stores.py", (set.dir / "one") + " " + (set.dir / "two"), &out), 0)
      << out;
}

TEST(SynthHoi, ResumeAddsTheMissingSamplesAndPartsMergeToTheWhole) {
  // 3 samples, then --resume with 6: the set equals a run of 6 in one go; so do parts 0/2 and
  // 1/2 merged. Samples are compared component by component (JSON), Provenance times fixed.
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  SynthSet set;
  SynthHoiOptions o = set.options;
  o.out_store = set.dir / "whole";
  o.samples = 6;
  const SynthHoiResult whole = synth_hoi(o);
  o.out_store = set.dir / "resumed";
  o.samples = 3;
  synth_hoi(o);
  o.samples = 6;
  o.run.resume = true;
  const SynthHoiResult resumed = synth_hoi(o);
  EXPECT_EQ(resumed.skipped, 3u);
  EXPECT_EQ(resumed.written, 3u);
  EXPECT_EQ(resumed.split.train + resumed.split.test, whole.split.train + whole.split.test);
  o.run.resume = false;
  MergeOptions merge;
  for (int i = 0; i < 2; ++i) {
    o.run.part = Part{i, 2};
    o.out_store = set.dir / ("part" + std::to_string(i));
    const SynthHoiResult r = synth_hoi(o);
    EXPECT_EQ(r.written + r.other_parts, 6u);
    merge.inputs.push_back(o.out_store);
  }
  merge.output = set.dir / "merged";
  merge_stores(merge, component_catalog());
  unsetenv("SOURCE_DATE_EPOCH");

  StoreReader a(set.dir / "whole", component_catalog()),
      b(set.dir / "resumed", component_catalog()),
      unsplit(set.dir / "whole.unsplit", component_catalog()),
      merged(set.dir / "merged", component_catalog());
  ASSERT_EQ(a.ids().size(), 6u);
  ASSERT_EQ(b.ids().size(), 6u);
  ASSERT_EQ(merged.ids().size(), 6u);
  for (EntityId id : a.ids()) {
    EntityRecord x, y, u, m;
    a.read(id, x);
    b.read(id, y);
    EXPECT_EQ(entity_to_json(x, component_catalog()), entity_to_json(y, component_catalog())) << id;
    unsplit.read(id, u);
    merged.read(id, m);
    EXPECT_EQ(entity_to_json(u, component_catalog()), entity_to_json(m, component_catalog())) << id;
  }
}

TEST(SynthHoi, PenetrationAgainstTheClosedFormOnASphereAndTooDeepSamplesFail) {
  // No refinement: the placements alone (walked out to at most 2 mm), so PD is not 0; the
  // stored PD against the sphere's closed form (Python); samples deeper than 0.1 cm fail as
  // Pose Estimation Failure with their depth in the Failure's detail.
  SynthSet set;
  SynthHoiOptions& o = set.options;
  o.out_store = set.dir / "raw";
  o.refinement.iterations = 0;
  o.max_pd_cm = 0.1;
  o.samples = 6;
  const SynthHoiResult r = synth_hoi(o);
  EXPECT_DOUBLE_EQ(r.placed.pd_cm, r.refined.pd_cm);
  StoreReader store(o.out_store + ".unsplit", component_catalog());
  nlohmann::json spec = {{"centre", {0, 0, 0}}, {"tolerance_cm", 0.03}};
  nlohmann::json samples = nlohmann::json::array();
  int deep = 0, positive = 0;
  for (EntityId id : store.ids()) {
    EntityRecord e(id);
    store.read(id, e);
    const Quality& q = *e.find<Quality>();
    const double pd = q.get("refined_pd_cm");
    positive += pd > 0;
    if (const Failure* f = e.find<Failure>()) {
      ++deep;
      EXPECT_EQ(f->system, "plausible");
      EXPECT_EQ(f->category, "Pose Estimation Failure");
      EXPECT_GT(pd, 0.1);
      continue;
    }
    const ObjectMesh& m = *e.find<ObjectMesh>();
    spec["radius_m"] = m.vertices.cast<double>().rowwise().norm().mean();
    nlohmann::json v = nlohmann::json::array();
    const auto& hv = e.find<HandVertices>()->vertices;
    for (Eigen::Index i = 0; i < hv.rows(); ++i) v.push_back({hv(i, 0), hv(i, 1), hv(i, 2)});
    samples.push_back({{"vertices", v}, {"pd_cm", pd}});
  }
  EXPECT_EQ(static_cast<std::size_t>(deep), r.failed);
  EXPECT_GT(positive, 0) << "no placement penetrates: the check below would see only zeros";
  ASSERT_FALSE(samples.empty());
  spec["samples"] = samples;
  std::ofstream(set.dir / "pd.json") << spec.dump();
  std::string out;
  EXPECT_EQ(test::run_python("sphere_penetration_reference.py", set.dir / "pd.json", &out), 0)
      << out;
}

}  // namespace
}  // namespace freehoi
