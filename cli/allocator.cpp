#include "cli/allocator.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "graphs/command_support.hpp"

namespace freehoi {

namespace {

// Set for the second run: LD_PRELOAD as it was before (possibly empty), to put back.
constexpr const char* kSavedPreload = "FREEHOI_SAVED_LD_PRELOAD";

}  // namespace

Allocator allocator_for_command(std::string_view command, const char* override_value) {
  if (override_value && *override_value) {
    const std::string_view v = override_value;
    if (v == "glibc") return Allocator::kGlibc;
    if (v == "tcmalloc") return Allocator::kTcmalloc;
    throw std::invalid_argument("FREEHOI_ALLOCATOR is '" + std::string(v) +
                                "': give glibc or tcmalloc");
  }
  // The commands that run libtorch (systems/touch).
  return command == "train" || command == "generate" ? Allocator::kTcmalloc : Allocator::kGlibc;
}

const char* allocator_in_use() { return tcmalloc_in_use() ? "tcmalloc" : "glibc"; }

void run_on_chosen_allocator(int argc, char** argv) {
  const char* saved = std::getenv(kSavedPreload);
  if (saved) {  // the second run: put the environment back for what this process starts
    if (*saved)
      setenv("LD_PRELOAD", saved, 1);
    else
      unsetenv("LD_PRELOAD");
    unsetenv(kSavedPreload);
  }
  Allocator want = Allocator::kGlibc;
  try {
    want = allocator_for_command(argc > 1 ? argv[1] : "", std::getenv("FREEHOI_ALLOCATOR"));
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "freehoi: %s\n", e.what());
    std::exit(2);
  }
  if (want != Allocator::kTcmalloc || tcmalloc_in_use()) return;
  const char* command = argc > 1 ? argv[1] : "freehoi";
#ifdef FREEHOI_TCMALLOC_PATH
  if (saved) {  // preloaded, and still not in use: do not loop
    std::fprintf(stderr, "freehoi %s: warning: %s did not load; running on glibc's malloc\n",
                 command, FREEHOI_TCMALLOC_PATH);
    return;
  }
  const char* before = std::getenv("LD_PRELOAD");
  const std::string preload =
      std::string(FREEHOI_TCMALLOC_PATH) + (before && *before ? std::string(":") + before : "");
  setenv(kSavedPreload, before ? before : "", 1);
  setenv("LD_PRELOAD", preload.c_str(), 1);
  execv("/proc/self/exe", argv);
  const int error = errno;
  if (before)
    setenv("LD_PRELOAD", before, 1);
  else
    unsetenv("LD_PRELOAD");
  unsetenv(kSavedPreload);
  std::fprintf(stderr,
               "freehoi %s: warning: could not run again with tcmalloc (%s); running on "
               "glibc's malloc\n",
               command, std::strerror(error));
#else
  std::fprintf(stderr, "freehoi %s: warning: built without tcmalloc; running on glibc's malloc\n",
               command);
#endif
}

}  // namespace freehoi
