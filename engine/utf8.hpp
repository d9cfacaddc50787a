// UTF-8 helpers for messages that quote or cut user text (entity keys, object names, query
// words): a cut never splits a multi-byte character. Text that is not valid UTF-8 is treated
// byte by byte, so these never throw.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace freehoi {

// The length in bytes (1-4) of the UTF-8 character that starts at s[i]; 1 for a byte that
// does not start a well-formed character (a stray continuation byte, a truncated sequence).
inline std::size_t utf8_char_length(std::string_view s, std::size_t i) {
  const auto lead = static_cast<unsigned char>(s[i]);
  const std::size_t n = lead < 0x80           ? 1
                        : (lead >> 5) == 0x6  ? 2
                        : (lead >> 4) == 0xE  ? 3
                        : (lead >> 3) == 0x1E ? 4
                                              : 1;
  if (i + n > s.size()) return 1;
  for (std::size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 0x2) return 1;
  return n;
}

// The character that starts at s[i], whole.
inline std::string utf8_char_at(std::string_view s, std::size_t i) {
  return std::string(s.substr(i, utf8_char_length(s, i)));
}

// The longest prefix of s of at most max_bytes bytes that ends on a character boundary.
inline std::string utf8_prefix(std::string_view s, std::size_t max_bytes) {
  std::size_t end = 0;
  while (end < s.size()) {
    const std::size_t n = utf8_char_length(s, end);
    if (end + n > max_bytes) break;
    end += n;
  }
  return std::string(s.substr(0, end));
}

}  // namespace freehoi
