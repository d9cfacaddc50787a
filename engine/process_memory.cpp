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

namespace {
using Release = void (*)();
Release tcmalloc_release() {
  static const Release f =
      reinterpret_cast<Release>(dlsym(RTLD_DEFAULT, "MallocExtension_ReleaseFreeMemory"));
  return f;
}
}  // namespace

bool tcmalloc_in_use() { return tcmalloc_release() != nullptr; }

void release_free_memory() {
  if (const Release f = tcmalloc_release())
    f();
  else
    malloc_trim(0);
}

}  // namespace freehoi
