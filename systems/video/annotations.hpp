// Readers for the public annotation formats of a WildO2 construction run:
//   - Something-Something V2 labels: a JSON list of {id, label, template, placeholders};
//   - Something-Else boxes: a JSON object, video id -> list of frames, each
//     {name: "<video>/<NNNN>.jpg", gt_placeholders, nr_instances,
//      labels: [{box2d: {x1, y1, x2, y2}, category}]}, category "hand" for hands;
//   - the WildO2 action groups (data/action_groups.json), SSv2 template -> group.
// A malformed file is an exception naming the file; a malformed entry is an error string for
// that clip only, so one bad clip never stops a run.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace freehoi {

struct Ssv2Label {
  std::string id;                          // video id, e.g. "12345"
  std::string label;                       // template with the slots filled
  std::string template_label;              // e.g. "Pushing [something] from left to right"
  std::vector<std::string> placeholders;   // what fills each [slot]
};

// One entry of the SSv2 labels list (a run reads entries one at a time: json_entries.hpp);
// nothing, and the reason in *why, when the entry is unusable.
std::optional<Ssv2Label> parse_ssv2_label(std::string_view json_text, std::string* why);

struct Box2D {
  float x1 = 0, y1 = 0, x2 = 0, y2 = 0;  // pixels, x2 > x1, y2 > y1
  std::string category;                  // "hand" or the object placeholder
  bool is_hand() const { return category == "hand"; }
  float width() const { return x2 - x1; }
  float height() const { return y2 - y1; }
  float area() const { return width() * height(); }
};

struct AnnotatedFrame {
  int index = 0;  // 0-based frame index (from the NNNN of the name, which starts at 1)
  std::vector<Box2D> boxes;
  int nr_instances = 0;
};

struct ClipBoxes {
  std::vector<AnnotatedFrame> frames;  // sorted by index
  std::string error;                   // non-empty: the clip's annotation is unusable, and why
};

// The whole file at once. Throws std::runtime_error when the file is missing or its top level
// is not a JSON object. (A construction run reads boxes per clip: SomethingElseIndex.)
std::map<std::string, ClipBoxes> read_something_else(const std::string& path);
// One video's entry (the JSON list of its frames); malformed input is the result's error.
ClipBoxes parse_clip_boxes(std::string_view json_text);

class ActionGroups {
 public:
  // Throws std::runtime_error for a missing or malformed file.
  explicit ActionGroups(const std::string& path);
  // The group of an SSv2 template (case, brackets and spacing ignored), or nothing.
  std::optional<std::string> group_of(const std::string& template_label) const;
  std::size_t size() const { return groups_.size(); }

 private:
  std::map<std::string, std::string> groups_;  // normalized template -> group
};

// The SSC (paper §3.1): the template with each [slot] filled by its placeholder, in order.
// Throws std::invalid_argument when the counts differ.
std::string short_caption(const std::string& template_label, const std::vector<std::string>& placeholders);

}  // namespace freehoi
