// libFuzzer target: the annotation readers of a construction run. The first byte picks one:
//   0  an SSv2 labels entry (parse_ssv2_label)
//   1  a Something-Else clip entry (parse_clip_boxes)
//   2  the entry scanner over a whole labels list or boxes object (scan_json_entries, then
//      every entry read back and parsed, as a run does)
// Malformed text must give an error (a reason, an error field or std::runtime_error), never a
// crash; a parsed box must be a real box (x2 > x1, y2 > y1).
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "systems/video/annotations.hpp"
#include "systems/video/json_entries.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

namespace {

void check_boxes(const freehoi::ClipBoxes& clip) {
  if (!clip.error.empty()) return;
  for (const auto& f : clip.frames)
    for (const auto& b : f.boxes)
      if (!(b.x2 > b.x1) || !(b.y2 > b.y1)) std::abort();  // the reader promised a real box
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int mode = data[0] % 3;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  if (mode == 0) {
    std::string why;
    const auto label = freehoi::parse_ssv2_label(text, &why);
    if (!label && why.empty()) std::abort();  // a refusal must say why
  } else if (mode == 1) {
    check_boxes(freehoi::parse_clip_boxes(text));
  } else {
    const std::string path = freehoi::fuzz::write_input("entries.json", data + 1, size - 1);
    for (const auto top : {freehoi::JsonTop::kList, freehoi::JsonTop::kObject}) {
      try {
        for (const auto& e : freehoi::scan_json_entries(path, top, "fuzz")) {
          if (e.begin > e.end || e.end > size - 1) std::abort();  // a range outside the file
          const std::string entry = freehoi::read_json_entry(path, e);
          if (top == freehoi::JsonTop::kList) {
            std::string why;
            (void)freehoi::parse_ssv2_label(entry, &why);
          } else {
            check_boxes(freehoi::parse_clip_boxes(entry));
          }
        }
      } catch (const std::runtime_error&) {
      }
    }
  }
  return 0;
}
