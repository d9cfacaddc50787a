// The shipped TOUCH model (models/touch-default, made by scripts/train-default): its bytes are
// the ones the script names, and `freehoi generate` with it runs on objects it was not trained
// on (synth-objects of another seed, 3000 points where it takes 512), measures each hand
// against its object, and its hands touch their object (a vertex within 5 mm) at a PD under
// 1 cm. Measured on 192 samples in bench/touch-heldout (docs/touch.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>

#include "build_paths.hpp"
#include "components/catalog.hpp"
#include "components/hand_vertices.hpp"
#include "components/object_mesh.hpp"
#include "components/object_points.hpp"
#include "components/quality.hpp"
#include "engine/failure.hpp"
#include "engine/store/store_reader.hpp"
#include "systems/eval/metrics.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

const fs::path kModel = fs::path(test::source_dir()) / "models/touch-default";

std::string text_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(TouchDefault, TheShippedModelIsTheOneTheScriptNames) {
  const std::string script = text_of(fs::path(test::source_dir()) / "scripts/train-default");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(script, m, std::regex("kShipped=([0-9a-f]{64})"))) << script;
  std::string latest;
  std::ifstream(kModel / "latest") >> latest;
  ASSERT_FALSE(latest.empty()) << kModel / "latest";
  const fs::path model = kModel / "checkpoints" / latest / "model.pt";
  ASSERT_TRUE(fs::exists(model));
  EXPECT_LE(fs::file_size(model), 25u << 20) << "over the 25 MB a shipped model may take";
  std::string out;
  ASSERT_EQ(test::run_command("sha256sum " + model.string(), &out), 0) << out;
  EXPECT_EQ(out.substr(0, 64), m[1].str()) << model;
}

TEST(TouchDefault, GeneratesOnUnseenObjectsAndMeasuresEachHand) {
  test::TempDir dir;
  const std::string bin = test::freehoi_bin();
  std::string out;
  ASSERT_EQ(test::run_command(bin + " synth-objects --out " + (dir / "objects") +
                                  " --count 2 --categories mug,box --seed 7 --no-progress",
                              &out),
            0)
      << out;
  ASSERT_EQ(test::run_command(
                bin + " generate --model " + kModel.string() + " --objects " + (dir / "objects") +
                    " --text 'lift it with the palm' --no-progress --out " + (dir / "gen"),
                &out),
            0)
      << out;
  EXPECT_NE(out.find("generate: 2 samples written (0 failed)"), std::string::npos) << out;
  StoreReader gen(dir / "gen", component_catalog());
  ASSERT_EQ(gen.ids().size(), 2u);
  for (EntityId id : gen.ids()) {
    EntityRecord e(id);
    gen.read(id, e);
    ASSERT_EQ(e.find<Failure>(), nullptr) << id;
    const auto* hand = e.find<HandVertices>();
    const auto* mesh = e.find<ObjectMesh>();
    const auto* quality = e.find<Quality>();
    ASSERT_TRUE(hand && mesh && quality) << id;
    ASSERT_EQ(e.find<ObjectPoints>()->points.rows(), 512) << "the model's count, drawn anew";
    // Quality against an independent reading of the same hand: PD, and contact as GraspTTA
    // has it (a vertex inside or within 5 mm of the surface).
    const ObjectMesh sealed = seal_mesh(*mesh);
    const std::vector<double> d = surface_distances(hand->vertices, sealed);
    const double pd = penetration_depth_cm(hand->vertices, sealed);
    const bool touching = pd > 0 || *std::min_element(d.begin(), d.end()) < 5e-3;
    EXPECT_NEAR(quality->get("pd_cm"), pd, 1e-9) << id;
    EXPECT_EQ(quality->get("contact"), touching ? 1.0 : 0.0) << id;
    EXPECT_TRUE(hand->vertices.allFinite()) << id;
    EXPECT_TRUE(touching) << id;
    EXPECT_LT(pd, 1.0) << id;
  }
}

}  // namespace
}  // namespace freehoi
