#include "graphs/slurm.hpp"

#include <filesystem>

namespace freehoi {

SlurmScripts slurm_scripts(SlurmScriptOptions o) {
  if (o.freehoi.empty() || o.freehoi == "freehoi") {
    std::error_code ec;
    const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) o.freehoi = self.string();
  }
  return write_slurm_scripts(o);
}

}  // namespace freehoi
