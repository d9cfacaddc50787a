// TextFeatures: an embedding of a caption by a named encoder (Qwen-7B in the paper; freehoi's
// built-in encoder otherwise).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace freehoi {

struct TextFeatures {
  static constexpr const char* kName = "TextFeatures";
  static constexpr int kVersion = 1;

  std::string encoder;        // e.g. "qwen-7b" or "builtin-hash-bow"
  std::string source;         // which caption: "ssc" or "dsc"
  std::int32_t dim = 0;
  std::vector<float> values;  // (dim,)

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("encoder", s.encoder, "");
    v("source", s.source, "");
    v("dim", s.dim, "");
    v("values", s.values, "");
  }
};

}  // namespace freehoi
