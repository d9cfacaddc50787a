// SourceFile: where a sample came from. `key` is what the entity id is hashed from and what
// --resume compares; `category` is the object category the index records.
#pragma once
#include <string>

namespace freehoi {

struct SourceFile {
  static constexpr const char* kName = "SourceFile";
  static constexpr int kVersion = 1;

  std::string key;       // relative path or other unique source name
  std::string path;      // path the run read (may be absolute)
  std::string category;  // object category, e.g. the file stem "bunny"

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("key", s.key, "");
    v("path", s.path, "");
    v("category", s.category, "");
  }
};

}  // namespace freehoi
