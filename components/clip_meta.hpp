// ClipMeta: what the video annotations say about a clip (paper §3.1, appendix "Details of
// WildO2 acquisition"). Filled by the video front end.
#pragma once
#include <cstdint>
#include <string>

namespace freehoi {

struct ClipMeta {
  static constexpr const char* kName = "ClipMeta";
  static constexpr int kVersion = 1;

  std::string video_id;        // SSv2 video id, e.g. "12345"
  std::string template_label;  // SSv2 template, e.g. "Pushing [something] from left to right"
  std::string label;           // SSv2 label, the template with its [something] slots filled
  std::string action_group;    // WildO2 action group (data/action_groups.json), "" if unknown
  std::string object_noun;     // what fills the [something] slot, e.g. "bottle"
  std::int32_t num_frames = 0;
  float fps = 0.f;  // frames per second

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("video_id", s.video_id, "");
    v("template_label", s.template_label, "");
    v("label", s.label, "");
    v("action_group", s.action_group, "");
    v("object_noun", s.object_noun, "");
    v("num_frames", s.num_frames, "frames");
    v("fps", s.fps, "1/s");
  }
};

}  // namespace freehoi
