#include "engine/process_memory.hpp"

#include <dlfcn.h>
#include <malloc.h>
#include <sys/resource.h>

namespace freehoi {

std::uint64_t peak_resident_bytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
  return static_cast<std::uint64_t>(usage.ru_maxrss) * 1024;  // Linux gives kibibytes
}

void release_free_memory() {
  using Release = void (*)();
  static const Release tcmalloc_release =
      reinterpret_cast<Release>(dlsym(RTLD_DEFAULT, "MallocExtension_ReleaseFreeMemory"));
  if (tcmalloc_release)
    tcmalloc_release();
  else
    malloc_trim(0);
}

}  // namespace freehoi
