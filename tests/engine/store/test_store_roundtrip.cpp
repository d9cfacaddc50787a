#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unordered_map>

#include "engine/entity_json.hpp"
#include "engine/store/hdf5.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_source.hpp"
#include "engine/store/store_writer.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

using test::test_catalog;

std::vector<EntityRecord> make_entities(int n, std::uint64_t first_seed = 0) {
  std::vector<EntityRecord> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[i].set_id(entity_id_from_key("entity-" + std::to_string(first_seed + i)));
    test::fill_test_entity(out[i], first_seed + static_cast<std::uint64_t>(i));
  }
  return out;
}

nlohmann::json as_json(const EntityRecord& e) { return entity_to_json(e, test_catalog()); }

// How many HDF5 files this process has open under `dir` (HDF5's own count of open files).
int open_files_under(const std::filesystem::path& dir) {
  const ssize_t n = H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE);
  std::vector<hid_t> ids(static_cast<std::size_t>(std::max<ssize_t>(n, 0)));
  if (n > 0) H5Fget_obj_ids(H5F_OBJ_ALL, H5F_OBJ_FILE, ids.size(), ids.data());
  int under = 0;
  for (hid_t id : ids) {
    char name[4096];
    if (H5Fget_name(id, name, sizeof name) > 0 && std::string(name).rfind(dir.string(), 0) == 0)
      ++under;
  }
  return under;
}

class StoreRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(StoreRoundTrip, EveryComponentComesBackUnchanged) {
  test::TempDir dir;
  auto entities = make_entities(40);
  WriteOptions wo;
  wo.deflate_level = GetParam();
  wo.shard_entities = 7;  // several shards, the last one partial
  wo.chunk_bytes = 256;   // many chunks per dataset, with padded edge chunks
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate, wo);
    for (auto& e : entities) w.add(e);
    w.close();
    EXPECT_EQ(w.entities_written(), 40u);
    EXPECT_EQ(w.shards_written(), 6u);
  }
  StoreReader r(dir / "s", test_catalog());
  ASSERT_EQ(r.entities(), 40u);
  EXPECT_EQ(r.shards(), 6u);
  EntityRecord back;
  for (auto& e : entities) {
    EXPECT_TRUE(r.contains(e.id()));
    r.read(e.id(), back);
    EXPECT_EQ(as_json(back), as_json(e)) << "entity " << e.id();
  }
  EXPECT_FALSE(r.contains(12345));
  EXPECT_EQ(open_files_under(dir / "s"), 6);
  // With the datasets and files closed between reads (their caches let go), the same values,
  // in another order, each file and dataset opened again.
  for (std::size_t k = entities.size(); k-- > 0;) {
    r.close_datasets();
    EXPECT_EQ(open_files_under(dir / "s"), 0);
    r.read(entities[k].id(), back);
    EXPECT_EQ(open_files_under(dir / "s"), 1);
    EXPECT_EQ(as_json(back), as_json(entities[k])) << "entity " << entities[k].id();
  }
  // Only some components.
  const std::vector<std::string> only{"Pose", "Tier"};
  r.read(entities[3].id(), back, &only);
  EXPECT_NE(back.find<test::Pose>(), nullptr);
  EXPECT_EQ(back.find<test::Cloud>(), nullptr);
  EXPECT_THROW(r.read(12345, back), h5::StoreError);
}
INSTANTIATE_TEST_SUITE_P(Compression, StoreRoundTrip, ::testing::Values(0, 1, 6));

// A streaming pass over a store of several shards: every entity, in store order, unchanged,
// across the shard changes where the source lets go of the reader's datasets.
TEST(Store, SourceStreamsEveryEntityInStoreOrder) {
  test::TempDir dir;
  const int n = 549;
  auto entities = make_entities(n);
  WriteOptions wo;
  wo.shard_entities = 100;
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate, wo);
    for (auto& e : entities) w.add(e);
    w.close();
  }
  StoreReader r(dir / "s", test_catalog());
  const std::vector<EntityId> order = r.ids();
  std::unordered_map<EntityId, const EntityRecord*> written;
  for (const auto& e : entities) written[e.id()] = &e;
  EXPECT_EQ(r.shards(), 6u);
  EXPECT_EQ(r.shard_of(order.front()), 0);
  EXPECT_EQ(r.shard_of(order.back()), 5);
  EXPECT_EQ(r.shard_of(order[100]), 1);  // 100 entities a shard, in store order
  EXPECT_EQ(r.shard_of(12345), -1);
  StoreSource source(r);
  EXPECT_EQ(source.size_hint(), n);
  EntityRecord back;
  std::size_t k = 0;
  while (source.next(back)) {
    ASSERT_LT(k, order.size());
    EXPECT_EQ(back.id(), order[k]);
    EXPECT_EQ(as_json(back), as_json(*written.at(back.id()))) << "entity " << back.id();
    ++k;
  }
  EXPECT_EQ(k, static_cast<std::size_t>(n));
}

// A shard closes at the first entity that brings its column data to WriteOptions::shard_bytes.
// Each entity here carries 10,000 payload bytes plus under 1,000 of other fields, so with a
// 45,000-byte limit four entities (40,000-44,000 bytes) stay open and the fifth closes the
// shard: 23 entities make shards of 5, 5, 5, 5 and 3.
TEST(Store, AShardClosesAtItsByteLimit) {
  test::TempDir dir;
  auto entities = make_entities(23);
  for (auto& e : entities) e.find<test::Notes>()->bytes.assign(10000, 7);
  WriteOptions wo;
  wo.shard_bytes = 45000;
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate, wo);
    for (auto& e : entities) w.add(e);
    w.close();
    EXPECT_EQ(w.shards_written(), 5u);
  }
  StoreReader r(dir / "s", test_catalog());
  ASSERT_EQ(r.shards(), 5u);
  const std::vector<EntityId> order = r.ids();
  ASSERT_EQ(order.size(), 23u);
  for (std::size_t k = 0; k < order.size(); ++k)
    EXPECT_EQ(r.shard_of(order[k]), static_cast<int>(k / 5)) << "entity " << k << " in store order";
  // Stores of reconstructed clips default to 8 MiB shards; the same entities make one shard.
  {
    StoreWriter w(dir / "clips", test_catalog(), OpenMode::kCreate, clip_store_write_options());
    for (auto& e : entities) w.add(e);
    w.close();
    EXPECT_EQ(w.shards_written(), 1u);
  }
}

