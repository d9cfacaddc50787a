#include "cli/libtorch_process.hpp"

#include <filesystem>
#include <system_error>

namespace freehoi {

bool command_needs_libtorch(std::string_view command) {
  return command == "train" || command == "generate";
}

std::string libtorch_program() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  return (error ? std::filesystem::path(".") : self.parent_path()) / "freehoi-touch";
}

std::string program_for_command(std::string_view command) {
  return command_needs_libtorch(command) && !has_libtorch() ? libtorch_program() : "/proc/self/exe";
}

}  // namespace freehoi
