#include "build_paths.hpp"

#ifndef FREEHOI_BIN
#define FREEHOI_BIN ""  // the engine's tests run no binary
#endif
#ifndef FREEHOI_BUILD_DIR
#define FREEHOI_BUILD_DIR ""
#endif

namespace freehoi::test {

// Function-local statics: safe to call from other units' static initialisers.
const std::string& freehoi_bin() {
  static const std::string path = FREEHOI_BIN;
  return path;
}
const std::string& source_dir() {
  static const std::string path = FREEHOI_SOURCE_DIR;
  return path;
}
const std::string& build_dir() {
  static const std::string path = FREEHOI_BUILD_DIR;
  return path;
}
const std::string& python() {
  static const std::string path = FREEHOI_PYTHON;
  return path;
}
const std::string& test_cache_dir() {
  static const std::string path = FREEHOI_TEST_CACHE_DIR;
  return path;
}

const std::string& open_data_dir() {
  static const std::string path = source_dir() + "/data/open/";
  return path;
}
const std::string& right_hand_file() {
  static const std::string path = open_data_dir() + "hand/right.glb";
  return path;
}

}  // namespace freehoi::test
