// Helpers shared by every test (the engine's and the product's).
#pragma once

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "build_paths.hpp"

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

// A tmpfs of a given size mounted at `dir` (created) for disk-full and read-only tests; needs
// root (or CAP_SYS_ADMIN). ok() is false, with why(), where mounting is not allowed.
class TmpfsMount {
 public:
  TmpfsMount(std::string dir, int size_mb);
  ~TmpfsMount();  // unmounts
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  bool resize(int size_mb);  // mount -o remount,size=...
  bool read_only(bool ro);   // mount -o remount,ro / rw

 private:
  std::string dir_, why_;
  bool ok_ = false;
};

// A directory made once per build of the running test binary and shared by its processes
// (ctest runs every test in a process of its own; under AddressSanitizer some sets take a minute
// to make). It lives under test_cache_dir() as NAME-<binary size>-<binary time>, so a
// rebuilt binary makes a fresh one and older ones are removed. `build` writes into the
// temporary folder it is given, which is then renamed into place: a process running beside
// never sees half a set; when two build at once, the first rename wins and the other's copy
// is dropped. Returns the directory's path.
std::string build_once(const std::string& name,
                       const std::function<void(const std::string&)>& build);

// Runs a command through /bin/sh; returns its exit status; output goes to `output` if given.
int run_command(const std::string& command, std::string* output = nullptr);

// Runs tests/python/SCRIPT with Debian's /usr/bin/python3 (which sees numpy, scipy, h5py)
// and the given arguments; returns its exit status, its output in `output`.
int run_python(const std::string& script, const std::string& args, std::string* output = nullptr);

// Starts args[0] with args (no shell), stdout to /dev/null; returns its pid.
pid_t spawn(const std::vector<std::string>& args);
// Runs args to the end (as spawn); returns its exit status, -1 if it did not exit normally.
int run_and_wait(const std::vector<std::string>& args);
// Polls `ready` until it holds (true) or the child exits or 60 s pass (false when it exited).
bool wait_until(pid_t pid, const std::function<bool()>& ready);
// Files in `dir` whose names end with `suffix` (0 when dir does not exist).
int count_files(const std::string& dir, const std::string& suffix);

}  // namespace freehoi::test
