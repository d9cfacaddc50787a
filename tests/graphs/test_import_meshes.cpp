// import-meshes as users run it: the same store for 1 and 2 threads, folders of symlinks, a
// full disk, a read-only store, directories that are not stores.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/import_meshes.hpp"
#include "product_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

std::string bin() { return test::freehoi_bin(); }

int lines(const std::string& s) {
  int n = 0;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) n += !l.empty();
  return n;
}

// Same inputs and seed, 1 or 2 threads: the stores must hold the same datasets.
TEST(ImportMeshes, SameStoreWithOneAndTwoThreads) {
  test::TempDir dir;
  const std::string meshes = dir / "meshes";
  fs::create_directories(meshes + "/sub");
  for (int i = 0; i < 24; ++i)
    test::write_sphere_obj(meshes + (i % 3 ? "/" : "/sub/") + "s" + std::to_string(i) + ".obj",
                           0.02 + 0.005 * i, 1 + i % 3);
  std::ofstream(meshes + "/broken.obj") << "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n";
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);
  for (int threads : {1, 2}) {
    ImportMeshesOptions o;
    o.input_dir = meshes;
    o.store_dir = dir / ("store" + std::to_string(threads));
    o.run.threads = threads;
    o.run.progress = false;
    o.sample.num_points = 500;
    o.run.write.shard_entities = 5;
    const auto res = import_meshes(o);
    EXPECT_EQ(res.written, 25u);
    EXPECT_EQ(res.failed, 1u);
  }
  unsetenv("SOURCE_DATE_EPOCH");
  std::string out;
  const int rc =
      test::run_python("compare_stores.py", (dir / "store1") + " " + (dir / "store2"), &out);
  EXPECT_EQ(rc, 0) << out;
}

// 300 symlinks to one mesh (how subsets of big datasets are assembled) are 300 entities, keyed
// by the links' names; a symlinked directory is followed, a loop of links is not followed twice.
TEST(ImportMeshes, SymlinkedInputsAreEntitiesOfTheirOwn) {
  test::TempDir dir;
  const std::string real = dir / "real", links = dir / "links";
  fs::create_directories(real);
  fs::create_directories(links + "/more");
  test::write_sphere_obj(real + "/ball.obj", 0.03, 2);
  for (int i = 0; i < 300; ++i)
    fs::create_symlink(real + "/ball.obj", links + "/l" + std::to_string(i) + ".obj");
  fs::create_directory_symlink(real, links + "/more/realdir");
  fs::create_directory_symlink(links + "/more", links + "/more/loop");  // a cycle
  ImportMeshesOptions o;
  o.input_dir = links;
  o.store_dir = dir / "store";
  o.run.progress = false;
  o.sample.num_points = 200;
  const auto res = import_meshes(o);
  EXPECT_EQ(res.found, 301u);
  EXPECT_EQ(res.written, 301u);
  EXPECT_EQ(res.failed, 0u);
  EXPECT_TRUE(res.duplicates.empty());
  StoreReader r(dir / "store", component_catalog());
  EXPECT_EQ(r.entities(), 301u);
  EntityRecord e;
  r.read(entity_id_from_key("l7.obj"), e);
  EXPECT_EQ(e.find<SourceFile>()->key, "l7.obj");
  r.read(entity_id_from_key("more/realdir/ball.obj"), e);
  EXPECT_NE(e.find<ObjectPoints>(), nullptr);
}

// A full disk ends in one clear line naming the store and the cause, exit 1; the finished
// shards verify; after the file system grows, --resume completes the store.
TEST(ImportMeshes, FullDiskThenResume) {
  test::TempDir dir;
  test::TmpfsMount mnt(dir / "mnt", 3);
  if (!mnt.ok()) GTEST_SKIP() << mnt.why();
  const std::string meshes = dir / "meshes", store = dir / "mnt/store";
  fs::create_directories(meshes);
  for (int i = 0; i < 40; ++i)
    test::write_sphere_obj(meshes + "/m" + std::to_string(i) + ".obj", 0.05, 4);
  const std::string cmd =
      bin() + " import-meshes " + meshes + " --out " + store + " --shard-entities 2 --no-progress";
  std::string out;
  EXPECT_EQ(test::run_command("(" + cmd + " 2>&1 >/dev/null)", &out), 1) << out;  // stderr only
  EXPECT_LE(lines(out), 3) << out;
  EXPECT_NE(out.find("store " + store), std::string::npos) << out;
  EXPECT_NE(out.find("No space left on device"), std::string::npos) << out;
  EXPECT_EQ(test::run_command(bin() + " info " + store + " --verify > /dev/null", &out), 0) << out;
  ASSERT_TRUE(mnt.resize(256));
  EXPECT_EQ(test::run_command(cmd + " --resume", &out), 0) << out;
  StoreReader r(store, component_catalog());
  r.verify();
  EXPECT_EQ(r.entities(), 40u);
}

TEST(ImportMeshes, ReadOnlyStoreAndDirectoriesThatAreNotStores) {
  test::TempDir dir;
  std::string out;
  EXPECT_EQ(test::run_command(bin() + " info /etc", &out), 1) << out;
  EXPECT_NE(out.find("/etc is not a freehoi store"), std::string::npos) << out;
  EXPECT_EQ(lines(out), 1) << out;
  test::TmpfsMount mnt(dir / "mnt", 16);
  if (!mnt.ok()) GTEST_SKIP() << mnt.why();
  const std::string meshes = dir / "meshes", store = dir / "mnt/store";
  fs::create_directories(meshes);
  for (int i = 0; i < 3; ++i)
    test::write_sphere_obj(meshes + "/m" + std::to_string(i) + ".obj", 0.05, 2);
  ASSERT_EQ(test::run_command(
                bin() + " import-meshes " + meshes + " --out " + store + " --no-progress", &out),
            0)
      << out;
  test::write_sphere_obj(meshes + "/new.obj", 0.05, 2);
  ASSERT_TRUE(mnt.read_only(true));
  EXPECT_EQ(test::run_command("(" + bin() + " import-meshes " + meshes + " --out " + store +
                                  " --resume --no-progress 2>&1 >/dev/null)",
                              &out),
            1);
  EXPECT_NE(out.find("read-only"), std::string::npos) << out;
  EXPECT_EQ(out.find("another process"), std::string::npos) << out;
  EXPECT_EQ(lines(out), 1) << out;
  EXPECT_EQ(test::run_command(bin() + " info " + store + " --verify > /dev/null", &out), 0) << out;
  mnt.read_only(false);
}

}  // namespace
}  // namespace freehoi
