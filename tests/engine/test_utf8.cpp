#include <gtest/gtest.h>

#include "engine/utf8.hpp"

namespace freehoi {
namespace {

// "café §1 ✓ 🖐": characters of 1, 2, 3 and 4 bytes.
const std::string kText =
    "caf\xc3\xa9 \xc2\xa7"
    "1 \xe2\x9c\x93 \xf0\x9f\x96\x90";

TEST(Utf8, CharactersAreWhole) {
  EXPECT_EQ(utf8_char_length(kText, 0), 1u);
  EXPECT_EQ(utf8_char_at(kText, 3), "\xc3\xa9");
  EXPECT_EQ(utf8_char_at(kText, 10), "\xe2\x9c\x93");
  EXPECT_EQ(utf8_char_at(kText, 14), "\xf0\x9f\x96\x90");
  // Not well-formed: a stray continuation byte, a sequence cut short: one byte each.
  EXPECT_EQ(utf8_char_length("\x9c"
                             "a",
                             0),
            1u);
  EXPECT_EQ(utf8_char_length("\xe2\x9c", 0), 1u);
  EXPECT_EQ(utf8_char_length("\xe2"
                             "ab",
                             0),
            1u);
}

TEST(Utf8, PrefixesEndBetweenCharacters) {
  EXPECT_EQ(utf8_prefix(kText, 3), "caf");
  EXPECT_EQ(utf8_prefix(kText, 4), "caf");  // not half of the é
  EXPECT_EQ(utf8_prefix(kText, 5), "caf\xc3\xa9");
  EXPECT_EQ(utf8_prefix(kText, 12),
            "caf\xc3\xa9 \xc2\xa7"
            "1 ");
  EXPECT_EQ(utf8_prefix(kText, 13),
            "caf\xc3\xa9 \xc2\xa7"
            "1 \xe2\x9c\x93");
  EXPECT_EQ(utf8_prefix(kText, 17), kText.substr(0, 14));
  EXPECT_EQ(utf8_prefix(kText, 100), kText);
  EXPECT_EQ(utf8_prefix("", 5), "");
  // Every prefix of every length ends on a boundary: its last character is whole.
  for (std::size_t n = 0; n <= kText.size(); ++n) {
    const std::string p = utf8_prefix(kText, n);
    ASSERT_LE(p.size(), n);
    ASSERT_EQ(kText.compare(0, p.size(), p), 0);
    ASSERT_TRUE(p.size() == kText.size() || (static_cast<unsigned char>(kText[p.size()]) >> 6) != 2)
        << n;
  }
}

}  // namespace
}  // namespace freehoi
