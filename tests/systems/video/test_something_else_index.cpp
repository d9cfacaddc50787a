#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "systems/video/json_entries.hpp"
#include "systems/video/something_else_index.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

void write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Ids with escapes, categories full of brackets, braces, commas and quotes, odd spacing, a
// repeated id, and entries that are malformed in different ways.
const char* kTricky = R"({ "1": [{"name": "1/0001.jpg", "nr_instances": 2, "labels": [
      {"box2d": {"x1": 1, "y1": 2, "x2": 30, "y2": 40}, "category": "hand"},
      {"box2d": {"x1": 5.5, "y1": 6, "x2": 50, "y2": 60}, "category": "a [cup], {big} \"red\" \\ one"}]},
    {"name": "1/0003.jpg", "labels": []}],
  "quo\"te\u00e9" :[{"name":"x/0002.jpg","labels":[{"box2d":{"x1":0,"y1":0,"x2":9,"y2":9},"category":"]}"}]}],
  "dup": [], "notalist": {"name": "a"},
  "badframe": [{"name": 3, "labels": []}],
  "dup": [{"name": "dup/0001.jpg", "labels": []}],
  "last": [ ] }
)";

TEST(SomethingElseIndex, FindsEveryEntryAsPythonsJsonReadsIt) {
  test::TempDir dir;
  const std::string path = dir / "boxes.json";
  write(path, kTricky);
  const SomethingElseIndex index(path);
  std::string out;
  ASSERT_EQ(test::run_python("something_else_summary.py", path, &out), 0) << out;
  std::istringstream lines(out);
  std::string id_json, first;
  std::size_t n = 0;
  while (lines >> id_json >> first) {
    ++n;
    const std::string id = nlohmann::json::parse(id_json).get<std::string>();
    const auto boxes = index.find(id);
    ASSERT_TRUE(boxes) << id;
    if (first == "not-a-list") {
      EXPECT_EQ(boxes->error, "frames are not a list") << id;
      continue;
    }
    int n_boxes = 0;
    lines >> n_boxes;
    if (id == "badframe") {
      EXPECT_NE(boxes->error.find("'name' missing or not a string"), std::string::npos)
          << boxes->error;
      continue;
    }
    ASSERT_EQ(boxes->error, "") << id;
    EXPECT_EQ(boxes->frames.size(), std::stoul(first)) << id;
    std::size_t got = 0;
    for (const auto& f : boxes->frames) got += f.boxes.size();
    EXPECT_EQ(got, static_cast<std::size_t>(n_boxes)) << id;
  }
  EXPECT_EQ(n, index.size());
  EXPECT_EQ(n, 6u);  // "dup" twice is one entry
  const auto one = index.find("1");
  ASSERT_EQ(one->frames.size(), 2u);
  EXPECT_EQ(one->frames[1].index, 2);
  EXPECT_EQ(one->frames[0].boxes[1].category, "a [cup], {big} \"red\" \\ one");
  EXPECT_FLOAT_EQ(one->frames[0].boxes[1].x1, 5.5f);
  EXPECT_EQ(index.find("quo\"te\xc3\xa9")->frames[0].boxes[0].category, "]}");
  EXPECT_EQ(index.find("dup")->frames.size(), 1u);  // the later entry, as json.load keeps
  EXPECT_FALSE(index.find("absent"));
}

TEST(SomethingElseIndex, AMalformedEntryIsThatClipsErrorOnly) {
  test::TempDir dir;
  write(dir / "boxes.json", R"({"a": [1 2], "b": [{"name": "b/0001.jpg", "labels": []}]})");
  const SomethingElseIndex index(dir / "boxes.json");
  EXPECT_NE(index.find("a")->error.find("not JSON"), std::string::npos) << index.find("a")->error;
  EXPECT_EQ(index.find("b")->error, "");
  EXPECT_EQ(index.find("b")->frames.size(), 1u);
}

TEST(SomethingElseIndex, AStructurallyBrokenFileIsAnErrorNamingIt) {
  test::TempDir dir;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"[]", "expected a JSON object"},
      {R"({"a": [{"name": "a/0001.jpg"})", "truncated"},
      {R"({"a": [], })", "expected a member name after ','"},
      {R"({"a": "unterminated)", "unterminated string"},
      {R"({"a": []} x)", "text after the top level"},
      {R"({"a" [])", "expected ':'"},
      {R"({"a": ]})", "unbalanced ']'"},
      {"", "truncated"}};
  for (const auto& [text, why] : cases) {
    write(dir / "boxes.json", text);
    try {
      SomethingElseIndex index(dir / "boxes.json");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const std::runtime_error& e) {
      const std::string msg = e.what();
      EXPECT_NE(msg.find("Something-Else boxes " + (dir / "boxes.json")), std::string::npos) << msg;
      EXPECT_NE(msg.find(why), std::string::npos) << text << " -> " << msg;
    }
  }
  EXPECT_THROW(SomethingElseIndex(dir / "missing.json"), std::runtime_error);
}

// The same scan over a top-level list (SSv2 labels): each element's bytes, in order.
TEST(JsonEntries, ListElementsAreTheirExactBytes) {
  test::TempDir dir;
  const std::string text = R"( [ {"id": "1", "t": "a, [b] \"c\""} ,"x]"
  , 3 ,[[],{}]])";
  write(dir / "l.json", text);
  const auto entries = scan_json_entries(dir / "l.json", JsonTop::kList, "list");
  ASSERT_EQ(entries.size(), 4u);
  const std::vector<std::string> expect = {R"({"id": "1", "t": "a, [b] \"c\""})", R"("x]")", "3",
                                           "[[],{}]"};
  for (std::size_t i = 0; i < entries.size(); ++i) {
    EXPECT_EQ(read_json_entry(dir / "l.json", entries[i]), expect[i]) << i;
    EXPECT_EQ(entries[i].key, "");
  }
  write(dir / "e.json", " [ ] ");
  EXPECT_TRUE(scan_json_entries(dir / "e.json", JsonTop::kList, "list").empty());
  for (const auto& [bad, why] :
       std::vector<std::pair<std::string, std::string>>{{"[1,]", "expected a value after ','"},
                                                        {"{}", "expected a JSON list"},
                                                        {"[1, [2]", "truncated"},
                                                        {"[1}", "unbalanced '}'"}}) {
    write(dir / "b.json", bad);
    try {
      scan_json_entries(dir / "b.json", JsonTop::kList, "list");
      ADD_FAILURE() << "accepted: " << bad;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << bad << " -> " << e.what();
    }
  }
}

}  // namespace
}  // namespace freehoi
