// Which memory allocator a freehoi command runs on.
//
// glibc's malloc serves every command but `train` and `generate`. It hands the memory of large
// freed blocks back to the system (mmap'd blocks at free; the heap's free top at malloc_trim,
// which a streaming run calls at each shard boundary, engine/process_memory.hpp), so a long
// run's peak resident memory does not grow with its length. bench/recon-memory,
// `build-dataset` on 1000 against 100 synthetic clips, same binary: glibc 342 / 335 MiB (1.02),
// tcmalloc 386 / 361 MiB (1.07; its page heap grew in steps late in the run while it held
// tens of MiB of free pages, docs/reconstruction.md).
//
// `train` and `generate` run libtorch, which has no caching allocator on the CPU: each op's
// result is a fresh malloc, and glibc serves the large ones (tens of MB) with mmap, so every
// step page-faults and zeroes them anew. On tcmalloc a diffusion training step at the paper's
// sizes took 11.2 s against 28 s on glibc (docs/touch.md). For those two commands freehoi runs
// freehoi-touch (cli/libtorch_process.hpp), or freehoi-touch itself again, with tcmalloc
// preloaded: LD_PRELOAD names the library CMake found (FREEHOI_TCMALLOC_PATH) before anything
// else in the process has run. Once it is
// loaded, LD_PRELOAD is set back to what it was, so processes the command starts (Python,
// sbatch) do not inherit it.
//
// FREEHOI_ALLOCATOR=glibc or =tcmalloc in the environment overrides the choice for any
// command. A build without tcmalloc (not installed, or a sanitizer build with its own
// allocator) runs everything on the allocator it has.
#pragma once

#include <string>
#include <string_view>

namespace freehoi {

enum class Allocator { kGlibc, kTcmalloc };

// The allocator `command` (freehoi's first argument, e.g. "build-dataset") should run on.
// `override_value`: FREEHOI_ALLOCATOR's value, or nullptr when unset. Throws
// std::invalid_argument for a value other than "glibc" or "tcmalloc".
Allocator allocator_for_command(std::string_view command, const char* override_value);

// "tcmalloc" or "glibc": what serves this process's malloc (engine/process_memory.hpp).
const char* allocator_in_use();

// Call first in main, with `program` the executable that runs argv's command
// (cli/libtorch_process.hpp): "/proc/self/exe", or freehoi-touch for train and generate in
// freehoi. Runs `program` with argv (does not return on success) when it is another
// executable, or when the command wants tcmalloc and it is not loaded (then with it
// preloaded). When it is loaded through that preload, restores LD_PRELOAD. Prints a warning
// and returns when the library cannot be preloaded (not built with it, exec failed); the
// command then runs on glibc. Exits with status 127 when another `program` cannot be run.
void run_on_chosen_allocator(int argc, char** argv, const std::string& program = "/proc/self/exe");

}  // namespace freehoi
