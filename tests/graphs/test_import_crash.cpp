// kill -9 at many moments of a writing run: the store must always open, hold only complete
// entities, and --resume must finish the job without losing or duplicating any.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <thread>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "product_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;
constexpr int kMeshes = 300;

pid_t spawn_import(const std::string& meshes, const std::string& store) {
  return test::spawn({test::freehoi_bin(), "import-meshes", meshes, "--out", store, "--resume",
                      "--shard-entities", "8", "--threads", "2", "--no-progress"});
}

// Opens the store and checks every entity is whole; returns the set of keys.
std::multiset<std::string> check_store(const std::string& store) {
  std::multiset<std::string> keys;
  if (!fs::exists(store)) return keys;
  StoreReader r(store, component_catalog());  // throws if a shard is unreadable
  r.verify();
  EntityRecord e;
  for (EntityId id : r.ids()) {
    r.read(id, e);
    const auto* src = e.find<SourceFile>();
    EXPECT_NE(src, nullptr);
    if (!src) continue;
    keys.insert(src->key);
    EXPECT_EQ(id, entity_id_from_key(src->key));
    if (src->key == "broken.obj") {
      EXPECT_NE(e.find<Failure>(), nullptr);
      continue;
    }
    if (const auto* f = e.find<Failure>()) ADD_FAILURE() << f->message;
    EXPECT_NE(e.find<ObjectMesh>(), nullptr);
    if (const auto* p = e.find<ObjectPoints>()) {
      EXPECT_EQ(p->points.rows(), 3000);
    } else {
      ADD_FAILURE() << src->key << " has no ObjectPoints";
    }
    EXPECT_NE(e.find<Provenance>(), nullptr);
    EXPECT_NE(e.find<Quality>(), nullptr);
  }
  return keys;
}

TEST(StoreCrash, KillNineAtManyMomentsThenResume) {
  test::TempDir dir;
  const std::string meshes = dir / "meshes", store = dir / "store";
  fs::create_directories(meshes);
  for (int i = 0; i < kMeshes - 1; ++i)
    test::write_sphere_obj(meshes + "/m" + std::to_string(1000 + i) + ".obj", 0.05, 3);
  std::ofstream(meshes + "/broken.obj") << "v 0 0 0\nv 1 0 0\nf 1 2 5\n";

  auto shards = [&] { return test::count_files(store, ".h5"); };
  auto tmp_exists = [&] { return test::count_files(store, ".tmp") > 0; };
  // Each moment: when to kill, relative to the state when the run started.
  std::vector<std::pair<std::string, std::function<std::function<bool()>()>>> moments = {
      {"at once", [] { return [] { return true; }; }},
      {"while a shard is being written", [&] { return tmp_exists; }},
      {"after one new shard",
       [&] {
         int s0 = shards();
         return std::function<bool()>([&, s0] { return shards() >= s0 + 1; });
       }},
      {"after three new shards",
       [&] {
         int s0 = shards();
         return std::function<bool()>([&, s0] { return shards() >= s0 + 3; });
       }},
      {"while a shard is being written again", [&] { return tmp_exists; }},
      {"after two new shards",
       [&] {
         int s0 = shards();
         return std::function<bool()>([&, s0] { return shards() >= s0 + 2; });
       }},
  };
  std::size_t last = 0;
  int killed_mid_run = 0;
  for (auto& [what, make_condition] : moments) {
    auto condition = make_condition();
    const pid_t pid = spawn_import(meshes, store);
    const bool running = test::wait_until(pid, condition);
    if (running) {
      kill(pid, SIGKILL);
      ++killed_mid_run;
    }
    int status = 0;
    waitpid(pid, &status, 0);
    SCOPED_TRACE("killed " + what);
    const auto keys = check_store(store);
    for (auto& k : keys) EXPECT_EQ(keys.count(k), 1u) << "duplicated " << k;
    EXPECT_GE(keys.size(), last);  // nothing committed is ever lost
    last = keys.size();
  }
  EXPECT_GE(killed_mid_run, 5);
  EXPECT_LT(last, static_cast<std::size_t>(kMeshes)) << "the runs finished before the kills";

  const pid_t pid = spawn_import(meshes, store);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const auto keys = check_store(store);
  EXPECT_EQ(keys.size(), static_cast<std::size_t>(kMeshes));
  for (auto& k : keys) EXPECT_EQ(keys.count(k), 1u);
  EXPECT_EQ(test::count_files(store, ".tmp"), 0);
}

TEST(StoreCrash, InterruptFlushesAndExits130) {
  test::TempDir dir;
  const std::string meshes = dir / "meshes", store = dir / "store";
  fs::create_directories(meshes);
  for (int i = 0; i < 200; ++i)
    test::write_sphere_obj(meshes + "/m" + std::to_string(i) + ".obj", 0.05, 3);
  const pid_t pid = spawn_import(meshes, store);
  test::wait_until(pid, [&] { return test::count_files(store, ".h5") >= 2; });
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  const auto keys = check_store(store);
  if (keys.size() < 200u) {
    EXPECT_EQ(WEXITSTATUS(status), 130);  // stopped early, and said so
  }
  // Entities in flight were finished and flushed, not dropped: the count is not a multiple
  // of the shard size unless by chance, and nothing is half-written (check_store).
  EXPECT_GE(keys.size(), 16u);
  EXPECT_EQ(test::count_files(store, ".tmp"), 0);
}

}  // namespace
}  // namespace freehoi
