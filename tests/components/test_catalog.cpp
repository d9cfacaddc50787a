// The product's catalog through the store: every component comes back unchanged, h5py reads
// them with no freehoi code, and the index columns the catalog declares hold what the
// components say.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "components/catalog.hpp"
#include "components/reconstruction_quality.hpp"
#include "engine/component_json.hpp"
#include "engine/entity_json.hpp"
#include "engine/query.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "product_util.hpp"

namespace freehoi {
namespace {

std::vector<EntityRecord> make_entities(int n) {
  std::vector<EntityRecord> out(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    out[i].set_id(entity_id_from_key("entity-" + std::to_string(i)));
    test::fill_every_component(out[i], static_cast<std::uint64_t>(i));
  }
  return out;
}

TEST(Catalog, EveryComponentRoundTripsAndH5pyReadsIt) {
  test::TempDir dir;
  auto entities = make_entities(25);
  WriteOptions wo;
  wo.shard_entities = 10;
  {
    StoreWriter w(dir / "s", component_catalog(), OpenMode::kCreate, wo);
    for (auto& e : entities) w.add(e);
  }
  StoreReader r(dir / "s", component_catalog());
  EntityRecord back;
  nlohmann::json expected = nlohmann::json::array();
  for (auto& e : entities) {
    r.read(e.id(), back);
    EXPECT_EQ(entity_to_json(back, component_catalog()), entity_to_json(e, component_catalog()));
    expected.push_back({{"id", e.id()}, {"components", entity_to_json(e, component_catalog())}});
  }
  std::ofstream(dir / "expected.json") << expected.dump();
  std::string out;
  EXPECT_EQ(
      test::run_python("check_store_h5py.py", (dir / "s") + " " + (dir / "expected.json"), &out), 0)
      << out;
}

// ReconstructionQuality 2 added object_colour_correlation. A store of version 1 (the field's
// dataset absent, as h5py leaves it after downgrade_component.py) still reads: that field
// unmeasured (NaN), every other field as written; a newer version than this freehoi knows is
// refused.
TEST(Catalog, AnOlderReconstructionQualityReadsWithTheFieldItLacksUnmeasured) {
  test::TempDir dir;
  auto entities = make_entities(3);
  {
    StoreWriter w(dir / "s", component_catalog(), OpenMode::kCreate);
    for (auto& e : entities) w.add(e);
  }
  std::string out;
  ASSERT_EQ(
      test::run_python("downgrade_component.py",
                       (dir / "s") + " ReconstructionQuality 1 object_colour_correlation", &out),
      0)
      << out;
  {
    StoreReader r(dir / "s", component_catalog());
    EntityRecord back;
    for (auto& e : entities) {
      r.read(e.id(), back);
      const auto* q = back.find<ReconstructionQuality>();
      ASSERT_NE(q, nullptr);
      EXPECT_TRUE(std::isnan(q->object_colour_correlation));
      ReconstructionQuality expected = *e.find<ReconstructionQuality>();
      expected.object_colour_correlation = q->object_colour_correlation;
      ReconstructionQuality got = *q;
      EXPECT_EQ(component_to_json(got).dump(), component_to_json(expected).dump());
    }
  }
  ASSERT_EQ(test::run_python("downgrade_component.py",
                             (dir / "s") + " ReconstructionQuality " +
                                 std::to_string(ReconstructionQuality::kVersion + 1),
                             &out),
            0)
      << out;
  EXPECT_THROW(StoreReader(dir / "s", component_catalog()), std::runtime_error);
}

TEST(Catalog, IndexColumnsFollowTheComponents) {
  test::TempDir dir;
  auto entities = make_entities(30);
  {
    StoreWriter w(dir / "s", component_catalog(), OpenMode::kCreate);
    for (auto& e : entities) w.add(e);
  }
  StoreReader r(dir / "s", component_catalog());
  const IndexTable t = r.load_index();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const auto& e = entities[i];
    EXPECT_EQ(t.column("group")->text(i), e.find<ClipMeta>()->action_group);
    EXPECT_EQ(t.column("object")->text(i), e.find<ClipMeta>()->object_noun);
    EXPECT_EQ(t.column("label")->values[i], e.find<PartContacts>()->label7);
    EXPECT_EQ(t.column("split")->values[i], e.find<Split>()->split);
  }
  // The README's queries parse against the product's keys.
  for (const char* q : {"group=push and label:0", "object=\"water bottle\" or not has:Captions",
                        "split=train", "status=failed", "has:ObjectPoints", "label=0b0000011"})
    EXPECT_NO_THROW(Query(q, component_catalog())) << q;
  // Without a ClipMeta noun the category is the source's.
  EntityRecord e(1);
  e.emplace(SourceFile{"k", "", "bunny"});
  EXPECT_EQ(component_catalog().index_columns()[1].name_of(e), "bunny");
}

}  // namespace
}  // namespace freehoi
