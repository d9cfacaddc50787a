#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>

#include "components/catalog.hpp"
#include "components/clip_meta.hpp"
#include "components/contact_maps.hpp"
#include "components/hand_vertices.hpp"
#include "components/joints21.hpp"
#include "components/object_mesh.hpp"
#include "components/part_contacts.hpp"
#include "engine/source_file.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "graphs/evaluate.hpp"
#include "graphs/hoi_demo.hpp"
#include "graphs/import_meshes.hpp"
#include "product_util.hpp"
#include "systems/eval/diversity.hpp"
#include "systems/eval/metrics.hpp"
#include "systems/eval/point_features.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {
namespace {

TEST(Diversity, MatchesSklearnKMeansOnSeparatedClusters) {
  std::mt19937 rng(8);
  std::normal_distribution<double> n(0, 1);
  std::vector<int> sizes;
  for (int c = 0; c < 20; ++c) sizes.push_back(3 + c % 7);
  int rows = 0;
  for (int s : sizes) rows += s;
  Eigen::MatrixXd X(rows, 63);
  int r = 0;
  for (int c = 0; c < 20; ++c) {
    Eigen::RowVectorXd centre(63);
    for (int j = 0; j < 63; ++j) centre[j] = 40 * n(rng);
    for (int i = 0; i < sizes[static_cast<std::size_t>(c)]; ++i, ++r)
      for (int j = 0; j < 63; ++j) X(r, j) = centre[j] + 0.5 * n(rng);
  }
  const DiversityScores d = kmeans_diversity(X, 20, 0);
  test::TempDir dir;
  const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = X;
  std::ofstream(dir / "x.f64", std::ios::binary)
      .write(reinterpret_cast<const char*>(rm.data()), static_cast<std::streamsize>(rm.size() * 8));
  std::string out;
  ASSERT_EQ(test::run_python("kmeans_reference.py",
                             (dir / "x.f64") + " " + std::to_string(rows) + " 63 20", &out),
            0)
      << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_NEAR(d.entropy, j["entropy"].get<double>(), 1e-9);
  EXPECT_NEAR(d.cluster_size_cm, j["cluster_size"].get<double>(), 1e-6);
  // Closed form of the entropy from the known cluster sizes.
  double h = 0;
  for (int s : sizes) h -= double(s) / rows * std::log(double(s) / rows);
  EXPECT_NEAR(d.entropy, h, 1e-12);
}

TEST(Diversity, CanonicalKeypointsIgnoreWhereTheHandIs) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  ManoParams p;
  p.hand_pose[5] = 0.4f;
  const Joints21f a = pose_hand(h, p).joints;
  p.global_rot = {0.3f, -1.1f, 0.7f};
  p.transl = {0.2f, -0.1f, 0.5f};
  const Joints21f b = pose_hand(h, p).joints;
  const auto ca = canonical_keypoints_cm(a), cb = canonical_keypoints_cm(b);
  EXPECT_LT((ca - cb).cwiseAbs().maxCoeff(), 1e-3);  // cm (float keypoints)
  EXPECT_LT(ca.row(0).norm(), 1e-12);
  EXPECT_NEAR(ca(9, 0), 0, 1e-9);  // middle MCP on the -y axis
  EXPECT_LT(ca(9, 1), -5);
  EXPECT_NEAR(ca(5, 2), 0, 1e-9);  // index MCP in the x-y plane (z is their plane's normal)
}

TEST(Metrics, GraspTtaSurfaceVoxelPenetrationIsClosedForm) {
  // Object: a 2 cm cube; at 5 mm its voxel grid is 4 x 4 x 4 with a 56-voxel surface shell.
  // Hand: the same cube shifted 1 cm along x; the shell voxels with centres inside it are
  // the x = 3 layer (16) and the x = 2 layer's shell (12): 28 x 0.125 cm^3 = 3.5 cm^3 (the true
  // overlap is 4 cm^3: the convention underestimates, as the peers note).
  const ObjectMesh object = test::box_mesh({0, 0, 0}, {0.02f, 0.02f, 0.02f});
  const ObjectMesh hand = test::box_mesh({0.01f, 0, 0}, {0.03f, 0.02f, 0.02f});
  EXPECT_NEAR(penetration_volume_surface_voxels_cm3(hand, object, 5e-3), 3.5, 1e-9);
  EXPECT_NEAR(penetration_volume_cm3(hand, object, 1e-3), 4.0, 1e-9);
}

// Writes entities to a new store.
void write_store(const std::string& dir, std::vector<EntityRecord>& entities) {
  StoreWriter w(dir, component_catalog(), OpenMode::kCreate);
  for (auto& e : entities) w.add(e);
  w.close();
}

