// SourceFile: where a sample came from. The engine relies on `key`: the entity id is hashed
// from it (entity_id_from_key), the store index keeps it, and --resume skips the keys a store
// already holds. The key is the input as the user's folder spells it (a path relative to the
// input directory, symlinks not resolved; a video id), unique within a dataset.
#pragma once
#include <string>

namespace freehoi {

struct SourceFile {
  static constexpr const char* kName = "SourceFile";
  static constexpr int kVersion = 1;

  std::string key;       // relative path or other unique source name
  std::string path;      // path the run read (may be absolute)
  std::string category;  // the source's own label (a mesh file's stem); products may index it

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("key", s.key, "");
    v("path", s.path, "");
    v("category", s.category, "");
  }
};

}  // namespace freehoi
