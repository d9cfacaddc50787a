#include "graphs/hand_info.hpp"

#include "systems/hand/hand_model.hpp"
#include "systems/hand/hand_parts.hpp"
#include "systems/render/previews.hpp"

namespace freehoi {

HandSummary describe_hand(const std::string& name, const std::string& parts_png,
                          const std::string& save) {
  const HandModel model = load_hand_model(name);
  HandSummary s;
  s.name = model.name;
  s.left = model.side == HandSide::kLeft;
  s.vertices = static_cast<long long>(model.num_vertices());
  s.faces = static_cast<long long>(model.faces.rows());
  s.pose_blend_shapes = model.pose_dirs.size() != 0;
  s.tips = model.tip_vertices;
  const std::vector<int> labels = label_hand_parts(model);
  for (int p = 0; p < kHandParts; ++p) {
    const int category = hand_part_category(p);
    s.parts.push_back({kHandPartNames[static_cast<std::size_t>(p)],
                       kHandCategoryNames[static_cast<std::size_t>(category)], category, 0});
  }
  for (int l : labels) ++s.parts[static_cast<std::size_t>(l)].vertices;
  if (!parts_png.empty()) write_png(parts_png, render_hand_parts(model));
  if (!save.empty()) save_hand_model(model, save);
  return s;
}

}  // namespace freehoi
