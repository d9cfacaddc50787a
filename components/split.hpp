// Split: which dataset split a sample belongs to.
#pragma once
#include <cstdint>
#include <string>

namespace freehoi {

enum class SplitKind : std::uint8_t { kNone = 0, kTrain = 1, kVal = 2, kTest = 3 };

struct Split {
  static constexpr const char* kName = "Split";
  static constexpr int kVersion = 2;  // 2: sampling_weight

  std::uint8_t split = 0;  // SplitKind
  // Training samples: weight for resampling by unique 7-bit label (dataset_split.hpp); 0 else.
  float sampling_weight = 0.f;

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("split", s.split, "0=none,1=train,2=val,3=test");
    v("sampling_weight", s.sampling_weight, "");
  }
};

}  // namespace freehoi
