#include "systems/caption/dsc.hpp"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>

#include "systems/hand/hand_parts.hpp"

namespace freehoi {
namespace {

constexpr const char* kKeys[] = {"obj_category", "general", "physical", "hand_contact",
                                 "obj_contact"};
constexpr const char* kPlaceholders[] = {"[hand_contact]", "[obj_contact]", "[obj_category]"};

std::vector<std::string> parts_in_contact(const PartContacts& c) {
  std::vector<std::string> names;
  for (int p = 0; p < kHandParts; ++p)
    if (c.parts[static_cast<std::size_t>(p)])
      names.emplace_back(kHandPartNames[static_cast<std::size_t>(p)]);
  return names;
}

DscCheck fail(std::string key, std::string reason) {
  return {false, std::move(key), std::move(reason)};
}

// `word` in `text` as a whole phrase: no letter right before or after it.
bool names_word(const std::string& text, const std::string& word) {
  for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) {
    const bool start = at == 0 || !std::isalpha(static_cast<unsigned char>(text[at - 1]));
    const std::size_t end = at + word.size();
    const bool stop = end == text.size() || !std::isalpha(static_cast<unsigned char>(text[end]));
    if (start && stop) return true;
  }
  return false;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  return s;
}

}  // namespace

std::string ssc_of(const ClipMeta& meta) {
  if (!meta.label.empty()) return meta.label;
  std::string t = meta.template_label;
  const std::string slot = "[something]";
  std::string low = lower(t);
  const std::size_t at = low.find(slot);
  if (at != std::string::npos && !meta.object_noun.empty())
    t.replace(at, slot.size(), meta.object_noun);
  return t;
}

std::string dsc_prompt(const PartContacts& contacts, const ClipMeta& meta) {
  // The appendix's text, verbatim apart from the filled input line.
  static const char* kProtocol = R"([Structured Output Protocol]
As a hand-object interaction analyzer, generate JSON strictly like this:
{
    "obj_category": "cylindrical",
    "general": "grip [obj_category]",
    "physical": "Apply [hand_contact] to establish stable three-point contact with [obj_contact] of [obj_category] while other fingers form loose sphere.",
    "hand_contact": ["thumb pad", "pinky nail", "palm"],
    "obj_contact": "body"
}

[Key Requirements]
1. Mandatory placeholders: [hand_contact],[obj_contact],[obj_category]
2. Physical Field Rules:
    - Use ONLY [hand_contact] placeholder - ABSOLUTELY NO explicit contact point enumeration
    - must describe contact areas, interaction methods, and force levels considering object functionality
3. hand_contact is where interaction is most likely to occur.Input hand_contact may contain sensing errors from point cloud analysis. Valid hand_contact options (17 total):['thumb pad','index pad','middle pad','ring pad','pinky pad','thumb nail','index nail','middle nail','ring nail','pinky nail','thumb knuckle','index knuckle','middle knuckle','ring knuckle','pinky knuckle','palm','back of palm',]
4. ABSOLUTELY NO PREAMBLE/FOOTNOTES, only RAW JSON output

)";
  const std::string intention = meta.label.empty() ? meta.template_label : meta.label;
  return std::string(kProtocol) + "Current Input Interaction Description: \"hand_contact\": " +
         nlohmann::json(parts_in_contact(contacts)).dump() +
         ", \"general_intention\": " + nlohmann::json(intention).dump() + ".\n";
}

