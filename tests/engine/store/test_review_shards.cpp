// Review shards (engine/store/review_shards.hpp): append-only, later decisions win, h5py reads
// them, `review=` queries see them, and bad or unwritable stores are clear errors.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cerrno>
#include <filesystem>
#include <fstream>

#include "engine/entity_record.hpp"
#include "engine/pipeline.hpp"
#include "engine/query.hpp"
#include "engine/scheduler.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/review_shards.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;
using test::test_catalog;

// A store of `n` test entities; returns their ids in store order.
std::vector<EntityId> write_store(const std::string& dir, int n) {
  {
    StoreWriter w(dir, test_catalog(), OpenMode::kCreate);
    for (int i = 0; i < n; ++i) {
      EntityRecord e(static_cast<EntityId>(1000 + i));
      test::fill_test_entity(e, static_cast<std::uint64_t>(i));
      w.add(e);
    }
    w.close();
  }
  return StoreReader(dir, test_catalog()).ids();
}

ReviewDecision decision(EntityId id, ReviewVerdict v, std::string note, std::int64_t t) {
  return ReviewDecision{id, v, std::move(note), t};
}

TEST(ReviewShards, LaterDecisionsOverrideAndFinishedShardsAreNeverRewritten) {
  test::TempDir dir;
  const std::string store = dir / "store";
  const auto ids = write_store(store, 6);
  EXPECT_TRUE(read_reviews(store).empty());
  const std::string first = append_review_shard(
      store, {decision(ids[0], ReviewVerdict::kAccepted, "fine", 10),
              decision(ids[1], ReviewVerdict::kRejected, "hand floats", 11),
              decision(ids[0], ReviewVerdict::kRejected, "second thought", 12)});
  struct stat before {};
  ASSERT_EQ(::stat(first.c_str(), &before), 0);
  const std::string second =
      append_review_shard(store, {decision(ids[1], ReviewVerdict::kAccepted, "", 20),
                                  decision(ids[2], ReviewVerdict::kNone, "unsure: thumb", 21)});
  EXPECT_EQ(fs::path(first).filename(), "review-000000.h5");
  EXPECT_EQ(fs::path(second).filename(), "review-000001.h5");
  EXPECT_EQ(review_shard_paths(store), (std::vector<std::string>{first, second}));
  struct stat after {};
  ASSERT_EQ(::stat(first.c_str(), &after), 0);
  EXPECT_EQ(before.st_ino, after.st_ino);
  EXPECT_EQ(before.st_mtim.tv_nsec, after.st_mtim.tv_nsec);
  EXPECT_EQ(before.st_size, after.st_size);

  const auto r = read_reviews(store);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r.at(ids[0]).verdict, ReviewVerdict::kRejected);  // later row of the same shard
  EXPECT_EQ(r.at(ids[0]).note, "second thought");
  EXPECT_EQ(r.at(ids[1]).verdict, ReviewVerdict::kAccepted);  // later shard
  EXPECT_EQ(r.at(ids[1]).note, "");
  EXPECT_EQ(r.at(ids[2]).verdict, ReviewVerdict::kNone);
  EXPECT_EQ(r.at(ids[2]).time_unix_s, 21);
  // No .tmp left behind, and the store still opens and verifies.
  for (const auto& e : fs::directory_iterator(fs::path(store) / "reviews"))
    EXPECT_EQ(e.path().extension(), ".h5") << e.path();
  StoreReader(store, test_catalog()).verify();

  // The query language sees the effective verdicts.
  const StoreReader reader(store, test_catalog());
  const auto select = [&](const std::string& where) {
    const Query q(where, test_catalog());
    EXPECT_NE(q.columns() & kIndexReview, 0u) << where;
    return q.select(reader.load_index(q.columns()));
  };
  EXPECT_EQ(select("review=accepted"), (std::vector<EntityId>{ids[1]}));
  EXPECT_EQ(select("review=rejected"), (std::vector<EntityId>{ids[0]}));
  EXPECT_EQ(select("review=none").size(), 4u);
  EXPECT_EQ(
      select("review!=none and status=ok").size() + select("review!=none and status=failed").size(),
      2u);
  EXPECT_THROW(Query("review=maybe", test_catalog()), QueryError);
}

TEST(ReviewShards, H5pyReadsThemWithTheDocumentedLayout) {
  test::TempDir dir;
  const std::string store = dir / "store";
  const auto ids = write_store(store, 2);
  const std::string path = append_review_shard(
      store, {decision(ids[1], ReviewVerdict::kRejected, "pénétration \xe2\x9c\x8b", 1765800000)});
  const std::string script = dir / "read.py";
  std::ofstream(script)
      << "import h5py, sys\n"
         "f = h5py.File(sys.argv[1], 'r')\n"
         "assert f.attrs['freehoi_format'] == b'freehoi-review-shard'\n"
         "assert int(f.attrs['format_version']) == 2\n"
         "assert list(f['verdict'].attrs['values']) == [b'none', b'accepted', b'rejected']\n"
         "print(int(f['entity_id'][0]), int(f['verdict'][0]), "
         "int(f['time_unix_s'][0]), f['note'][0].decode())\n";
  std::string out;
  ASSERT_EQ(test::run_command(test::python() + " " + script + " " + path, &out), 0) << out;
  EXPECT_EQ(out, std::to_string(ids[1]) + " 2 1765800000 pénétration \xe2\x9c\x8b\n");
}

TEST(ReviewShards, CorruptAndForeignShardsAreErrorsNamingTheFile) {
  test::TempDir dir;
  const std::string store = dir / "store";
  const auto ids = write_store(store, 2);
  append_review_shard(store, {decision(ids[0], ReviewVerdict::kAccepted, "", 1)});
  const std::string bad = store + "/reviews/review-000001.h5";
  std::ofstream(bad) << "not hdf5";
  try {
    read_reviews(store);
    FAIL() << "read a corrupt review shard";
  } catch (const h5::StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("review-000001.h5"), std::string::npos) << e.what();
  }
  // A store shard is not a review shard.
  fs::remove(bad);
  fs::copy_file(StoreReader(store, test_catalog()).shard_paths().at(0), bad);
  try {
    read_reviews(store);
    FAIL() << "read a store shard as a review shard";
  } catch (const h5::StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("not a freehoi review shard"), std::string::npos)
        << e.what();
  }
  // The next append does not take the number of the file in the way.
  fs::remove(bad);
  EXPECT_EQ(fs::path(append_review_shard(store, {})).filename(), "review-000001.h5");
}

TEST(ReviewShards, AReadOnlyStoreIsAClearError) {
  test::TempDir dir;
  test::TmpfsMount mnt(dir / "mnt", 8);
  if (!mnt.ok()) GTEST_SKIP() << mnt.why();
  const std::string store = dir / "mnt/store";
  const auto ids = write_store(store, 2);
  append_review_shard(store, {decision(ids[0], ReviewVerdict::kAccepted, "kept", 1)});
  ASSERT_TRUE(mnt.read_only(true));
  try {
    append_review_shard(store, {decision(ids[1], ReviewVerdict::kRejected, "", 2)});
    FAIL() << "wrote into a read-only store";
  } catch (const h5::StoreError& e) {
    EXPECT_EQ(e.os_error(), EROFS) << e.what();
  }
  const auto r = read_reviews(store);  // what was written is still there
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r.at(ids[0]).note, "kept");
  ASSERT_TRUE(mnt.read_only(false));
}

}  // namespace
}  // namespace freehoi
