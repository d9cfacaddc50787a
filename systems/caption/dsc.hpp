// Descriptive synthetic captions (DSC, paper §3.3 and the appendix's "WildO2 DSCs Prompt").
//
// The paper asks a VLM (Qwen-VL) for five JSON keys per sample, e.g.
//   {"obj_category": "cylindrical", "general": "grip [obj_category]",
//    "physical": "Apply [hand_contact] to establish stable three-point contact with
//                 [obj_contact] of [obj_category] while other fingers form loose sphere.",
//    "hand_contact": ["thumb pad", "pinky nail", "palm"], "obj_contact": "body"}
// No VLM runs here, so freehoi
//   - writes the appendix's prompt per sample for a user's VLM (dsc_prompt, `dsc-prompts`);
//   - validates the answers as the prompt requires (validate_dsc) and keeps the valid ones;
//   - falls back to a rule-based DSC from the computed part contacts, the action group and the
//     noun (rule_dsc): the built-in default, named "rule-based default" in Captions and docs.
//     It says what the contact analysis measured, in fixed sentences; it is not a VLM.
#pragma once

#include <string>

#include "components/captions.hpp"
#include "components/clip_meta.hpp"
#include "components/part_contacts.hpp"

namespace freehoi {

inline constexpr const char* kDscFromVlm = "vlm answer";
inline constexpr const char* kDscRuleBased = "rule-based default";

// The appendix's prompt, its "Current Input Interaction Description" filled with the parts in
// contact (kHandPartNames) and the general intention (the SSv2 label, else the template).
std::string dsc_prompt(const PartContacts& contacts, const ClipMeta& meta);

struct DscCheck {
  bool ok = false;
  std::string key;     // the JSON key at fault ("" when the text is not one JSON object)
  std::string reason;  // what is wrong, e.g. "unknown hand part 'thumb tip'"
};

// Checks a VLM answer, the raw text of its reply, as the appendix's protocol requires:
//   - raw JSON, one object (no preamble or footnotes), with exactly the five keys;
//   - obj_category, general, physical, obj_contact non-empty strings; hand_contact a non-empty
//     list of distinct names, each one of the 17 (kHandPartNames, lower case as written there);
//   - the mandatory placeholders [hand_contact], [obj_contact] and [obj_category] all appear
//     in "physical" (the appendix's example: our reading of "mandatory"), and no other
//     bracketed placeholder appears in "general" or "physical";
//   - "physical" names no hand part itself (whole words: "palmar" is not "palm"): "Use ONLY
//     [hand_contact] placeholder - ABSOLUTELY NO explicit contact point enumeration".
// On success fills the dsc_* fields of *out (when out is not null) and sets dsc_source.
DscCheck validate_dsc(const std::string& answer, Captions* out);

// The rule-based default: obj_category = the noun ("object" when unknown); general = the
// action group, lower case, + " [obj_category]"; physical = a fixed sentence chosen by which
// categories of the 7-bit label are in contact (pads, palm, dorsal side) and how many pads;
// hand_contact = the parts in contact; obj_contact = "body" (the rule knows no named part of
// the object). The result passes validate_dsc whenever some part is in contact.
void rule_dsc(const PartContacts& contacts, const ClipMeta& meta, Captions& out);

// The short synthetic caption: the SSv2 label (the template with its slots filled), else the
// template with its first [something] replaced by the noun.
std::string ssc_of(const ClipMeta& meta);

}  // namespace freehoi
