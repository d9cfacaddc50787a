// Where each member of a top-level JSON object, or each element of a top-level JSON list,
// lies in a file. Annotation files of a construction run (SSv2 labels, Something-Else boxes)
// describe every clip of the dataset; holding their parsed documents would make a run's
// memory grow with its clip count. A scan keeps only byte ranges; an entry is parsed when its
// clip is processed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace freehoi {

struct JsonEntry {
  std::string key;                   // the member's name (decoded); empty for list elements
  std::uint64_t begin = 0, end = 0;  // bytes of its value, [begin, end)
};

enum class JsonTop { kObject, kList };

// Scans `path`, whose top level must be `top`. Throws std::runtime_error starting with
// "<what> <path>: " when the file cannot be read or its structure is broken (unbalanced
// brackets, an unterminated string, a missing ':' or ',', text after the top level). What an
// entry holds is not checked here: a malformed entry is found when it is parsed.
std::vector<JsonEntry> scan_json_entries(const std::string& path, JsonTop top,
                                         const std::string& what);

// The text of one entry. Throws std::runtime_error when it cannot be read.
std::string read_json_entry(const std::string& path, const JsonEntry& entry);

}  // namespace freehoi
