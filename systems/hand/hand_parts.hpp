// The 17 hand parts of the paper (§3.3, and the appendix's list, in its order):
//   0-4   thumb, index, middle, ring, pinky pad
//   5-9   thumb ... pinky nail
//   10-14 thumb ... pinky knuckle
//   15    palm, 16 back of palm
// and their aggregation into the 7 categories of the 7-bit label (appendix, Experiment
// Settings: "pad of each finger, palmar and dorsal"): bits 0-4 the pads, bit 5 the palm, bit 6
// the dorsal side, which gathers the back of the palm with the 10 nails and knuckles.
//
// Labels are derived on whichever model is loaded, at its rest pose, from
//   - skinning weights: a vertex belongs to the bone of its largest weight (the wrist and the
//     thumb's CMC make up the palm region; the thumb's MCP and IP, and each finger's three
//     phalanges, are finger segments);
//   - bone axes: the direction from a joint to its child (the fingertip vertex for distal bones);
//   - the palmar direction: the palm normal n = (index MCP - wrist) x (pinky MCP - wrist), negated
//     for a left hand, made perpendicular to each bone; for the thumb, whose pad faces the
//     fingers, the mean of n and the direction from the thumb's MCP to the index MCP.
// A vertex whose normal points palmar is a pad (fingers) or palm; a dorsal vertex is a nail on a
// distal segment, a knuckle on the other finger segments, or back of palm. So every finger's
// palmar side is its pad: pad contacts include the palmar side of the proximal phalanges.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "components/part_contacts.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

constexpr int kHandParts = 17;
constexpr int kHandCategories = 7;
extern const std::array<const char*, kHandParts> kHandPartNames;
extern const std::array<const char*, kHandCategories> kHandCategoryNames;

// The category (bit of the 7-bit label) of part p.
constexpr int hand_part_category(int part) { return part < 5 ? part : part == 15 ? 5 : 6; }

// Palm normal pointing out of the palm, rest pose, unit length.
Eigen::Vector3d palmar_direction(const HandModel& model);
// Unit rest-pose bone axis of joint j (towards its child, or the fingertip vertex).
Eigen::Vector3d bone_axis(const HandModel& model, int joint);
// Palmar direction for the bone of joint j, perpendicular to its axis, unit length.
Eigen::Vector3d bone_palmar_direction(const HandModel& model, int joint);

// Part label (0-16) of every vertex of the model.
std::vector<int> label_hand_parts(const HandModel& model);

// A hand model by name (load_hand_model) with its part labels, loaded and labelled once per
// process and shared by every thread. Throws std::runtime_error when the model cannot be loaded.
struct LabelledHand {
  HandModel model;
  std::vector<int> labels;  // label_hand_parts(model)
};
std::shared_ptr<const LabelledHand> labelled_hand(const std::string& name);

// Per-part contact from a per-vertex hand contact map: part p is in contact when at least
// `min_vertices` of its vertices are. Throws std::invalid_argument on a size mismatch.
PartContacts part_contacts_from_map(const std::vector<int>& labels,
                                    const std::vector<std::uint8_t>& hand_contact,
                                    int min_vertices = 1);
std::uint8_t label7_from_parts(const std::array<std::uint8_t, 17>& parts);

// The part names (kHandPartNames) a free text names, in the parts' order; case is ignored and
// a name inside a longer one at the same place is not counted ("back of palm" names the back
// of palm, not the palm).
std::vector<std::string> hand_parts_in_text(const std::string& text);

}  // namespace freehoi
