#include <gtest/gtest.h>

#include <functional>
#include <random>

#include "engine/query.hpp"
#include "engine/test_catalog.hpp"

namespace freehoi {
namespace {

using test::test_catalog;

// A random index shaped like the test catalog's: columns group, object, label (7 bits), split.
IndexTable random_index(std::size_t n) {
  const ComponentCatalog& cat = test_catalog();
  IndexTable t;
  for (std::size_t c = 0; c < cat.size(); ++c) t.component_names.push_back(cat.at(c).name);
  t.columns.resize(cat.index_columns().size());
  for (std::size_t i = 0; i < t.columns.size(); ++i) {
    t.columns[i].def = &cat.index_columns()[i];
    t.columns[i].loaded = true;
  }
  auto& group = t.columns[0];
  auto& object = t.columns[1];
  auto& label = t.columns[2];
  auto& split = t.columns[3];
  group.names = {"push", "grasp", "poke"};
  object.names = {"bunny", "water bottle"};
  split.names = cat.index_columns()[3].values;
  std::mt19937 rng(3);
  for (std::size_t i = 0; i < n; ++i) {
    t.entity_id.push_back(i * 11);
    t.presence.push_back(rng() & 0x1ff);
    group.codes.push_back(static_cast<std::int32_t>(rng() % 4) - 1);
    object.codes.push_back(static_cast<std::int32_t>(rng() % 3) - 1);
    label.values.push_back(static_cast<std::uint8_t>(rng() % 128));
    split.values.push_back(static_cast<std::uint8_t>(rng() % 4));
    t.status.push_back(static_cast<std::uint8_t>(rng() % 2));
  }
  return t;
}

TEST(Query, MatchesBruteForce) {
  const IndexTable t = random_index(5000);
  const auto& group = t.columns[0].codes;
  const auto& object = t.columns[1].codes;
  const auto& label7 = t.columns[2].values;
  const auto& split = t.columns[3].values;
  const int failure_bit = test_catalog().index_of<Failure>();
  const int cloud_bit = test_catalog().index_of<test::Cloud>();
  struct Case {
    std::string expr;
    std::function<bool(std::size_t)> want;
  };
  const std::vector<Case> cases = {
      {"group=push and label:0", [&](std::size_t i) { return group[i] == 0 && (label7[i] & 1); }},
      {"object=\"water bottle\" or not has:Failure",
       [&](std::size_t i) { return object[i] == 1 || !(t.presence[i] >> failure_bit & 1); }},
      {"split=train and (status=failed or label=0b0000011)",
       [&](std::size_t i) { return split[i] == 1 && (t.status[i] == 1 || label7[i] == 3); }},
      {"group != grasp and has:Cloud and label:6",
       [&](std::size_t i) {
         return group[i] != 1 && (t.presence[i] >> cloud_bit & 1) && (label7[i] & 64);
       }},
      {"not not status==ok", [&](std::size_t i) { return t.status[i] == 0; }},
      {"group=nonexistent", [&](std::size_t) { return false; }},
      {"label=5 or split=none", [&](std::size_t i) { return label7[i] == 5 || split[i] == 0; }},
      {"action_group=poke", [&](std::size_t i) { return group[i] == 2; }},  // the column's name
  };
  for (const Case& c : cases) {
    const Query q(c.expr, test_catalog());
    const auto mask = q.evaluate(t);
    std::size_t matches = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
      ASSERT_EQ(mask[i] != 0, c.want(i)) << c.expr << " row " << i;
      matches += mask[i];
    }
    EXPECT_EQ(q.select(t).size(), matches);
  }
  EXPECT_EQ(Query("group=push", test_catalog()).columns(), index_column_bit(0));
  EXPECT_EQ(Query("status=ok or has:Cloud", test_catalog()).columns(),
            kIndexStatus | kIndexPresence);
}

TEST(Query, ErrorsSayWhere) {
  for (const char* bad : {"", "group", "group=", "colour=red", "label:9", "split=holdout",
                          "(group=push", "group=push and", "label=300", "status=fine", "a $ b",
                          "object=\"unterminated", "has:NoSuchThing", "group:1", "label:7"}) {
    EXPECT_THROW(Query q(bad, test_catalog()), QueryError) << bad;
  }
  try {
    Query q("group=push or colour=red", test_catalog());
    ADD_FAILURE() << "parsed an unknown key";
  } catch (const QueryError& e) {
    EXPECT_NE(std::string(e.what()).find("position 14"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("keys: status, review, group, object, label, split"),
              std::string::npos)
        << e.what();
  }
}

// A hostile expression is a QueryError, not a stack overflow (14,000 "(" or 20,000 "not"
// crashed the recursive parser); a long flat chain is valid and costs no depth.
TEST(Query, DeepNestingIsAnErrorAndLongChainsParse) {
  const std::string deep_parens(14000, '(');
  std::string deep_nots;
  for (int i = 0; i < 20000; ++i) deep_nots += "not ";
  deep_nots += "status=ok";
  for (const std::string& bad : {deep_parens, deep_nots}) {
    try {
      Query q(bad, test_catalog());
      ADD_FAILURE() << "parsed " << bad.size() << " bytes of nesting";
    } catch (const QueryError& e) {
      EXPECT_NE(std::string(e.what()).find("more than 100 nested"), std::string::npos) << e.what();
    }
  }
  const IndexTable t = random_index(300);
  const auto& label7 = t.columns[2].values;
  // The limit itself: 100 levels parse and evaluate, 101 do not.
  auto nested = [](int levels) {
    std::string e;
    for (int i = 0; i < levels; ++i) e += i % 2 ? "(" : "not (";
    e += "label:0";
    for (int i = 0; i < levels; ++i) e += ")";
    return e;
  };
  EXPECT_THROW(Query(nested(67), test_catalog()), QueryError);  // 34 "not" + 67 "(" = 101
  const Query at_limit(nested(66), test_catalog());             // 33 "not" + 66 "(" = 99
  const auto m = at_limit.evaluate(t);
  for (std::size_t i = 0; i < t.size(); ++i) ASSERT_EQ(m[i] != 0, !(label7[i] & 1)) << i;
  std::string hundred;
  for (int i = 0; i < 100; ++i) hundred += "(";
  EXPECT_NO_THROW(Query(hundred + "status=ok" + std::string(100, ')'), test_catalog()));
  EXPECT_THROW(Query("(" + hundred + "status=ok" + std::string(101, ')'), test_catalog()),
               QueryError);
  // 30,000 terms joined by `or`, then by `and`: one level each, against the brute force.
  std::string any, all;
  for (int i = 0; i < 30000; ++i) {
    const std::string term = "label=" + std::to_string(i % 128);
    any += (i ? " or " : "") + term;
    all += (i ? " and " : "") + std::string(i % 2 ? "label!=3" : "label!=5");
  }
  const auto any_mask = Query(any, test_catalog()).evaluate(t);
  const auto all_mask = Query(all, test_catalog()).evaluate(t);
  for (std::size_t i = 0; i < t.size(); ++i) {
    ASSERT_EQ(any_mask[i], 1) << i;
    ASSERT_EQ(all_mask[i] != 0, label7[i] != 3 && label7[i] != 5) << i;
  }
}

// Non-ASCII words are words: a name with an accent needs no quotes, and an error that quotes
// a character quotes it whole.
TEST(Query, Utf8WordsAndMessages) {
  IndexTable t = random_index(50);
  t.columns[1].names = {"bunny", "café cup"};
  const auto m = Query("object=\"café cup\" or group=pokè", test_catalog()).evaluate(t);
  for (std::size_t i = 0; i < t.size(); ++i) ASSERT_EQ(m[i] != 0, t.columns[1].codes[i] == 1);
  try {
    Query q("group=push § 1", test_catalog());
    ADD_FAILURE() << "parsed a stray word";
  } catch (const QueryError& e) {
    EXPECT_NE(std::string(e.what()).find("unexpected '§'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace freehoi
