#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "engine/registry.hpp"
#include "engine/store/store_reader.hpp"
#include "engine/store/store_writer.hpp"
#include "engine/test_catalog.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

using test::test_catalog;
using test::Tier;

struct Position {
  float x = 0;
};
struct Velocity {
  float v = 0;
};
struct Tag {};

TEST(Registry, AddRemoveAndFind) {
  Registry r;
  const EntityId a = r.create(), b = r.create();
  EXPECT_NE(a, b);
  r.emplace(a, Position{1});
  r.emplace(b, Position{2});
  r.emplace(b, Velocity{3});
  EXPECT_EQ(r.get<Position>(a).x, 1);
  EXPECT_TRUE(r.has<Velocity>(b));
  EXPECT_FALSE(r.has<Velocity>(a));
  r.remove<Position>(a);
  EXPECT_FALSE(r.has<Position>(a));
  EXPECT_EQ(r.get<Position>(b).x, 2);  // swap-and-pop kept b's value
  EXPECT_THROW(r.get<Velocity>(a), std::out_of_range);
  r.destroy(b);
  EXPECT_FALSE(r.valid(b));
  EXPECT_EQ(r.find<Position>(b), nullptr);
  EXPECT_THROW(r.emplace(b, Position{}), std::out_of_range);
}

TEST(Registry, ExplicitIdsAndSlotReuse) {
  Registry r;
  r.create(EntityId{1} << 62);
  r.create(42);
  EXPECT_THROW(r.create(42), std::invalid_argument);
  EXPECT_THROW(r.create(kNullEntity), std::invalid_argument);
  const EntityId next = r.create();
  EXPECT_NE(next, 42u);
  r.emplace(EntityId{42}, Position{5});
  r.destroy(42);
  r.create(7);  // reuses 42's slot; must not inherit its component
  EXPECT_FALSE(r.has<Position>(7));
  EXPECT_EQ(r.size(), 3u);
}

TEST(Registry, ViewIncludeExclude) {
  Registry r;
  std::set<EntityId> with_both, with_pos_no_tag;
  for (int i = 0; i < 1000; ++i) {
    const EntityId e = r.create();
    if (i % 2 == 0) r.emplace(e, Position{float(i)});
    if (i % 3 == 0) r.emplace(e, Velocity{float(-i)});
    if (i % 5 == 0) r.emplace(e, Tag{});
    if (i % 2 == 0 && i % 3 == 0) with_both.insert(e);
    if (i % 2 == 0 && i % 5 != 0) with_pos_no_tag.insert(e);
  }
  std::set<EntityId> seen;
  r.view<Position, Velocity>().each([&](EntityId e, Position& p, Velocity& v) {
    EXPECT_EQ(p.x, -v.v);
    seen.insert(e);
  });
  EXPECT_EQ(seen, with_both);
  seen.clear();
  r.view<Position>(exclude<Tag>).each([&](EntityId e, Position&) { seen.insert(e); });
  EXPECT_EQ(seen, with_pos_no_tag);
  // Removing during a sync point between iterations is fine; the view sees the new state.
  for (EntityId e : with_both) r.remove<Velocity>(e);
  int count = 0;
  r.view<Position, Velocity>().each([&](EntityId, Position&, Velocity&) { ++count; });
  EXPECT_EQ(count, 0);
  // A view over a component type nobody ever added is empty, not an error.
  struct Unused {};
  EXPECT_TRUE(r.view<Unused>().slots().empty());
}

TEST(Registry, IdsSurviveSaveAndLoad) {
  test::TempDir dir;
  Registry r;
  std::vector<EntityId> ids;
  for (int i = 0; i < 50; ++i) {
    const EntityId id = entity_id_from_key("clip-" + std::to_string(i));
    r.create(id);
    r.emplace(id, SourceFile{"clip-" + std::to_string(i), "", ""});
    r.emplace(id, Tier{static_cast<std::uint8_t>(i % 4)});
    ids.push_back(id);
  }
  {
    StoreWriter w(dir / "store", test_catalog(), OpenMode::kCreate);
    for (Slot s : r.slots()) w.add(RegistryAccess(r, s));
    w.close();
  }
  StoreReader reader(dir / "store", test_catalog());
  EXPECT_EQ(reader.ids(), ids);
  Registry loaded;
  EntityRecord rec;
  for (EntityId id : reader.ids()) {
    reader.read(id, rec);
    loaded.create(id);
    loaded.emplace(id, *rec.find<Tier>());
    loaded.emplace(id, *rec.find<SourceFile>());
  }
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(loaded.get<SourceFile>(ids[i]).key, "clip-" + std::to_string(i));
    EXPECT_EQ(loaded.get<Tier>(ids[i]).split, i % 4);
  }
}

// A streaming run's results moved into a registry keep every component, by id.
TEST(Registry, AdoptMovesARecordsComponents) {
  Registry r;
  EntityRecord rec(77);
  rec.emplace(Position{4});
  rec.emplace(Tier{2});
  r.adopt(rec);
  EXPECT_EQ(rec.find<Position>(), nullptr);  // moved out
  EXPECT_EQ(r.get<Position>(77).x, 4);
  EXPECT_EQ(r.get<Tier>(77).split, 2);
  EntityRecord again(77);
  EXPECT_THROW(r.adopt(again), std::invalid_argument);
}

}  // namespace
}  // namespace freehoi