DscCheck validate_dsc(const std::string& answer, Captions* out) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(answer);
  } catch (const nlohmann::json::parse_error& e) {
    return fail("",
                std::string("not raw JSON (preamble, footnotes or a syntax error): ") + e.what());
  } catch (const nlohmann::json::exception& e) {
    // Valid syntax the parser still refuses, e.g. a number too large for a double (found by
    // tests/fuzz/fuzz_dsc: tests/fuzz/regressions/dsc).
    return fail("", std::string("not usable JSON: ") + e.what());
  }
  if (!j.is_object()) return fail("", "not a JSON object");
  for (const char* k : kKeys)
    if (!j.contains(k)) return fail(k, std::string("missing key '") + k + "'");
  for (const auto& item : j.items()) {
    const std::string& k = item.key();
    if (std::find_if(std::begin(kKeys), std::end(kKeys), [&](const char* x) { return k == x; }) ==
        std::end(kKeys))
      return fail(k, "unexpected key '" + k + "'");
  }
  for (const char* k : {"obj_category", "general", "physical", "obj_contact"}) {
    if (!j[k].is_string()) return fail(k, "not a string");
    if (j[k].get<std::string>().empty()) return fail(k, "empty");
  }
  const auto& hc = j["hand_contact"];
  if (!hc.is_array() || hc.empty())
    return fail("hand_contact", "not a non-empty list of hand parts");
  std::set<std::string> seen;
  std::vector<std::string> parts;
  for (const auto& p : hc) {
    if (!p.is_string()) return fail("hand_contact", "holds a non-string " + p.dump());
    const std::string name = p.get<std::string>();
    if (std::find(kHandPartNames.begin(), kHandPartNames.end(), name) == kHandPartNames.end())
      return fail("hand_contact", "unknown hand part '" + name + "' (not one of the 17)");
    if (!seen.insert(name).second) return fail("hand_contact", "lists '" + name + "' twice");
    parts.push_back(name);
  }
  for (const char* k : {"obj_category", "obj_contact"})
    if (j[k].get<std::string>().find_first_of("[]") != std::string::npos)
      return fail(k, "holds a placeholder; it must be the value itself");
  const std::string physical = j["physical"].get<std::string>();
  for (const char* ph : kPlaceholders)
    if (physical.find(ph) == std::string::npos)
      return fail("physical", std::string("lacks the placeholder ") + ph);
  static const std::regex bracket(R"(\[[^\]]*\])");
  for (const char* k : {"general", "physical"}) {
    const std::string text = j[k].get<std::string>();
    for (auto it = std::sregex_iterator(text.begin(), text.end(), bracket);
         it != std::sregex_iterator(); ++it)
      if (std::find(std::begin(kPlaceholders), std::end(kPlaceholders), it->str()) ==
          std::end(kPlaceholders))
        return fail(k, "unknown placeholder '" + it->str() + "'");
  }
  const std::string physical_lower = lower(physical);
  for (const char* name : kHandPartNames)
    if (names_word(physical_lower, name))
      return fail("physical",
                  std::string("names the hand part '") + name + "' (use [hand_contact])");
  if (out) {
    out->dsc_obj_category = j["obj_category"].get<std::string>();
    out->dsc_general = j["general"].get<std::string>();
    out->dsc_physical = physical;
    out->dsc_hand_contact = parts;
    out->dsc_obj_contact = j["obj_contact"].get<std::string>();
    out->dsc_source = kDscFromVlm;
    out->dsc_rejection.clear();
  }
  return {true, "", ""};
}

void rule_dsc(const PartContacts& c, const ClipMeta& meta, Captions& out) {
  int pads = 0;
  for (int p = 0; p < 5; ++p) pads += c.parts[static_cast<std::size_t>(p)] != 0;
  const bool palm = c.parts[15] != 0;
  bool dorsal = false;
  for (int p = 5; p < kHandParts; ++p)
    if (p != 15 && c.parts[static_cast<std::size_t>(p)]) dorsal = true;
  std::string how;
  if (pads >= 3 && palm)
    how = "enclosing it in a firm multi-finger grasp braced by the palmar surface";
  else if (pads >= 3)
    how = "holding it with a multi-finger grip of moderate force";
  else if (pads == 2)
    how = "pinching it between two fingertips with light to moderate force";
  else if (pads == 1 && !palm && !dorsal)
    how = "pressing on it with a single fingertip";
  else if (palm)
    how = "pressing the flat inner hand against it";
  else if (dorsal)
    how = "touching it with the dorsal side of the fingers or hand";
  else
    how = "with light contact";
  const std::string group = meta.action_group.empty() ? "handle" : lower(meta.action_group);
  out.dsc_obj_category = meta.object_noun.empty() ? "object" : meta.object_noun;
  out.dsc_general = group + " [obj_category]";
  out.dsc_physical = "Apply [hand_contact] to [obj_contact] of [obj_category], " + how + ".";
  out.dsc_hand_contact = parts_in_contact(c);
  out.dsc_obj_contact = "body";
  out.dsc_source = kDscRuleBased;
}

}  // namespace freehoi
