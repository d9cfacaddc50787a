// For fuzz targets whose reader takes a path: writes the input to a file of this process's own
// scratch directory (under $TMPDIR, removed at exit) and returns its path.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace freehoi::fuzz {

// The scratch directory, created on first use.
const std::string& scratch_dir();

// Writes `size` bytes to scratch_dir()/name (replacing it) and returns the path.
std::string write_input(const std::string& name, const std::uint8_t* data, std::size_t size);

}  // namespace freehoi::fuzz