TEST(Evaluate, TableValuesAreExactOnConstructedStores) {
  const HandModel h = load_webxr_hand(test::right_hand_file());
  test::TempDir dir;
  std::vector<EntityRecord> gt, pred;
  const std::vector<std::string> verbs = {"poke", "poke", "push", "push", "push", "lift"};
  for (std::size_t i = 0; i < verbs.size(); ++i) {
    ManoParams p;
    p.hand_pose[static_cast<std::size_t>(3 * i + 2)] = 0.3f;
    const HandPose pose = pose_hand(h, p);
    EntityRecord g(100 + i);
    g.emplace(SourceFile{"s" + std::to_string(i), "", ""});
    g.emplace(HandVertices{pose.vertices, h.name});
    g.emplace(Joints21{pose.joints});
    PartContacts pc;
    pc.parts[0] = pc.parts[1] = pc.parts[15] = 1;  // thumb pad, index pad, palm
    g.emplace(pc);
    ClipMeta meta;
    meta.action_group = verbs[i];
    g.emplace(meta);
    g.emplace(
        test::box_mesh({1, 1, 1}, {1.1f, 1.1f, 1.1f}));  // far away: no contact, no penetration
    gt.push_back(std::move(g));
    // Prediction: the hand 1 mm along x; parts {thumb pad, index pad, middle pad}: IoU 2/4, F1 4/6.
    EntityRecord q(100 + i);
    q.emplace(SourceFile{"s" + std::to_string(i), "", ""});
    PointsXf v = pose.vertices;
    v.col(0).array() += 0.001f;
    q.emplace(HandVertices{v, h.name});
    Joints21f k = pose.joints;
    k.col(0).array() += 0.001f;
    q.emplace(Joints21{k});
    PartContacts qc;
    qc.parts[0] = qc.parts[1] = qc.parts[2] = 1;
    q.emplace(qc);
    pred.push_back(std::move(q));
  }
  EntityRecord orphan(999);  // no ground truth
  orphan.emplace(SourceFile{"orphan", "", ""});
  orphan.emplace(HandVertices{h.v_template.cast<float>(), h.name});
  pred.push_back(std::move(orphan));
  write_store(dir / "gt", gt);
  pred[1].find<HandVertices>()->vertices.conservativeResize(10, 3);
  write_store(dir / "pred", pred);

  EvaluateOptions o;
  o.prediction_store = dir / "pred";
  o.ground_truth_store = dir / "gt";
  o.method = "test";
  o.run.progress = false;
  const EvaluationReport r = evaluate_stores(o);
  EXPECT_EQ(r.predictions, 7u);
  EXPECT_EQ(r.matched, 6u);
  EXPECT_EQ(r.failed, 2u);  // the orphan and the 10-vertex hand
  ASSERT_EQ(r.errors.size(), 2u);
  EXPECT_NE(r.errors[0].find("HandVertices"), std::string::npos) << r.errors[0];
  EXPECT_EQ(r.overall.samples, 5u);
  EXPECT_NEAR(r.overall.mpvpe_mm, 1.0, 1e-3);  // float coordinates
  EXPECT_NEAR(r.overall.p_iou, 0.5, 1e-12);
  EXPECT_NEAR(r.overall.p_f1, 4.0 / 6.0, 1e-12);
  EXPECT_EQ(r.overall.pd_cm, 0.0);
  EXPECT_EQ(r.overall.pv_cm3, 0.0);
  EXPECT_EQ(r.overall.contact_ratio, 0.0);
  // P-FID: a 1 mm shift is invisible to centred, scale-normalized clouds.
  EXPECT_NEAR(r.overall.p_fid, 0.0, 1e-6);
  ASSERT_EQ(r.per_verb.size(), 3u);
  EXPECT_EQ(r.per_verb[0].name, "push");
  EXPECT_EQ(r.per_verb[0].samples, 3u);
  // Every format carries the numbers.
  const auto j = nlohmann::json::parse(r.json());
  EXPECT_NEAR(j["overall"]["p_iou"].get<double>(), 0.5, 1e-12);
  EXPECT_NE(r.markdown().find("| test | 5 | 0.500 | 0.667 | 1.00 |"), std::string::npos)
      << r.markdown();
  EXPECT_NE(r.csv().find("overall,test,5,0.500000,0.666667,1.000"), std::string::npos) << r.csv();
  // --per-sample: one line per evaluated sample; the column means are the overall row
  // (checked by Python's csv module, independently of the C++ that wrote it).
  ASSERT_EQ(r.samples.size(), 5u);
  std::ofstream(dir / "per_sample.csv") << r.per_sample_csv();
  std::string out;
  ASSERT_EQ(test::run_command(
                "/usr/bin/python3 -c \"import csv, json, sys\n"
                "rows = list(csv.DictReader(open('" +
                    (dir / "per_sample.csv") +
                    "')))\n"
                    "cols = ['p_iou', 'p_f1', 'mpvpe_mm', 'pd_cm', 'pv_cm3', 'contact']\n"
                    "print(json.dumps({'n': len(rows), 'keys': [r['source_key'] for r in rows],\n"
                    "  'groups': [r['action_group'] for r in rows],\n"
                    "  'mean': {c: sum(float(r[c]) for r in rows) / len(rows) for c in cols}}))\"",
                &out),
            0)
      << out;
  const auto ps = nlohmann::json::parse(out);
  EXPECT_EQ(ps["n"], 5);
  EXPECT_EQ(ps["keys"][0], "s0");
  EXPECT_EQ(ps["groups"][2], "push");
  EXPECT_NEAR(ps["mean"]["p_iou"].get<double>(), r.overall.p_iou, 1e-12);
  EXPECT_NEAR(ps["mean"]["p_f1"].get<double>(), r.overall.p_f1, 1e-12);
  EXPECT_NEAR(ps["mean"]["mpvpe_mm"].get<double>(), r.overall.mpvpe_mm, 1e-9);
  EXPECT_NEAR(ps["mean"]["pd_cm"].get<double>(), r.overall.pd_cm, 1e-12);
  EXPECT_NEAR(ps["mean"]["pv_cm3"].get<double>(), r.overall.pv_cm3, 1e-12);
  EXPECT_NEAR(ps["mean"]["contact"].get<double>(), r.overall.contact_ratio, 1e-12);

  // The features-file adapter: P-FID from given features equals the Frechet distance of them.
  ASSERT_EQ(
      test::run_command("/usr/bin/python3 -c \"import h5py, numpy as np\n"
                        "f = h5py.File('" +
                            (dir / "f.h5") +
                            "', 'w')\n"
                            "ids = np.array([100, 102, 103, 104, 105], dtype=np.uint64)\n"
                            "r = np.random.default_rng(0)\n"
                            "f['pred/ids'] = ids; f['pred/features'] = r.normal(size=(5, 4))\n"
                            "f['gt/ids'] = ids; f['gt/features'] = r.normal(size=(5, 4)) + 1\"",
                        &out),
      0)
      << out;
  o.features = dir / "f.h5";
  const EvaluationReport rf = evaluate_stores(o);
  const FeatureFileExtractor fx(dir / "f.h5");
  Eigen::MatrixXd a(5, 4), b(5, 4);
  int row = 0;
  for (EntityId id : {100, 102, 103, 104, 105}) {
    a.row(row) = fx.features(id, CloudRole::kPrediction, {}).transpose();
    b.row(row++) = fx.features(id, CloudRole::kGroundTruth, {}).transpose();
  }
  EXPECT_NEAR(rf.overall.p_fid, frechet_distance(a, b), 1e-9);
  EXPECT_GT(rf.overall.p_fid, 1.0);
}

