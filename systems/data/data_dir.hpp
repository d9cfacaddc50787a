// Where freehoi's data files live, so the binary runs from any directory: the action-group
// table (action_groups.json) and the open data scripts/fetch-data gathers (open/hand,
// open/meshes, open/images) and the shipped models (models/). The data root is, first found:
//   1. $FREEHOI_DATA_DIR;
//   2. <the executable's directory>/../share/freehoi (what `cmake --install` lays out);
//   3. the source tree's data/ (a binary run from its build tree).
#pragma once

#include <string>

namespace freehoi {

// The data root (an existing directory), or throws std::runtime_error naming where it looked.
const std::string& data_dir();
// data_dir()/relative; throws std::runtime_error naming the path when the file is missing.
std::string data_path(const std::string& relative);

// A `generate --model` argument: the directory as given when it exists; else a model shipped
// with freehoi, by name: data_dir()/models/NAME (installed: P/share/freehoi/models/NAME), or
// the source tree's models/NAME beside its data/. Throws std::runtime_error naming both places
// when neither exists.
std::string model_run_dir(const std::string& given);

}  // namespace freehoi
