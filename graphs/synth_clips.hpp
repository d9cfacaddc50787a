// `freehoi synth-clips`: synthetic SSv2-style clips with ground truth and the adapters' inputs
// (systems/synth/synthetic_clip.hpp), with the bundled open meshes and photos by default; and
// `freehoi recovery`: how well a reconstructed store recovers that ground truth
// (systems/synth/recovery.hpp).
#pragma once

#include <string>
#include <vector>

#include "systems/synth/recovery.hpp"
#include "systems/synth/synthetic_clip.hpp"

namespace freehoi {

// Empty mesh_files / background_files: open_clip_meshes() and four of OpenCV's sample photos
// (open/images). Returns the video ids.
std::vector<std::string> synth_clips(SyntheticDatasetOptions options);

// The recovery table of `store` against the clips in clips_dir, with the built-in hand
// synth-clips renders.
RecoveryTable recovery(const std::string& store, const std::string& clips_dir);

}  // namespace freehoi
