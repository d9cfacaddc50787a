// The command table as a user meets it (cli/command.hpp): `freehoi settings` prints every
// graph command's settings, --settings reads them back (flags given win, bad keys are named),
// Provenance records the command and its settings, and `freehoi rerun` writes the same store
// again, byte for byte.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "components/catalog.hpp"
#include "components/object_points.hpp"
#include "engine/provenance.hpp"
#include "engine/store/store_reader.hpp"
#include "product_util.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

const std::string kBin = test::freehoi_bin();

int freehoi(const std::string& args, std::string* out = nullptr) {
  return test::run_command(kBin + " " + args, out);
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Every shard of `a` has the same bytes in `b` (and b has no other shard).
void expect_same_shards(const fs::path& a, const fs::path& b) {
  std::set<std::string> names_a, names_b;
  for (const auto& e : fs::directory_iterator(a))
    if (e.path().extension() == ".h5") names_a.insert(e.path().filename());
  for (const auto& e : fs::directory_iterator(b))
    if (e.path().extension() == ".h5") names_b.insert(e.path().filename());
  ASSERT_FALSE(names_a.empty()) << a;
  EXPECT_EQ(names_a, names_b);
  for (const auto& n : names_a)
    EXPECT_TRUE(read_file(a / n) == read_file(b / n))
        << n << " differs between " << a << " and " << b;
}

std::size_t points_of_first(const std::string& store) {
  StoreReader r(store, component_catalog());
  EntityRecord e;
  r.read(r.ids().at(0), e);
  return static_cast<std::size_t>(e.find<ObjectPoints>()->points.rows());
}

TEST(Commands, EveryGraphCommandsSettingsPrintAndReadBack) {
  const std::vector<std::string> with_settings = {
      "demo",        "import-meshes", "synth-clips", "synth-objects", "construct",
      "reconstruct", "build-dataset", "contacts",    "split",         "synth-hoi",
      "train",       "generate",      "evaluate"};
  test::TempDir dir;
  std::string out;
  // The commands without settings say which have them: the list above, complete.
  ASSERT_EQ(freehoi("settings info", &out), 2) << out;
  std::string named = out.substr(out.find("these do: ") + 10);
  named = named.substr(0, named.find('\n'));
  std::string expected;
  for (const auto& c : with_settings) expected += (expected.empty() ? "" : ", ") + c;
  EXPECT_EQ(named, expected);
  for (const auto& c : with_settings) {
    ASSERT_EQ(freehoi("settings " + c, &out), 0) << c << ": " << out;
    const nlohmann::json j = nlohmann::json::parse(out);
    ASSERT_TRUE(j.is_object()) << c;
    const std::string file = dir / (c + ".json");
    std::ofstream(file) << j.dump(2);
    // Read back whole: accepted (--help then exits 0 without running).
    EXPECT_EQ(freehoi(c + " --settings " + file + " --help", &out), 0) << c << ": " << out;
    ASSERT_EQ(freehoi("settings " + c + " --describe", &out), 0) << c;
    EXPECT_GT(std::count(out.begin(), out.end(), '\n'), 3) << c;
  }
  // The reconstruction's and TOUCH's constants the issue names are among them.
  ASSERT_EQ(freehoi("settings reconstruct --describe", &out), 0);
  for (const char* key : {"alignment.alignment.sinkhorn_epsilon_px2", "elevation.coarse",
                          "elevation.lo_deg", "hand_object.refinement.mask_weight",
                          "hand_object.refinement.physics.penetration", "contacts.alpha"})
    EXPECT_NE(out.find(key), std::string::npos) << key;
  ASSERT_EQ(freehoi("settings generate --describe", &out), 0);
  EXPECT_NE(out.find("tta_refinement.iterations"), std::string::npos);
  ASSERT_EQ(freehoi("settings train --describe", &out), 0);
  EXPECT_NE(out.find("config.lambda_dmap"), std::string::npos);
  const auto at = out.find("\nrun.threads ");
  ASSERT_NE(at, std::string::npos) << out;
  std::istringstream line(out.substr(at + 1));
  std::string key, value;
  line >> key >> value;
  EXPECT_EQ(value, "0") << "train defaults to all cores like every other command";
}

TEST(Commands, ASettingsFileRunsTheCommandFlagsWinAndRerunRepeatsIt) {
  test::TempDir dir;
  fs::create_directories(dir / "meshes");
  test::write_sphere_obj(dir / "meshes/ball.obj", 0.04, 2);
  test::write_sphere_obj(dir / "meshes/pea.obj", 0.01, 1);
  const std::string settings = dir / "import.json";
  std::ofstream(settings) << nlohmann::json{
      {"input_dir", dir / "meshes"},
      {"store_dir", dir / "a"},
      {"sample", {{"num_points", 64}}},
      {"run",
       {{"progress", false}}}}.dump();
  std::string out;
  ASSERT_EQ(freehoi("import-meshes --settings " + settings, &out), 0) << out;
  EXPECT_EQ(points_of_first(dir / "a"), 64u);
  ASSERT_EQ(
      freehoi("import-meshes --settings " + settings + " --out " + (dir / "b") + " --points 32",
              &out),
      0)
      << out;
  EXPECT_EQ(points_of_first(dir / "b"), 32u);  // the flag wins over the file

  // Provenance: the command and its final settings.
  {
    StoreReader r(dir / "b", component_catalog());
    EntityRecord e;
    r.read(r.ids().at(0), e);
    const Provenance* p = e.find<Provenance>();
    ASSERT_NE(p, nullptr);
    EXPECT_EQ(p->command, "import-meshes");
    const nlohmann::json s = nlohmann::json::parse(p->settings);
    EXPECT_EQ(s["sample"]["num_points"], 32);
    EXPECT_EQ(s["input_dir"], dir / "meshes");
    // Not what was written where, nor how many threads: the same run into another store, on
    // other threads, records the same settings.
    EXPECT_FALSE(s.contains("store_dir"));
    EXPECT_FALSE(s["run"].contains("threads"));
  }

  // rerun: the same store again, byte for byte, and the Provenance time kept.
  ASSERT_EQ(freehoi("rerun " + (dir / "b") + " --out " + (dir / "c"), &out), 0) << out;
  EXPECT_NE(out.find("freehoi import-meshes with the settings of"), std::string::npos) << out;
  expect_same_shards(dir / "b", dir / "c");

  // Bad files and missing inputs: exit 2, naming the key.
  const std::string bad = dir / "bad.json";
  std::ofstream(bad) << R"({"sample": {"nmu_points": 5}})";
  EXPECT_EQ(
      freehoi("import-meshes --settings " + bad + " " + (dir / "meshes") + " --out " + (dir / "d"),
              &out),
      2);
  EXPECT_NE(out.find("unknown setting sample.nmu_points"), std::string::npos) << out;
  EXPECT_NE(out.find(bad), std::string::npos) << out;
  std::ofstream(bad) << "{ not json";
  EXPECT_EQ(freehoi("import-meshes --settings " + bad, &out), 2);
  EXPECT_NE(out.find("not JSON"), std::string::npos) << out;
  EXPECT_EQ(freehoi("import-meshes --out " + (dir / "e"), &out), 2);
  EXPECT_NE(out.find("DIR is required (or input_dir in --settings)"), std::string::npos) << out;
  EXPECT_EQ(
      freehoi("import-meshes " + (dir / "meshes") + " --out " + (dir / "e") + " --no-such-flag",
              &out),
      2);
  EXPECT_FALSE(fs::exists(dir / "e"));
}

// The demo's object store, rerun from its Provenance: the same shards, byte for byte.
TEST(Commands, RerunReproducesTheDemoStoreByteForByte) {
  if (FREEHOI_SANITIZED) GTEST_SKIP() << "release builds only (the whole demo twice)";
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(freehoi("demo --out " + (dir / "demo") + " --no-progress", &out), 0) << out;
  ASSERT_EQ(freehoi("rerun " + (dir / "demo") + " --out " + (dir / "again"), &out), 0) << out;
  expect_same_shards(dir / "demo", dir / "again");
  expect_same_shards(dir / "demo-hoi", dir / "again-hoi");
}

}  // namespace
}  // namespace freehoi
