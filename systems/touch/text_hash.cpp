#include "systems/touch/text_hash.hpp"

#include <cctype>
#include <stdexcept>

namespace freehoi {
namespace {

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

bool word_char(unsigned char c) { return std::isalnum(c) || c == '[' || c == ']' || c == '_'; }

}  // namespace

std::vector<std::string> text_words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  for (unsigned char c : text) {
    if (word_char(c)) {
      word.push_back(static_cast<char>(std::tolower(c)));
    } else if (!word.empty()) {
      words.push_back(std::move(word));
      word.clear();
    }
  }
  if (!word.empty()) words.push_back(std::move(word));
  return words;
}

std::vector<std::int64_t> text_hash_tokens(const std::string& text, int buckets) {
  if (buckets <= 0) throw std::invalid_argument("text_hash_tokens: buckets must be positive");
  const std::vector<std::string> words = text_words(text);
  std::vector<std::int64_t> tokens;
  tokens.reserve(2 * words.size());
  const auto bucket = [&](const std::string& s) {
    return static_cast<std::int64_t>(fnv1a(s) % static_cast<std::uint64_t>(buckets));
  };
  for (std::size_t i = 0; i < words.size(); ++i) {
    tokens.push_back(bucket(words[i]));
    if (i + 1 < words.size()) tokens.push_back(bucket(words[i] + " " + words[i + 1]));
  }
  return tokens;
}

}  // namespace freehoi
