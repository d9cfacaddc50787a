// Settings structs as JSON (engine/settings.hpp): every field written and read back, strict
// errors naming the key's path, enums by name, floats as their shortest decimal.
#include <gtest/gtest.h>

#include "engine/run_settings.hpp"
#include "engine/settings.hpp"

namespace freehoi {
namespace {

enum class Shade { kLight, kDark };
const std::vector<std::string>& setting_names(Shade) {
  static const std::vector<std::string> names = {"light", "dark"};
  return names;
}

struct Inner {
  double weight = 0.5;
  float step = 0.1f;
  std::uint64_t seed = 7;
  Shade shade = Shade::kDark;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("weight", s.weight, "1/m^2");
    v("step", s.step, "rad");
    v("seed", s.seed, "");
    v("shade", s.shade, "light or dark");
  }
};

struct Outer {
  int iterations = 80;
  bool enabled = true;
  std::string name = "x";
  std::vector<std::string> files = {"a", "b"};
  std::array<double, 3> xyz = {1, 2, 3};
  unsigned count = 4;
  Inner inner;
  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("iterations", s.iterations, "Adam steps");
    v("enabled", s.enabled, "");
    v("name", s.name, "");
    v("files", s.files, "");
    v("xyz", s.xyz, "m");
    v("count", s.count, "");
    v("inner", s.inner, "");
  }
};

TEST(Settings, EveryFieldRoundTrips) {
  Outer a;
  a.iterations = 3;
  a.enabled = false;
  a.name = "café";
  a.files = {"one"};
  a.xyz = {-1, 0.25, 1e-9};
  a.count = 0;
  a.inner = {2.5, 0.3f, 18446744073709551615ull, Shade::kLight};
  const nlohmann::json j = settings_to_json(a);
  EXPECT_EQ(j["inner"]["shade"], "light");
  EXPECT_EQ(j["inner"]["step"].dump(), "0.3");  // the float's shortest decimal
  EXPECT_EQ(j["inner"]["seed"].get<std::uint64_t>(), 18446744073709551615ull);
  Outer b;
  settings_from_json(b, nlohmann::json::parse(j.dump()));
  EXPECT_EQ(settings_to_json(b), j);
  EXPECT_EQ(b.inner.step, 0.3f);
  EXPECT_EQ(b.name, "café");
  EXPECT_EQ(b.xyz[2], 1e-9);
}

TEST(Settings, AFileHoldsOnlyWhatItChanges) {
  Outer o;
  settings_from_json(o, nlohmann::json::parse(R"({"inner": {"weight": 9}, "count": 2})"));
  EXPECT_EQ(o.inner.weight, 9);
  EXPECT_EQ(o.count, 2u);
  EXPECT_EQ(o.iterations, 80);  // untouched: the default
  EXPECT_EQ(o.inner.seed, 7u);
}

TEST(Settings, BadKeysAndValuesNameTheirPath) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"inner": {"wieght": 1}})",
       "unknown setting inner.wieght (known here: seed, shade, "
       "step, weight)"},
      {R"({"iterations": "80"})", "setting iterations: needs an integer"},
      {R"({"iterations": 1.5})", "setting iterations: needs an integer"},
      {R"({"iterations": 3000000000})", "setting iterations: is out of range"},
      {R"({"count": -1})", "setting count: needs a number >= 0"},
      {R"({"enabled": 1})", "setting enabled: needs true or false"},
      {R"({"inner": {"shade": "grey"}})", "setting inner.shade: needs one of light, dark"},
      {R"({"xyz": [1, 2]})", "setting xyz: needs an array of 3"},
      {R"({"files": ["a", 3]})", "setting files[1]: needs a string"},
      {R"({"inner": 5})", "setting inner: needs an object"},
  };
  for (const auto& [text, want] : cases) {
    Outer o;
    try {
      settings_from_json(o, nlohmann::json::parse(text), "");
      ADD_FAILURE() << text << " was accepted";
    } catch (const SettingsError& e) {
      EXPECT_NE(std::string(e.what()).find(want), std::string::npos) << e.what();
    }
  }
  Outer o;
  try {
    settings_from_json(o, nlohmann::json::parse(R"({"inner": {"x": 1}})"), "reconstruct");
    ADD_FAILURE();
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find("reconstruct.inner.x"), std::string::npos) << e.what();
  }
}

TEST(Settings, DescribeListsEveryLeafWithItsUnit) {
  const auto d = describe_settings(Outer{});
  std::vector<std::string> paths;
  for (const auto& x : d) paths.push_back(x.path);
  EXPECT_EQ(paths,
            (std::vector<std::string>{"iterations", "enabled", "name", "files", "xyz", "count",
                                      "inner.weight", "inner.step", "inner.seed", "inner.shade"}));
  EXPECT_EQ(d[0].about, "Adam steps");
  EXPECT_EQ(d[0].value, 80);
  EXPECT_EQ(d[6].about, "1/m^2");
}

// RunSettings, the one every command embeds: its JSON has every key, and a default struct
// read from its own JSON is unchanged.
TEST(Settings, RunSettingsRoundTrip) {
  RunSettings r;
  r.threads = 2;
  r.part = {1, 4};
  r.write.shard_bytes = 8u << 20;
  const nlohmann::json j = settings_to_json(r);
  EXPECT_EQ(j["part"]["count"], 4);
  EXPECT_EQ(j["write"]["shard_bytes"], 8u << 20);
  RunSettings back;
  settings_from_json(back, j);
  EXPECT_EQ(settings_to_json(back), j);
  EXPECT_FALSE(j.contains("command"));  // what invoked a run is not a setting
}

}  // namespace
}  // namespace freehoi
