// freehoi links no libtorch and runs train and generate in freehoi-touch, built beside it
// (cli/libtorch_process.hpp): what each executable links, that freehoi needs freehoi-touch
// for those commands and no other, and a train, generate and rerun of the generated store
// run through freehoi as a user runs them.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "components/catalog.hpp"
#include "components/hand_vertices.hpp"
#include "components/object_mesh.hpp"
#include "components/quality.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/hoi_demo.hpp"
#include "graphs/import_meshes.hpp"
#include "product_util.hpp"
#include "systems/eval/metrics.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

const std::string kFreehoiBin = test::freehoi_bin();
const std::string kTouchBin = (fs::path(kFreehoiBin).parent_path() / "freehoi-touch").string();

int run_freehoi(const std::string& args, std::string* out = nullptr) {
  return test::run_command(kFreehoiBin + " " + args, out);
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(LibtorchProcess, FreehoiLinksNoLibtorchFreehoiTouchDoes) {
  std::string out;
  ASSERT_EQ(test::run_command("ldd " + kFreehoiBin, &out), 0) << out;
  EXPECT_EQ(out.find("libtorch"), std::string::npos) << out;
  EXPECT_EQ(out.find("libc10"), std::string::npos) << out;
  ASSERT_EQ(test::run_command("ldd " + kTouchBin, &out), 0) << out;
  EXPECT_NE(out.find("libtorch_cpu"), std::string::npos) << out;
}

// A freehoi without freehoi-touch beside it still runs every other command, and says what is
// missing for train and generate (exit 127, as a shell does for a program not found).
TEST(LibtorchProcess, TrainAndGenerateNeedFreehoiTouchBesideFreehoi) {
  test::TempDir dir;
  const fs::path alone = dir / "bin/freehoi";
  fs::create_directories(alone.parent_path());
  fs::copy_file(kFreehoiBin, alone);
  std::string out;
  ASSERT_EQ(test::run_command(alone.string() + " schema", &out), 0) << out;
  for (const char* command : {"train", "generate"}) {
    EXPECT_EQ(test::run_command(alone.string() + " " + command + " --help", &out), 127) << out;
    EXPECT_NE(out.find("cannot run " + (dir / "bin/freehoi-touch")), std::string::npos) << out;
  }
  // Beside it (a symlink, as a package might install it), they run there.
  fs::create_symlink(kTouchBin, dir / "bin/freehoi-touch");
  ASSERT_EQ(test::run_command(alone.string() + " train --help", &out), 0) << out;
  EXPECT_NE(out.find("--micro-batches"), std::string::npos) << out;
}

// train, generate, and rerun of the generated store, through freehoi: the generated store
// again byte for byte (rerun of a libtorch command's store runs in freehoi-touch too); and
// generation on objects imported with another point count than the model's.
TEST(LibtorchProcess, TrainGenerateAndRerunThroughFreehoi) {
  test::TempDir dir;
  fs::create_directories(dir / "meshes");
  test::write_sphere_obj(dir / "meshes/small.obj", 0.03, 2);
  test::write_sphere_obj(dir / "meshes/large.obj", 0.05, 2);
  ImportMeshesOptions imp;
  imp.input_dir = dir / "meshes";
  imp.store_dir = dir / "objects";
  imp.run.progress = false;
  imp.sample.num_points = 128;
  ASSERT_EQ(import_meshes(imp).failed, 0u);
  HoiDemoOptions h;
  h.objects_store = dir / "objects";
  h.out_store = dir / "hoi";
  h.run.progress = false;
  ASSERT_EQ(build_hoi_demo(h).written, 6u);
  // A model small enough to train in seconds.
  const nlohmann::json tiny = {{"config",
                                {{"object_points", 128},
                                 {"text_dim", 16},
                                 {"hash_buckets", 64},
                                 {"point_width", 16},
                                 {"cvae_latent", 4},
                                 {"latent", 32},
                                 {"layers", 2},
                                 {"first_local_block", 1},
                                 {"feed_forward", 32},
                                 {"local_object", 8},
                                 {"local_hand", 4},
                                 {"diffusion_steps", 10}}},
                               {"epochs", 1},
                               {"batch", 3}};
  std::ofstream(dir / "tiny.json") << tiny.dump();
  std::string out;
  ASSERT_EQ(run_freehoi("train --settings " + (dir / "tiny.json") + " --data " + (dir / "hoi") +
                            " --out " + (dir / "run") + " --no-progress --threads 1",
                        &out),
            0)
      << out;
  ASSERT_TRUE(fs::exists(dir / "run/latest")) << out;
  const std::string generate =
      "generate --model " + (dir / "run") + " --captions " + (dir / "hoi") +
      " --split all --tta-iterations 2 --no-push-out --no-contact-closing --no-progress";
  ASSERT_EQ(run_freehoi(generate + " --out " + (dir / "gen"), &out), 0) << out;
  EXPECT_NE(out.find("generate: 6 samples written (0 failed)"), std::string::npos) << out;
  // The training captions themselves: no word is new.
  EXPECT_EQ(out.find("no training caption had"), std::string::npos) << out;
  // Each sample's PD against its object in Quality (the same as from its stored vertices), and
  // their mean in what generate printed.
  {
    StoreReader gen(dir / "gen", component_catalog());
    double pd_sum = 0;
    for (EntityId id : gen.ids()) {
      EntityRecord e(id);
      gen.read(id, e);
      const auto* q = e.find<Quality>();
      ASSERT_TRUE(q && e.find<HandVertices>() && e.find<ObjectMesh>()) << id;
      const double pd =
          penetration_depth_cm(e.find<HandVertices>()->vertices, seal_mesh(*e.find<ObjectMesh>()));
      EXPECT_NEAR(q->get("pd_cm"), pd, 1e-6) << id;
      EXPECT_TRUE(q->get("contact") == 0 || q->get("contact") == 1) << id;
      pd_sum += pd;
    }
    char mean[64];
    std::snprintf(mean, sizeof mean, "PD mean %.3f cm", pd_sum / 6);
    EXPECT_NE(out.find(mean), std::string::npos) << mean << "\n" << out;
  }
  // Objects imported with another count than the model's 128 points: drawn anew from their
  // meshes, every sample generated.
  imp.store_dir = dir / "objects-200";
  imp.sample.num_points = 200;
  ASSERT_EQ(import_meshes(imp).failed, 0u);
  ASSERT_EQ(
      run_freehoi("generate --model " + (dir / "run") + " --objects " + (dir / "objects-200") +
                      " --text 'poke it with the index finger, blorf' " +
                      "--tta-iterations 2 --no-push-out --no-contact-closing --no-progress --out " +
                      (dir / "gen-200"),
                  &out),
      0)
      << out;
  EXPECT_NE(out.find("generate: 2 samples written (0 failed)"), std::string::npos) << out;
  // A word the training never saw: generated, and said once for the run.
  const std::size_t said = out.find("2 of 2 captions have words no training caption had");
  EXPECT_NE(said, std::string::npos) << out;
  EXPECT_EQ(out.find("no training caption had", out.find('\n', said)), std::string::npos) << out;
  EXPECT_NE(out.find("'blorf'"), std::string::npos) << out;
  ASSERT_EQ(run_freehoi("rerun " + (dir / "gen") + " --out " + (dir / "again"), &out), 0) << out;
  EXPECT_NE(out.find("rerun: freehoi generate"), std::string::npos) << out;
  std::size_t shards = 0;
  for (const auto& e : fs::directory_iterator(dir / "gen"))
    if (e.path().extension() == ".h5") {
      ++shards;
      EXPECT_TRUE(file_bytes(e.path()) == file_bytes(dir / "again" / e.path().filename()))
          << e.path().filename() << " differs after rerun";
    }
  EXPECT_GT(shards, 0u);
}

}  // namespace
}  // namespace freehoi
