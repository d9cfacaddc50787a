// RUN/vocabulary.json: the words of the captions a TOUCH run trained on, so that generation can
// say when a caption asks for something no training caption had. Torch-free.
//
// The built-in text encoder (text_hash.hpp) gives every word a feature, a seen one or not: an
// unseen word hashes to an embedding row that training moved for other words (a collision) or
// never moved. Such a caption still generates, steered only by its known words; `generate`
// says so once per run, naming the words (GenerateResult::unseen).
//   {"encoder": "builtin-hashed-ngrams", "words": ["a", "apple", ...]}   (sorted, lower case)
#pragma once

#include <cstddef>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace freehoi {

// The text of RUN/vocabulary.json for these words (the caller writes it, e.g. atomically).
std::string run_vocabulary_text(const std::set<std::string>& words);

// RUN/vocabulary.json's words; nullopt when the run has none (made before it was kept). Throws
// std::runtime_error naming the file when it is not such a file.
std::optional<std::set<std::string>> read_run_vocabulary(const std::filesystem::path& run);

// What generation met that the vocabulary lacks.
struct UnseenWords {
  bool known = false;           // the run has a vocabulary (else nothing is checked)
  std::size_t captions = 0;     // captions checked
  std::size_t with_unseen = 0;  // of them, those with at least one unseen word
  std::set<std::string> words;  // the unseen words

  // Checks one caption's texts (SSC and DSC) against `vocabulary`.
  void check(const std::set<std::string>& vocabulary, const std::vector<std::string>& texts);
};

}  // namespace freehoi
