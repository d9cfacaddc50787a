// Tokens of the built-in text encoder: a caption's lower-cased words and word bigrams, each
// hashed (64-bit FNV-1a) into one of `buckets` rows of a learned embedding table
// (touch_model.hpp). This is freehoi's stand-in for the paper's Qwen-7B features, named
// "builtin-hashed-ngrams": it knows no language, only which words occur together.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace freehoi {

// Words are maximal runs of ASCII letters, digits and the characters '[', ']' and '_' (so the
// DSC placeholders [hand_contact] stay one word). Returns one bucket per word and per adjacent
// word pair, in text order; empty for a text with no word. buckets > 0.
std::vector<std::int64_t> text_hash_tokens(const std::string& text, int buckets);

// The words above, lower-cased, in text order (the unigrams text_hash_tokens hashes).
std::vector<std::string> text_words(const std::string& text);

}  // namespace freehoi
