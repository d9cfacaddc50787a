// Helpers shared by the tests.
#pragma once

#include <cstdint>
#include <string>

#include "engine/entity_record.hpp"

namespace freehoi::test {

// A fresh directory under $TMPDIR (or /tmp), removed with everything in it on destruction.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Gives `e` every catalog component, with sizes and values that depend on `seed` (so entities
// differ) and cover every field kind: empty and non-empty ragged rows, strings with non-ASCII
// bytes, string lists with empty strings.
void fill_every_component(EntityRecord& e, std::uint64_t seed);

// Runs a command through /bin/sh; returns its exit status; output goes to `output` if given.
int run_command(const std::string& command, std::string* output = nullptr);

// Runs tests/python/SCRIPT with Debian's /usr/bin/python3 (which sees numpy, scipy, h5py)
// and the given arguments; returns its exit status, its output in `output`.
int run_python(const std::string& script, const std::string& args, std::string* output = nullptr);

// A closed triangle mesh of a sphere (icosahedron subdivided `levels` times), radius in m,
// written as an OBJ file.
void write_sphere_obj(const std::string& path, double radius_m, int levels);

}  // namespace freehoi::test
