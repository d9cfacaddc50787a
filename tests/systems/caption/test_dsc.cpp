// DSC validation as the appendix's protocol requires, the rule-based default, the captions
// system with an answer folder, and the prompt.
#include <gtest/gtest.h>

#include <fstream>

#include "components/captions.hpp"
#include "engine/entity_record.hpp"
#include "systems/caption/captions_system.hpp"
#include "systems/caption/dsc.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

// The appendix's own example answer.
const char* kPaperExample = R"({
    "obj_category": "cylindrical",
    "general": "grip [obj_category]",
    "physical": "Apply [hand_contact] to establish stable three-point contact with [obj_contact] of [obj_category] while other fingers form loose sphere.",
    "hand_contact": ["thumb pad", "pinky nail", "palm"],
    "obj_contact": "body"
})";

std::string with(const std::string& key, const nlohmann::json& value) {
  nlohmann::json j = nlohmann::json::parse(kPaperExample);
  if (value.is_null())
    j.erase(key);
  else
    j[key] = value;
  return j.dump();
}

TEST(Dsc, ThePapersExampleIsValid) {
  Captions c;
  const DscCheck r = validate_dsc(kPaperExample, &c);
  ASSERT_TRUE(r.ok) << r.key << ": " << r.reason;
  EXPECT_EQ(c.dsc_obj_category, "cylindrical");
  EXPECT_EQ(c.dsc_general, "grip [obj_category]");
  EXPECT_EQ(c.dsc_hand_contact, (std::vector<std::string>{"thumb pad", "pinky nail", "palm"}));
  EXPECT_EQ(c.dsc_obj_contact, "body");
  EXPECT_EQ(c.dsc_source, kDscFromVlm);
}

TEST(Dsc, RefusedAnswersSayWhy) {
  struct Case {
    std::string answer, key, reason_has;
  };
  const std::vector<Case> cases = {
      {with("physical", nullptr), "physical", "missing key 'physical'"},
      {with("obj_contact", nullptr), "obj_contact", "missing key"},
      {with("extra", "x"), "extra", "unexpected key"},
      {with("physical", "Apply [hand_contact] to [obj_contact] of [object]."), "physical",
       "placeholder [obj_category]"},
      {with("general", "grip [thing]"), "general", "unknown placeholder '[thing]'"},
      {with("hand_contact", {"thumb pad", "thumb tip"}), "hand_contact",
       "unknown hand part 'thumb tip'"},
      {with("hand_contact", {"palm", "palm"}), "hand_contact", "twice"},
      {with("hand_contact", nlohmann::json::array()), "hand_contact", "non-empty"},
      {with("obj_category", 3), "obj_category", "not a string"},
      {with("physical", "Press the palm on [obj_contact] of [obj_category] with [hand_contact]."),
       "physical", "names the hand part 'palm'"},
      {"Sure! Here is the JSON: " + std::string(kPaperExample), "", "not raw JSON"},
      {"[1, 2]", "", "not a JSON object"},
  };
  for (const auto& c : cases) {
    Captions out;
    const DscCheck r = validate_dsc(c.answer, &out);
    EXPECT_FALSE(r.ok) << c.answer;
    EXPECT_EQ(r.key, c.key) << c.answer;
    EXPECT_NE(r.reason.find(c.reason_has), std::string::npos) << r.reason;
    EXPECT_TRUE(out.dsc_physical.empty()) << "a refused answer leaves the captions alone";
  }
  // "palmar" is not the part "palm": whole words only.
  EXPECT_TRUE(validate_dsc(
                  with("physical",
                       "Brace the palmar side: [hand_contact] on [obj_contact] of [obj_category]."),
                  nullptr)
                  .ok);
}

// Found by tests/fuzz/fuzz_dsc: a number too large for a double used to escape validate_dsc as
// an exception instead of a rejection.
TEST(Dsc, AnOverflowingNumberIsARejectionNotAnException) {
  Captions c;
  const DscCheck check = validate_dsc(R"({"obj_category": 1e999999})", &c);
  EXPECT_FALSE(check.ok);
  EXPECT_NE(check.reason.find("not usable JSON"), std::string::npos) << check.reason;
}

