// A store's disk as users meet it: full (ENOSPC), read-only, removed under a running writer,
// and directories that are not stores. Each ends in one clear error naming the store and the
// cause; the shards finished before stay intact and a resumed run completes.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <random>

#include "engine/pipeline.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/shard_file.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;
using test::test_catalog;

// Entities of ~100 KB of incompressible points each.
class BigSource : public EntitySource {
 public:
  explicit BigSource(int n) : n_(n) {}
  bool next(EntityRecord& out) override {
    if (i_ == n_) return false;
    const std::string key = "big/" + std::to_string(i_);
    out.set_id(entity_id_from_key(key));
    out.emplace(SourceFile{key, "", ""});
    test::Cloud c;
    std::mt19937 rng(static_cast<unsigned>(i_));
    std::uniform_real_distribution<float> u(-1, 1);
    c.points.resize(8500, 3);
    for (Eigen::Index r = 0; r < c.points.rows(); ++r)
      for (int k = 0; k < 3; ++k) c.points(r, k) = u(rng);
    out.emplace(std::move(c));
    ++i_;
    return true;
  }

 private:
  int n_, i_ = 0;
};

std::size_t verified_entities(const std::string& store) {
  StoreReader r(store, test_catalog());
  r.verify();
  return r.entities();
}

PipelineSummary write_big(const std::string& store, int n, OpenMode mode) {
  Scheduler nothing;
  WriteOptions wo;
  wo.shard_entities = 4;
  StoreWriter w(store, test_catalog(), mode, wo);
  BigSource src(n);
  PipelineOptions po;
  po.progress = false;
  return run_to_store(nothing, src, w, po);
}

// The disk a store takes is its files' size: the space reserved before a shard is written is
// given back when it is closed, on ext4 (the build tree) and on tmpfs. (A hole punched past
// the file's end gave nothing back on ext4: a 7.5 MB store took 15 MB.)
TEST(StoreErrors, DiskUsageIsTheShardsOwnSize) {
  const test::TempDir tmp;  // under $TMPDIR or /tmp (ext4 on the CI machines)
  std::vector<std::string> roots = {tmp.path()};
  if (fs::is_directory("/dev/shm")) roots.push_back("/dev/shm");
  for (const std::string& root : roots) {
    const fs::path store = fs::path(root) / ("freehoi-du-" + std::to_string(::getpid()));
    fs::remove_all(store);
    StoreWriter w(store.string(), test_catalog(), OpenMode::kCreate, {});
    std::mt19937 rng(5);
    for (int i = 0; i < 12; ++i) {  // ~8 MB raw; low-entropy bytes deflate to about a third
      EntityRecord e(entity_id_from_key("du/" + std::to_string(i)));
      test::Notes n;
      n.bytes.resize(700000);
      for (auto& b : n.bytes) b = static_cast<std::uint8_t>(rng() % 6);
      e.emplace(std::move(n));
      w.add(e);
    }
    w.close();
    std::uint64_t apparent = 0, used = 0;
    for (const auto& f : fs::directory_iterator(store)) {
      struct stat st {};
      ASSERT_EQ(::stat(f.path().c_str(), &st), 0);
      apparent += static_cast<std::uint64_t>(st.st_size);
      used += static_cast<std::uint64_t>(st.st_blocks) * 512;
    }
    std::printf("%s: %llu bytes of files on %llu bytes of disk\n", root.c_str(),
                static_cast<unsigned long long>(apparent), static_cast<unsigned long long>(used));
    EXPECT_GT(apparent, 1u << 20) << root;
    EXPECT_LE(used, apparent + apparent / 10 + 65536)
        << root << ": the store's files take " << used << " bytes of disk for " << apparent;
    fs::remove_all(store);
  }
}

// The mechanism itself, on a plain file: 8 MiB reserved, 3 MiB written, the rest given back.
TEST(StoreErrors, AReserveIsGivenBackPastTheFilesEnd) {
  const test::TempDir tmp;
  std::vector<std::string> roots = {tmp.path()};
  if (fs::is_directory("/dev/shm")) roots.push_back("/dev/shm");
  for (const std::string& root : roots) {
    const std::string path = root + "/freehoi-reserve-" + std::to_string(::getpid());
    { std::ofstream(path, std::ios::binary); }
    reserve_disk_space(path, 8u << 20);
    { std::ofstream(path, std::ios::binary | std::ios::in) << std::string(3u << 20, 'x'); }
    release_disk_reserve(path);
    struct stat st {};
    ASSERT_EQ(::stat(path.c_str(), &st), 0);
    EXPECT_EQ(st.st_size, 3 << 20) << root;
    EXPECT_LE(static_cast<std::uint64_t>(st.st_blocks) * 512, (3u << 20) + 65536)
        << root << ": " << st.st_blocks * 512 << " bytes of disk for a 3 MiB file";
    fs::remove(path);
  }
}

