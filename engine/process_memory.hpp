// The process's memory: its peak resident size, and handing the allocator's free pages back.
//
// peak_resident_bytes: the most physical memory the process has held so far (getrusage's
// ru_maxrss, the figure /usr/bin/time -v reports as "Maximum resident set size"), in bytes.
//
// release_free_memory: hands the memory allocator's free pages back to the operating system.
//
// An allocator keeps the pages of freed blocks for reuse: glibc's malloc keeps its heap's free
// top until malloc_trim, and tcmalloc (preloaded for freehoi's libtorch commands, linked into
// their tests and bench, cli/allocator.hpp) returns pages only slowly, so after a streaming
// run's first shards the pages freed by one shard's buffers stay resident beside the next
// shard's. Long store passes call this at each shard boundary (StoreWriter
// after a shard is written, StoreSource on moving to the next shard), which keeps their peak
// resident memory to about one shard's working set. It costs page faults when the memory is
// used again, so it is not called per entity or per step.
//
// Works with whichever allocator the process has: tcmalloc's MallocExtension_ReleaseFreeMemory
// when it is loaded (looked up at run time, so code that links no tcmalloc, the sanitizer
// builds, needs nothing), else glibc's malloc_trim(0).
#pragma once

#include <cstdint>

namespace freehoi {

std::uint64_t peak_resident_bytes();
void release_free_memory();
// Whether tcmalloc serves this process's malloc (its MallocExtension symbols are loaded).
bool tcmalloc_in_use();

}  // namespace freehoi
