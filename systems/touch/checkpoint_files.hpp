// A training run's checkpoint directory (RUN/checkpoints/step-N): model.pt, optimizer.pt,
// rng.pt and state.json. When a checkpoint is written, state.json records each .pt file's
// SHA-256 ("sha256": {"model.pt": "<64 hex digits>", ...}); every load verifies the file first,
// so a corrupt checkpoint is an error naming the file, never weights read silently from
// flipped bytes (libtorch's reader does not check its archive's CRCs).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace freehoi {

// {file: sha256} of `files` in `dir`, for state.json's "sha256".
nlohmann::json checkpoint_checksums(const std::filesystem::path& dir,
                                    const std::vector<std::string>& files);

// Checks dir/file against the checksum dir/state.json records for it. Throws
// std::runtime_error("WHO: PATH ...") when the file is missing, unreadable or differs, or
// state.json is unreadable. A checkpoint written before checksums were recorded is loaded
// with a warning on stderr.
void verify_checkpoint_file(const std::filesystem::path& dir, const std::string& file,
                            const std::string& who);

}  // namespace freehoi
