#include "graphs/synth_clips.hpp"

#include "systems/data/data_dir.hpp"
#include "systems/hand/hand_model.hpp"

namespace freehoi {

std::vector<std::string> synth_clips(SyntheticDatasetOptions o) {
  if (o.mesh_files.empty()) o.mesh_files = open_clip_meshes();
  if (o.background_files.empty())
    for (const char* b : {"building.jpg", "home.jpg", "board.jpg", "fruits.jpg"})
      o.background_files.push_back(data_path(std::string("open/images/") + b));
  return write_synthetic_dataset(o);
}

RecoveryTable recovery(const std::string& store, const std::string& clips_dir) {
  return recovery_table(store, clips_dir, load_hand_model("builtin-right"));
}

}  // namespace freehoi
