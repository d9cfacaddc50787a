// What the tests know of the build: the binary under test, the source and build trees, Python.
// The paths are compiled into build_paths.cpp alone (tests/CMakeLists.txt defines them on that
// file): a path in every test unit's flags would make a second clone's units miss the compiler
// cache, which hashes -D values as they are.
#pragma once

#include <string>

namespace freehoi::test {

const std::string& freehoi_bin();      // the freehoi executable ("" in the engine's tests)
const std::string& source_dir();       // the source tree
const std::string& build_dir();        // the build tree ("" in the engine's tests)
const std::string& python();           // Debian's Python, which sees numpy, scipy and h5py
const std::string& test_cache_dir();   // where build_once keeps its sets
const std::string& open_data_dir();    // source_dir()/data/open/, with the slash
const std::string& right_hand_file();  // the bundled right hand (open_data_dir()/hand/right.glb)

}  // namespace freehoi::test
