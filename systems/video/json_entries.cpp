#include "systems/video/json_entries.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace freehoi {

// Written here because neither kept JSON library reports where a value lies: nlohmann's SAX
// callbacks carry no byte offsets, and its DOM is what must be avoided. The scan tracks only
// strings (with escapes) and bracket depth; member names are decoded by nlohmann.
std::vector<JsonEntry> scan_json_entries(const std::string& path, JsonTop top,
                                         const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(what + " " + path + ": cannot open");
  auto fail = [&](std::uint64_t at, const std::string& why) {
    throw std::runtime_error(what + " " + path + ": " + why + " (byte " + std::to_string(at) + ")");
  };
  const bool object = top == JsonTop::kObject;
  const char open = object ? '{' : '[', close = object ? '}' : ']';
  // kFirst: after the opening bracket (a name, a value or the close may follow);
  // kNext: after a comma (a name in an object, a value in a list).
  enum class Expect { kTop, kFirst, kNext, kColon, kValue, kDone };
  Expect expect = Expect::kTop;
  std::vector<JsonEntry> entries;
  int depth = 0;  // bracket depth inside the current value
  bool in_string = false, escaped = false, key_string = false, value_started = false;
  std::string key_raw, key;
  // The current value's bytes: value_end is just after its last non-space byte.
  std::uint64_t value_begin = 0, value_end = 0, pos = 0;
  auto start_value = [&] { expect = Expect::kValue, value_started = false, depth = 0; };
  std::vector<char> buf(1 << 20);
  while (in) {
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    const std::size_t got = static_cast<std::size_t>(in.gcount());
    for (std::size_t i = 0; i < got; ++i, ++pos) {
      const char c = buf[i];
      if (in_string) {
        if (key_string)
          key_raw += c;
        else if (expect == Expect::kValue)
          value_end = pos + 1;
        if (escaped)
          escaped = false;
        else if (c == '\\')
          escaped = true;
        else if (c == '"') {
          in_string = false;
          if (key_string) {
            key_string = false;
            try {
              key = nlohmann::json::parse(key_raw).get<std::string>();
            } catch (const nlohmann::json::exception&) {
              fail(pos, "a member name is not a valid JSON string");
            }
            expect = Expect::kColon;
          }
        }
        continue;
      }
      const bool space = c == ' ' || c == '\n' || c == '\r' || c == '\t';
      if (space && expect != Expect::kValue) continue;
      switch (expect) {
        case Expect::kTop:
          if (c != open) fail(pos, object ? "expected a JSON object" : "expected a JSON list");
          expect = Expect::kFirst;
          break;
        case Expect::kFirst:
        case Expect::kNext:
          if (c == close && expect == Expect::kFirst) {
            expect = Expect::kDone;
          } else if (c == close) {
            fail(pos, object ? "expected a member name after ','" : "expected a value after ','");
          } else if (object) {
            if (c != '"')
              fail(pos, expect == Expect::kNext ? "expected a member name after ','"
                                                : "expected a member name");
            in_string = key_string = true, key_raw = "\"";
          } else {
            start_value();
            --i, --pos;  // this character starts the value: read it again as one
          }
          break;
        case Expect::kColon:
          if (c != ':') fail(pos, "expected ':' after '" + key + "'");
          start_value();
          break;
        case Expect::kValue:
          if (!value_started) {
            if (space) break;
            value_started = true, value_begin = pos;
          }
          if (!space && !(depth == 0 && (c == ',' || c == close))) value_end = pos + 1;
          if (c == '"')
            in_string = true;
          else if (c == '[' || c == '{')
            ++depth;
          else if ((c == ']' || c == '}') && depth > 0)
            --depth;
          else if (depth == 0 && (c == ',' || c == close)) {
            entries.push_back(
                {object ? key : std::string(), value_begin, std::max(value_begin, value_end)});
            expect = c == ',' ? Expect::kNext : Expect::kDone;
          } else if (depth == 0 && (c == ']' || c == '}')) {
            fail(pos, std::string("unbalanced '") + c + "'" +
                          (object ? " in the entry of '" + key + "'" : ""));
          }
          break;
        case Expect::kDone:
          fail(pos, "text after the top level");
      }
    }
  }
  if (in.bad()) fail(pos, "read error");
  if (in_string) fail(pos, "unterminated string");
  if (expect != Expect::kDone) fail(pos, "truncated (the top level is not closed)");
  return entries;
}

std::string read_json_entry(const std::string& path, const JsonEntry& entry) {
  std::ifstream in(path, std::ios::binary);
  std::string text(entry.end - entry.begin, '\0');
  in.seekg(static_cast<std::streamoff>(entry.begin));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (!in)
    throw std::runtime_error("cannot read bytes " + std::to_string(entry.begin) + "-" +
                             std::to_string(entry.end) + " of " + path);
  return text;
}

}  // namespace freehoi
