#include "systems/data/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <stdexcept>

namespace freehoi {

namespace fs = std::filesystem;

const std::string& data_dir() {
  static const std::string dir = [] {
    std::string tried;
    auto usable = [&](const fs::path& p) {
      std::error_code ec;
      tried += (tried.empty() ? "" : ", ") + p.string();
      return fs::exists(p / "action_groups.json", ec);
    };
    if (const char* env = std::getenv("FREEHOI_DATA_DIR")) {
      if (usable(env)) return std::string(env);
      throw std::runtime_error(std::string("FREEHOI_DATA_DIR=") + env +
                               " holds no action_groups.json (not a freehoi data directory)");
    }
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path installed = exe.parent_path().parent_path() / "share" / "freehoi";
      if (usable(installed)) return installed.string();
    }
    if (usable(FREEHOI_SOURCE_DATA_DIR)) return std::string(FREEHOI_SOURCE_DATA_DIR);
    throw std::runtime_error("no freehoi data directory found (looked in " + tried +
                             "); set FREEHOI_DATA_DIR");
  }();
  return dir;
}

std::string data_path(const std::string& relative) {
  const fs::path p = fs::path(data_dir()) / relative;
  std::error_code ec;
  if (!fs::exists(p, ec))
    throw std::runtime_error(
        p.string() + " is missing" +
        (relative.starts_with("open/") ? " (scripts/fetch-data gathers the open data)" : ""));
  return p.string();
}

std::string model_run_dir(const std::string& given) {
  std::error_code ec;
  if (given.empty() || fs::is_directory(given, ec)) return given;
  const fs::path shipped[] = {fs::path(data_dir()) / "models" / given,
                              fs::path(data_dir()).parent_path() / "models" / given};
  for (const fs::path& p : shipped)
    if (given.find('/') == std::string::npos && fs::exists(p / "config.json", ec))
      return p.string();
  throw std::runtime_error("model " + given + ": no such run directory, nor a model shipped as " +
                           shipped[0].string() + " or " + shipped[1].string());
}

}  // namespace freehoi
