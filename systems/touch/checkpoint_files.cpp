#include "systems/touch/checkpoint_files.hpp"

#include <fstream>
#include <iostream>
#include <stdexcept>

#include "systems/data/file_digest.hpp"

namespace freehoi {

namespace fs = std::filesystem;

nlohmann::json checkpoint_checksums(const fs::path& dir, const std::vector<std::string>& files) {
  nlohmann::json sums = nlohmann::json::object();
  for (const std::string& f : files) sums[f] = sha256_file((dir / f).string());
  return sums;
}

void verify_checkpoint_file(const fs::path& dir, const std::string& file, const std::string& who) {
  const fs::path path = dir / file, state_path = dir / "state.json";
  if (!fs::exists(path)) throw std::runtime_error(who + ": " + path.string() + " is missing");
  std::ifstream in(state_path);
  if (!in) throw std::runtime_error(who + ": " + state_path.string() + " is missing");
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(who + ": " + state_path.string() + " is not valid JSON: " + e.what());
  }
  const auto sums = state.find("sha256");
  if (sums == state.end() || !sums->is_object() || !sums->contains(file)) {
    std::cerr << who << ": warning: " << state_path.string() << " records no checksum of " << file
              << " (a checkpoint from before checksums were kept): loaded unverified\n";
    return;
  }
  const std::string want = (*sums)[file].is_string() ? (*sums)[file].get<std::string>() : "";
  const std::string have = sha256_file(path.string());
  if (have != want)
    throw std::runtime_error(who + ": " + path.string() + " is corrupt: its SHA-256 is " + have +
                             ", not the " + want + " recorded in state.json when it was written");
}

}  // namespace freehoi