TEST(StoreErrors, DiskFullIsOneErrorThenResumeCompletes) {
  test::TempDir dir;
  test::TmpfsMount mnt(dir / "mnt", 3);
  if (!mnt.ok()) GTEST_SKIP() << mnt.why();
  const std::string store = dir / "mnt/store";
  try {
    write_big(store, 80, OpenMode::kCreate);  // ~8 MB into 3 MB
    FAIL() << "wrote 8 MB into a 3 MB file system";
  } catch (const h5::StoreError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.os_error(), ENOSPC) << what;
    EXPECT_NE(what.find("store " + store), std::string::npos) << what;
    EXPECT_NE(what.find("No space left on device"), std::string::npos) << what;
    EXPECT_NE(what.find("--resume"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
  }
  const std::size_t kept = verified_entities(store);
  EXPECT_GT(kept, 0u);
  EXPECT_EQ(kept % 4, 0u);  // whole shards only
  for (const auto& f : fs::directory_iterator(store))
    EXPECT_FALSE(f.path().string().ends_with(".tmp")) << f.path();
  ASSERT_TRUE(mnt.resize(64));
  const PipelineSummary s = write_big(store, 80, OpenMode::kAppend);
  EXPECT_EQ(s.skipped, kept);
  EXPECT_EQ(s.stored, 80 - kept);
  EXPECT_EQ(verified_entities(store), 80u);
}

TEST(StoreErrors, ReadOnlyStoreSaysReadOnly) {
  test::TempDir dir;
  test::TmpfsMount mnt(dir / "mnt", 16);
  if (!mnt.ok()) GTEST_SKIP() << mnt.why();
  const std::string store = dir / "mnt/store";
  write_big(store, 6, OpenMode::kCreate);
  ASSERT_TRUE(mnt.read_only(true));
  try {
    StoreWriter w(store, test_catalog(), OpenMode::kAppend);
    FAIL() << "opened a read-only store for writing";
  } catch (const h5::StoreError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("read-only"), std::string::npos) << what;
    EXPECT_EQ(what.find("another process"), std::string::npos) << what;
    EXPECT_NE(what.find(store), std::string::npos) << what;
  }
  EXPECT_EQ(verified_entities(store), 6u);  // reading still works
  mnt.read_only(false);
}

TEST(StoreErrors, DirectoryRemovedUnderTheWriter) {
  test::TempDir dir;
  const std::string store = dir / "store";
  StoreWriter w(store, test_catalog(), OpenMode::kCreate);
  BigSource src(3);
  EntityRecord e;
  while (src.next(e)) w.add(e);
  fs::remove_all(store);
  try {
    w.close();
    FAIL() << "closed a store whose directory was removed";
  } catch (const h5::StoreError& ex) {
    const std::string what = ex.what();
    EXPECT_EQ(ex.os_error(), ENOENT) << what;
    EXPECT_NE(what.find("store " + store), std::string::npos) << what;
    EXPECT_NE(what.find("No such file or directory"), std::string::npos) << what;
  }
}

TEST(StoreErrors, DirectoriesThatAreNotStores) {
  try {
    StoreReader r("/etc", test_catalog());
    FAIL() << "/etc opened as a store";
  } catch (const h5::StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("/etc is not a freehoi store"), std::string::npos)
        << e.what();
  }
  test::TempDir dir;
  { StoreWriter w(dir / "empty", test_catalog(), OpenMode::kCreate); }
  EXPECT_EQ(StoreReader(dir / "empty", test_catalog()).entities(), 0u);  // an empty store is one
  EXPECT_THROW(StoreWriter(dir / "empty/freehoi-store.json", test_catalog(), OpenMode::kAppend),
               h5::StoreError);
}

// jsfive (pure JavaScript, npm; what a browser-side viewer would use) reads a shard's chunked,
// shuffled, deflated, Fletcher-32 datasets with the values h5py reads: the shards are in the
// HDF5 1.8 format (tests/js/read_shard.mjs; scripts/setup installs jsfive).
TEST(Store, JsfiveReadsTheSameValuesAsH5py) {
  const std::string jsfive = test::source_dir() + "/data/cache/node/node_modules/jsfive";
  if (!fs::exists(jsfive)) GTEST_SKIP() << "jsfive is not installed (scripts/setup installs it)";
  test::TempDir dir;
  WriteOptions wo;
  wo.chunk_bytes = 1024;  // several chunks per dataset
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate, wo);
    for (int i = 0; i < 30; ++i) {
      EntityRecord e(entity_id_from_key("js/" + std::to_string(i)));
      test::fill_test_entity(e, static_cast<std::uint64_t>(i) + 1);
      w.add(e);
    }
  }
  const std::string shard = dir / "s/shard-000000.h5";
  std::string out;
  ASSERT_EQ(test::run_command("NODE_PATH=" + test::source_dir() +
                                  "/data/cache/node/node_modules node " + test::source_dir() +
                                  "/tests/js/read_shard.cjs " + shard + " > " + (dir / "js.json"),
                              &out),
            0)
      << out;
  ASSERT_EQ(test::run_python("compare_jsfive.py", shard + " " + (dir / "js.json"), &out), 0) << out;
  // Every dataset h5py sees (the index, every component's chunked fields) was read alike.
  EXPECT_NE(out.find(" 0 differences"), std::string::npos) << out;
}

}  // namespace
}  // namespace freehoi
