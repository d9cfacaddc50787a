// `freehoi hand`: a hand model described (its size, fingertips and 17 parts), its parts
// rendered to a PNG, the model saved as an HDF5 hand-model file.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace freehoi {

struct HandPartCount {
  std::string part, category;  // one of the 17 parts; its 7-bit label category
  int bit = 0;                 // that category's bit in the 7-bit label
  int vertices = 0;
};

struct HandSummary {
  std::string name;
  bool left = false;
  long long vertices = 0, faces = 0;
  bool pose_blend_shapes = false;
  std::array<int, 5> tips{};  // fingertip vertices: thumb, index, middle, ring, pinky
  std::vector<HandPartCount> parts;
};

// model: builtin-right, builtin-left, mano-right, mano-left or a .h5/.glb file. parts_png and
// save: "" for none.
HandSummary describe_hand(const std::string& model, const std::string& parts_png,
                          const std::string& save);

}  // namespace freehoi
