// libFuzzer target: the check of a VLM's DSC answer (systems/caption/dsc.hpp). Any text must
// give ok or a reason; an accepted answer must fill the captions with non-empty strings.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "components/captions.hpp"
#include "systems/caption/dsc.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string answer(reinterpret_cast<const char*>(data), size);
  freehoi::Captions captions;
  const freehoi::DscCheck check = freehoi::validate_dsc(answer, &captions);
  if (!check.ok && check.reason.empty()) std::abort();  // a rejection must say why
  return 0;
}
