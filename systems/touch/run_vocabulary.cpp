#include "systems/touch/run_vocabulary.hpp"

#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "systems/touch/text_hash.hpp"

namespace freehoi {
namespace fs = std::filesystem;

std::string run_vocabulary_text(const std::set<std::string>& words) {
  return nlohmann::json{{"encoder", "builtin-hashed-ngrams"}, {"words", words}}.dump(1) + "\n";
}

std::optional<std::set<std::string>> read_run_vocabulary(const fs::path& run) {
  const fs::path path = run / "vocabulary.json";
  std::ifstream in(path);
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in).at("words").get<std::set<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path.string() + " is not a run's vocabulary (" + e.what() +
                             "): remove it, or train the run again");
  }
}

void UnseenWords::check(const std::set<std::string>& vocabulary,
                        const std::vector<std::string>& texts) {
  ++captions;
  bool any = false;
  for (const std::string& t : texts)
    for (std::string& w : text_words(t))
      if (!vocabulary.count(w)) any = true, words.insert(std::move(w));
  with_unseen += any;
}

}  // namespace freehoi
