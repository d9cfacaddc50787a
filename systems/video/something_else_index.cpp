#include "systems/video/something_else_index.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

namespace freehoi {

// The scan is written here because neither kept JSON library reports where a value lies:
// nlohmann's SAX callbacks carry no byte offsets, and its DOM is what must be avoided. It
// tracks only strings (with escapes) and bracket depth; keys are decoded by nlohmann.
SomethingElseIndex::SomethingElseIndex(std::string path) : path_(std::move(path)) {
  std::ifstream in(path_, std::ios::binary);
  if (!in) throw std::runtime_error("Something-Else boxes " + path_ + ": cannot open");
  auto fail = [&](std::uint64_t at, const std::string& why) {
    throw std::runtime_error("Something-Else boxes " + path_ + ": " + why + " (byte " + std::to_string(at) + ")");
  };
  enum class Expect { kTop, kKeyOrEnd, kKey, kColon, kValue, kDone };
  Expect expect = Expect::kTop;
  int depth = 0;  // bracket depth inside the current value
  bool in_string = false, escaped = false, key_string = false;
  std::string key_raw, key;
  std::uint64_t value_begin = 0, pos = 0;
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < got; ++i, ++pos) {
      const char c = buf[i];
      if (in_string) {
        if (key_string) key_raw += c;
        if (escaped) escaped = false;
        else if (c == '\\') escaped = true;
        else if (c == '"') {
          in_string = false;
          if (key_string) {
            key_string = false;
            try {
              key = nlohmann::json::parse(key_raw).get<std::string>();
            } catch (const nlohmann::json::exception&) {
              fail(pos, "a video id is not a valid JSON string");
            }
            expect = Expect::kColon;
          }
        }
        continue;
      }
      const bool space = c == ' ' || c == '\n' || c == '\r' || c == '\t';
      switch (expect) {
        case Expect::kTop:
          if (space) break;
          if (c != '{') fail(pos, "expected a JSON object of video id -> frames");
          expect = Expect::kKeyOrEnd;
          break;
        case Expect::kKeyOrEnd:
          if (space) break;
          if (c == '}') expect = Expect::kDone;
          else if (c == '"') in_string = key_string = true, key_raw = "\"";
          else fail(pos, "expected a video id");
          break;
        case Expect::kKey:  // after a comma
          if (space) break;
          if (c == '"') in_string = key_string = true, key_raw = "\"";
          else fail(pos, "expected a video id after ','");
          break;
        case Expect::kColon:
          if (space) break;
          if (c != ':') fail(pos, "expected ':' after video id '" + key + "'");
          expect = Expect::kValue, value_begin = 0;
          break;
        case Expect::kValue:
          if (value_begin == 0 && space) break;
          if (value_begin == 0) value_begin = pos + 1;  // +1: 0 means "not started"
          if (c == '"') in_string = true;
          else if (c == '[' || c == '{') ++depth;
          else if (c == ']' || c == '}') {
            if (depth == 0) {
              if (c == ']') fail(pos, "unbalanced ']' in the entry of '" + key + "'");
              entries_[key] = {value_begin - 1, pos};
              expect = Expect::kDone;
              break;
            }
            --depth;
          } else if (c == ',' && depth == 0) {
            entries_[key] = {value_begin - 1, pos};
            expect = Expect::kKey;
          }
          break;
        case Expect::kDone:
          if (!space) fail(pos, "text after the top-level object");
          break;
      }
    }
  }
  if (in.bad()) fail(pos, "read error");
  if (in_string) fail(pos, "unterminated string");
  if (expect != Expect::kDone) fail(pos, "truncated (the top-level object is not closed)");
}

std::optional<ClipBoxes> SomethingElseIndex::find(const std::string& video_id) const {
  const auto it = entries_.find(video_id);
  if (it == entries_.end()) return std::nullopt;
  std::ifstream in(path_, std::ios::binary);
  std::string text(it->second.end - it->second.begin, '\0');
  in.seekg(static_cast<std::streamoff>(it->second.begin));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in) {
    ClipBoxes clip;
    clip.error = "cannot read its entry from " + path_ + " (the file changed during the run?)";
    return clip;
  }
  return parse_clip_boxes(text);
}

}  // namespace freehoi