TEST(Store, IndexTableHoldsDeclaredColumns) {
  test::TempDir dir;
  auto entities = make_entities(30);
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate);
    for (auto& e : entities) w.add(e);
  }
  StoreReader r(dir / "s", test_catalog());
  const IndexTable t = r.load_index();
  ASSERT_EQ(t.size(), 30u);
  const auto* group = t.column("group");
  const auto* object = t.column("object_category");
  const auto* label = t.column("label");
  const auto* split = t.column("split");
  ASSERT_TRUE(group && object && label && split);
  for (std::size_t i = 0; i < 30; ++i) {
    const auto& e = entities[i];
    EXPECT_EQ(t.entity_id[i], e.id());
    EXPECT_EQ(group->text(i), e.find<test::Meta>()->group);
    EXPECT_EQ(object->text(i), e.find<test::Meta>()->object);
    EXPECT_EQ(label->values[i], e.find<test::Labels>()->label7);
    EXPECT_EQ(split->values[i], e.find<test::Tier>()->split);
    EXPECT_EQ(split->text(i), (std::vector<std::string>{"none", "train", "val",
                                                        "test"}[e.find<test::Tier>()->split]));
    EXPECT_EQ(t.status[i], e.find<Failure>() ? 1 : 0);
    EXPECT_EQ(t.presence[i],
              (1ull << test_catalog().size()) - 1 -
                  (e.find<Failure>() ? 0 : 1ull << test_catalog().index_of<Failure>()));
  }
  // Only what is asked for is loaded.
  const IndexTable some = r.load_index(kIndexStatus | index_column_bit(3));
  EXPECT_TRUE(some.presence.empty());
  EXPECT_EQ(some.status.size(), 30u);
  EXPECT_FALSE(some.columns[0].loaded);
  EXPECT_TRUE(some.columns[3].loaded);
}

TEST(Store, AppendAddsShardsAndRejectsDuplicates) {
  test::TempDir dir;
  auto first = make_entities(10), second = make_entities(5, 100);
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate);
    for (auto& e : first) w.add(e);
  }
  EXPECT_THROW(StoreWriter(dir / "s", test_catalog(), OpenMode::kCreate), h5::StoreError);
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kAppend);
    EXPECT_TRUE(w.contains(first[0].id()));
    EXPECT_EQ(w.finished_keys().count("key/3"), 1u);
    EXPECT_THROW(w.add(first[2]), std::invalid_argument);
    // A second writer on the same store is refused while the first holds it.
    try {
      StoreWriter(dir / "s", test_catalog(), OpenMode::kAppend);
      ADD_FAILURE() << "a second writer opened the store";
    } catch (const h5::StoreError& e) {
      EXPECT_NE(std::string(e.what()).find("being written by another process"), std::string::npos)
          << e.what();
    }
    for (auto& e : second) w.add(e);
  }
  StoreReader r(dir / "s", test_catalog());
  EXPECT_EQ(r.entities(), 15u);
  EXPECT_EQ(r.shards(), 2u);
  EntityRecord back;
  r.read(second[4].id(), back);
  EXPECT_EQ(as_json(back), as_json(second[4]));
}

TEST(Store, UnknownSchemaVersionIsRefused) {
  test::TempDir dir;
  auto entities = make_entities(3);
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate);
    for (auto& e : entities) w.add(e);
  }
  const std::string shard = dir / "s/shard-000000.h5";
  {
    h5::Handle f(H5Fopen(shard.c_str(), H5F_ACC_RDWR, H5P_DEFAULT));
    ASSERT_TRUE(f.valid());
    h5::Handle g(H5Gopen2(f, "components/Pose", H5P_DEFAULT));
    ASSERT_EQ(H5Adelete(g, "schema_version"), 0);
    h5::write_attr_i64(g, "schema_version", 99);
  }
  try {
    StoreReader r(dir / "s", test_catalog());
    FAIL() << "opened a store with schema version 99";
  } catch (const h5::StoreError& e) {
    EXPECT_NE(std::string(e.what()).find("Pose has schema version 99"), std::string::npos)
        << e.what();
  }
}

// h5py, with no freehoi code, reads every component of a store freehoi wrote and finds the
// values that were written (tests/python/check_store_h5py.py; docs/store-format.md's layout).
TEST(Store, H5pyReadsEveryComponent) {
  test::TempDir dir;
  auto entities = make_entities(25);
  WriteOptions wo;
  wo.shard_entities = 10;
  {
    StoreWriter w(dir / "s", test_catalog(), OpenMode::kCreate, wo);
    for (auto& e : entities) w.add(e);
  }
  nlohmann::json expected = nlohmann::json::array();
  for (auto& e : entities) expected.push_back({{"id", e.id()}, {"components", as_json(e)}});
  std::ofstream(dir / "expected.json") << expected.dump();
  std::string out;
  const int rc =
      test::run_python("check_store_h5py.py", (dir / "s") + " " + (dir / "expected.json"), &out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_NE(out.find("checked 25 entities"), std::string::npos) << out;
}

}  // namespace
}  // namespace freehoi
