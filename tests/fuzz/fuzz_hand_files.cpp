// libFuzzer target: the hand adapters' files (systems/recon/hand_files.hpp). The first byte
// picks HaMeR's converted JSON (even) or OpenPose's JSON (odd). Malformed files must throw
// std::exception (std::runtime_error naming the field, or the JSON library's error), never
// crash; what is returned must be finite where the reader promises it.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <string>

#include "systems/recon/hand_files.hpp"
#include "tests/fuzz/fuzz_input_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const bool hamer = data[0] % 2 == 0;
  const std::string path = freehoi::fuzz::write_input("hand.json", data + 1, size - 1);
  try {
    if (hamer) {
      const auto obs = freehoi::read_hamer_file(path, 0);
      if (!(obs.focal_px > 0)) std::abort();  // the reader refuses a non-positive focal length
    } else {
      (void)freehoi::read_openpose_file(path);
    }
  } catch (const std::exception&) {
  }
  return 0;
}
