#include "test_util.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <thread>
#include <vector>

extern char** environ;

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

std::string build_once(const std::string& name,
                       const std::function<void(const std::string&)>& build) {
  namespace fs = std::filesystem;
  const fs::path exe = fs::read_symlink("/proc/self/exe");
  const auto stamp = fs::last_write_time(exe).time_since_epoch().count();
  const fs::path root = test_cache_dir();
  const std::string prefix = name + "-";
  const fs::path dir =
      root / (prefix + std::to_string(fs::file_size(exe)) + "-" + std::to_string(stamp));
  if (fs::exists(dir)) return dir.string();
  fs::create_directories(root);
  const fs::path tmp = dir.string() + ".tmp" + std::to_string(::getpid());
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  build(tmp.string());
  std::error_code taken;
  fs::rename(tmp, dir, taken);  // fails when another process renamed its set first
  if (taken) fs::remove_all(tmp);
  for (const auto& old : fs::directory_iterator(root)) {  // sets of earlier builds
    const std::string f = old.path().filename().string();
    if (f.rfind(prefix, 0) == 0 && old.path() != dir && f.find(".tmp") == std::string::npos)
      fs::remove_all(old.path(), taken);
  }
  return dir.string();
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
  return run_command(
      test::python() + " " + test::source_dir() + "/tests/python/" + script + " " + args, output);
}

pid_t spawn(const std::vector<std::string>& args) {
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + args[0]);
  return pid;
}

int run_and_wait(const std::vector<std::string>& args) {
  const pid_t pid = spawn(args);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool wait_until(pid_t pid, const std::function<bool()>& ready) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < until) {
    if (ready()) return true;
    int status;
    if (waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  return true;
}

int count_files(const std::string& dir, const std::string& suffix) {
  int n = 0;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  for (auto& e : std::filesystem::directory_iterator(dir, ec))
    n += e.path().filename().string().ends_with(suffix);
  return n;
}

}  // namespace freehoi::test
