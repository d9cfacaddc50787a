// Entity identifiers.
//
// An EntityId is a stable 64-bit number that names one dataset sample (a clip, a mesh) for its
// whole life: it is written to the store and read back unchanged. Ids taken from a source key
// (a file path, a video id) are a hash of that key, so the same input gets the same id in every
// run, whatever the thread count, and a resumed run recognises what it already finished.
#pragma once

#include <cstdint>
#include <string_view>

namespace freehoi {

using EntityId = std::uint64_t;

// Never a valid id (the registry refuses it).
inline constexpr EntityId kNullEntity = ~EntityId{0};

// 64-bit FNV-1a hash of a source key with the top bit cleared, so ids print as positive
// numbers in every language (h5py reads them as uint64, JSON as int53-safe only when small:
// JSON output prints them as decimal strings for that reason).
constexpr EntityId entity_id_from_key(std::string_view key) {
  std::uint64_t h = 14695981039346656037ull;
  for (char c : key) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return h & 0x7fffffffffffffffull;
}

}  // namespace freehoi
