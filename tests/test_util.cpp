#include "test_util.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace freehoi::test {

TempDir::TempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string tmpl = std::string(base ? base : "/tmp") + "/freehoi-test-XXXXXX";
  if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
  path_ = tmpl;
}
TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

int run_command(const std::string& command, std::string* output) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  std::array<char, 4096> buf;
  std::string out;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  const int status = pclose(pipe);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TmpfsMount::TmpfsMount(std::string dir, int size_mb) : dir_(std::move(dir)) {
  std::filesystem::create_directories(dir_);
  std::string out;
  const int rc = run_command(
      "mount -t tmpfs -o size=" + std::to_string(size_mb) + "m tmpfs '" + dir_ + "'", &out);
  ok_ = rc == 0;
  if (!ok_) why_ = "cannot mount a tmpfs here (needs root or CAP_SYS_ADMIN): " + out;
}
TmpfsMount::~TmpfsMount() {
  if (ok_) run_command("umount -l '" + dir_ + "'");
}
bool TmpfsMount::resize(int size_mb) {
  return run_command("mount -o remount,size=" + std::to_string(size_mb) + "m '" + dir_ + "'") == 0;
}
bool TmpfsMount::read_only(bool ro) {
  return run_command(std::string("mount -o remount,") + (ro ? "ro" : "rw") + " '" + dir_ + "'") ==
         0;
}

int run_python(const std::string& script, const std::string& args, std::string* output) {
  return run_command(std::string(FREEHOI_PYTHON) + " " + FREEHOI_SOURCE_DIR + "/tests/python/" +
                         script + " " + args,
                     output);
}

}  // namespace freehoi::test
