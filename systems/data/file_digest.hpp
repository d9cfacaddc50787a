// SHA-256 of a file, as `sha256sum` prints it (64 lower-case hex digits), with OpenSSL's
// libcrypto. Used where a file's own format does not protect its bytes: libtorch writes
// checkpoints as zip archives with per-entry CRCs but never checks them on load, so flipped
// bytes in model.pt would load silently.
#pragma once

#include <string>

namespace freehoi {

// Throws std::runtime_error naming the file when it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace freehoi
