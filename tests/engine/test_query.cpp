#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "components/catalog.hpp"
#include "engine/query.hpp"

namespace freehoi {
namespace {

IndexTable random_index(std::size_t n) {
  IndexTable t;
  for (auto* c : component_catalog().all()) t.component_names.push_back(c->schema.name);
  t.action_group_names = {"push", "grasp", "poke"};
  t.object_category_names = {"bunny", "water bottle"};
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < n; ++i) {
    t.entity_id.push_back(i * 11);
    t.presence.push_back(rng() & 0x3ffff);
    t.action_group.push_back(static_cast<std::int32_t>(rng() % 4) - 1);
    t.object_category.push_back(static_cast<std::int32_t>(rng() % 3) - 1);
    t.label7.push_back(static_cast<std::uint8_t>(rng() % 128));
    t.split.push_back(static_cast<std::uint8_t>(rng() % 4));
    t.status.push_back(static_cast<std::uint8_t>(rng() % 2));
  }
  return t;
}

TEST(Query, MatchesBruteForce) {
  const IndexTable t = random_index(5000);
  const int failure_bit = component_catalog().index_of<Failure>();
  const int points_bit = component_catalog().index_of<ObjectPoints>();
  struct Case {
    std::string expr;
    std::function<bool(std::size_t)> want;
  };
  const std::vector<Case> cases = {
      {"group=push and label:0", [&](std::size_t i) { return t.action_group[i] == 0 && (t.label7[i] & 1); }},
      {"object=\"water bottle\" or not has:Failure",
       [&](std::size_t i) { return t.object_category[i] == 1 || !(t.presence[i] >> failure_bit & 1); }},
      {"split=train and (status=failed or label=0b0000011)",
       [&](std::size_t i) { return t.split[i] == 1 && (t.status[i] == 1 || t.label7[i] == 3); }},
      {"group != grasp and has:ObjectPoints and label:6",
       [&](std::size_t i) { return t.action_group[i] != 1 && (t.presence[i] >> points_bit & 1) && (t.label7[i] & 64); }},
      {"not not status==ok", [&](std::size_t i) { return t.status[i] == 0; }},
      {"group=nonexistent", [&](std::size_t) { return false; }},
      {"label=5 or split=none", [&](std::size_t i) { return t.label7[i] == 5 || t.split[i] == 0; }},
  };
  for (const Case& c : cases) {
    const Query q(c.expr);
    const auto mask = q.evaluate(t);
    std::size_t matches = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      ASSERT_EQ(mask[i] != 0, c.want(i)) << c.expr << " row " << i;
      matches += mask[i];
    }
    EXPECT_EQ(q.select(t).size(), matches);
  }
  EXPECT_EQ(Query("group=push").columns(), static_cast<std::uint32_t>(kColActionGroup));
}

TEST(Query, ErrorsSayWhere) {
  for (const char* bad : {"", "group", "group=", "colour=red", "label:9", "split=holdout",
                          "(group=push", "group=push and", "label=300", "status=fine", "a $ b",
                          "object=\"unterminated"}) {
    EXPECT_THROW(Query q(bad), QueryError) << bad;
  }
  try {
    Query q("group=push or colour=red");
  } catch (const QueryError& e) {
    EXPECT_NE(std::string(e.what()).find("position 14"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Query("has:NoSuchThing").evaluate(random_index(3)), QueryError);
}

}  // namespace
}  // namespace freehoi
