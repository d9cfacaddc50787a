#include "systems/video/something_else_index.hpp"

#include <stdexcept>

#include "systems/video/json_entries.hpp"

namespace freehoi {

SomethingElseIndex::SomethingElseIndex(std::string path) : path_(std::move(path)) {
  for (auto& e : scan_json_entries(path_, JsonTop::kObject, "Something-Else boxes"))
    entries_[std::move(e.key)] = {e.begin, e.end};
}

std::optional<ClipBoxes> SomethingElseIndex::find(const std::string& video_id) const {
  const auto it = entries_.find(video_id);
  if (it == entries_.end()) return std::nullopt;
  std::string text;
  try {
    text = read_json_entry(path_, {video_id, it->second.begin, it->second.end});
  } catch (const std::runtime_error& e) {
    ClipBoxes clip;
    clip.error = std::string(e.what()) + " (the file changed during the run?)";
    return clip;
  }
  return parse_clip_boxes(text);
}

}  // namespace freehoi
