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

void run_on_chosen_allocator(int argc, char** argv, const std::string& program) {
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
  const char* command = argc > 1 ? argv[1] : "freehoi";
  const bool other = program != "/proc/self/exe";
  const bool preload = want == Allocator::kTcmalloc && (other || !tcmalloc_in_use());
  if (!other && !preload) return;
  const char* before = std::getenv("LD_PRELOAD");
#ifdef FREEHOI_TCMALLOC_PATH
  if (preload && saved && !other) {  // preloaded, and still not in use: do not loop
    std::fprintf(stderr, "freehoi %s: warning: %s did not load; running on glibc's malloc\n",
                 command, FREEHOI_TCMALLOC_PATH);
    return;
  }
  if (preload) {
    const std::string value =
        std::string(FREEHOI_TCMALLOC_PATH) + (before && *before ? std::string(":") + before : "");
    setenv(kSavedPreload, before ? before : "", 1);
    setenv("LD_PRELOAD", value.c_str(), 1);
  }
#else
  if (!other) {  // (another program says so itself)
    std::fprintf(stderr, "freehoi %s: warning: built without tcmalloc; running on glibc's malloc\n",
                 command);
    return;
  }
#endif
  execv(program.c_str(), argv);
  const int error = errno;
  if (before)
    setenv("LD_PRELOAD", before, 1);
  else
    unsetenv("LD_PRELOAD");
  unsetenv(kSavedPreload);
  if (other) {
    std::fprintf(stderr,
                 "freehoi %s: cannot run %s (%s): freehoi links no libtorch and runs train and "
                 "generate there (cli/libtorch_process.hpp)\n",
                 command, program.c_str(), std::strerror(error));
    std::exit(127);
  }
  std::fprintf(stderr,
               "freehoi %s: warning: could not run again with tcmalloc (%s); running on "
               "glibc's malloc\n",
               command, std::strerror(error));
}

}  // namespace freehoi