TEST(HoiDemo, SameStoreForOneAndTwoThreads) {
  test::TempDir dir;
  std::filesystem::create_directories(dir / "meshes");
  test::write_sphere_obj(dir / "meshes/ball.obj", 0.04, 3);
  test::write_sphere_obj(dir / "meshes/pebble.obj", 0.02, 2);
  ImportMeshesOptions imp;
  imp.input_dir = dir / "meshes";
  imp.store_dir = dir / "objects";
  imp.run.progress = false;
  imp.sample.num_points = 1000;
  ASSERT_EQ(import_meshes(imp).failed, 0u);
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);  // Provenance times equal too
  for (int threads : {1, 2}) {
    HoiDemoOptions h;
    h.objects_store = dir / "objects";
    h.out_store = dir / ("hoi" + std::to_string(threads));
    h.hand = test::right_hand_file();
    h.run.threads = threads;
    h.run.progress = false;
    const HoiDemoResult r = build_hoi_demo(h);
    EXPECT_EQ(r.written, 6u);
    EXPECT_EQ(r.failed, 0u);
  }
  unsetenv("SOURCE_DATE_EPOCH");
  std::string out;
  EXPECT_EQ(test::run_python("compare_stores.py", (dir / "hoi1") + " " + (dir / "hoi2"), &out), 0)
      << out;
  // Each scripted sample touches its object: contact maps are not empty on either side.
  StoreReader reader(dir / "hoi1", component_catalog());
  for (EntityId id : reader.ids()) {
    EntityRecord e(id);
    reader.read(id, e);
    const auto* c = e.find<ContactMaps>();
    ASSERT_NE(c, nullptr);
    EXPECT_GT(std::count(c->hand.begin(), c->hand.end(), 1), 0) << e.find<SourceFile>()->key;
    EXPECT_GT(std::count(c->object.begin(), c->object.end(), 1), 0) << e.find<SourceFile>()->key;
    EXPECT_NE(e.find<PartContacts>()->label7, 0) << e.find<SourceFile>()->key;
  }
}

}  // namespace
}  // namespace freehoi