TEST(Dsc, TheRuleBasedDefaultFollowsThePartContactsAndPassesValidation) {
  ClipMeta meta;
  meta.action_group = "Pushing";
  meta.object_noun = "mug";
  meta.template_label = "Pushing [something] from left to right";
  PartContacts pc;
  pc.parts[0] = pc.parts[1] = pc.parts[2] = pc.parts[15] = 1;  // thumb, index, middle pads, palm
  Captions c;
  rule_dsc(pc, meta, c);
  EXPECT_EQ(c.dsc_hand_contact,
            (std::vector<std::string>{"thumb pad", "index pad", "middle pad", "palm"}));
  EXPECT_EQ(c.dsc_obj_category, "mug");
  EXPECT_EQ(c.dsc_general, "pushing [obj_category]");
  EXPECT_NE(c.dsc_physical.find("multi-finger"), std::string::npos) << c.dsc_physical;
  EXPECT_EQ(c.dsc_source, kDscRuleBased);
  // As JSON with the five keys it is a valid answer.
  const nlohmann::json j{{"obj_category", c.dsc_obj_category},
                         {"general", c.dsc_general},
                         {"physical", c.dsc_physical},
                         {"hand_contact", c.dsc_hand_contact},
                         {"obj_contact", c.dsc_obj_contact}};
  const DscCheck r = validate_dsc(j.dump(), nullptr);
  EXPECT_TRUE(r.ok) << r.key << ": " << r.reason;
  // A single dorsal contact reads differently.
  PartContacts back;
  back.parts[16] = 1;
  rule_dsc(back, meta, c);
  EXPECT_EQ(c.dsc_hand_contact, std::vector<std::string>{"back of palm"});
  EXPECT_NE(c.dsc_physical.find("dorsal"), std::string::npos) << c.dsc_physical;
  // The SSC: the label, else the template with the noun.
  EXPECT_EQ(ssc_of(meta), "Pushing mug from left to right");
  meta.label = "Pushing a red mug from left to right";
  EXPECT_EQ(ssc_of(meta), meta.label);
}

TEST(Dsc, ThePromptCarriesTheSamplesContactsAndIntention) {
  ClipMeta meta;
  meta.label = "Lifting a cup";
  PartContacts pc;
  pc.parts[5] = pc.parts[16] = 1;
  const std::string p = dsc_prompt(pc, meta);
  EXPECT_NE(p.find("[Structured Output Protocol]"), std::string::npos);
  EXPECT_NE(p.find("Valid hand_contact options (17 total)"), std::string::npos);
  EXPECT_NE(
      p.find(
          R"("hand_contact": ["thumb nail","back of palm"], "general_intention": "Lifting a cup".)"),
      std::string::npos)
      << p;
}

TEST(CaptionsSystem, KeepsValidAnswersAndFallsBackWithTheReason) {
  test::TempDir dir;
  std::ofstream(dir / "good.json") << kPaperExample;
  std::ofstream(dir / "bad.json") << with("hand_contact", {"wrist"});
  const System s = make_captions_system(dir.path());
  auto run = [&](const std::string& video) {
    EntityRecord e(1);
    ClipMeta meta;
    meta.video_id = video;
    meta.label = "Poking a box";
    meta.object_noun = "box";
    meta.action_group = "Poking";
    e.emplace(meta);
    PartContacts pc;
    pc.parts[1] = 1;
    e.emplace(pc);
    s.run(e);
    return *e.find<Captions>();
  };
  const Captions good = run("good"), bad = run("bad"), none = run("none");
  EXPECT_EQ(good.dsc_source, kDscFromVlm);
  EXPECT_EQ(good.dsc_obj_category, "cylindrical");
  EXPECT_EQ(good.ssc, "Poking a box");
  EXPECT_EQ(bad.dsc_source, kDscRuleBased);
  EXPECT_NE(bad.dsc_rejection.find("unknown hand part 'wrist'"), std::string::npos)
      << bad.dsc_rejection;
  EXPECT_EQ(bad.dsc_hand_contact, std::vector<std::string>{"index pad"});
  EXPECT_NE(bad.dsc_physical.find("single fingertip"), std::string::npos);
  EXPECT_EQ(none.dsc_source, kDscRuleBased);
  EXPECT_TRUE(none.dsc_rejection.empty());
}

}  // namespace
}  // namespace freehoi
