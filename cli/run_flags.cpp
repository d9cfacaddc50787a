#include "cli/run_flags.hpp"

#include <CLI/CLI.hpp>

#include "graphs/command_support.hpp"

namespace freehoi {

void add_run_flags(CLI::App& cmd, RunSettings& run, unsigned flags, const char* resume_help) {
  if (flags & kThreadsFlag)
    cmd.add_option("--threads", run.threads, "worker threads; 0 = all cores");
  if (flags & kProgressFlag) cmd.add_flag("!--no-progress", run.progress, "no progress line");
  if (flags & kResumeFlag) cmd.add_flag("--resume", run.resume, resume_help);
  if (flags & kPartFlag)
    cmd.add_option_function<std::string>(
           "--part",
           [&run](const std::string& text) {
             try {
               run.part = parse_part(text);
             } catch (const std::invalid_argument& e) {
               throw CLI::ValidationError(e.what());
             }
           },
           "I/N: only the entities of part I of N (0 <= I < N, by a hash of the source key), "
           "for N array tasks that each write their own store; join them with merge")
        ->type_name("I/N");
  if (flags & kInFlightFlag)
    cmd.add_option("--max-in-flight", run.max_in_flight,
                   "entities in memory at once; 0 = 4 x threads");
  if (flags & kShardFlags) {
    cmd.add_option("--shard-entities", run.write.shard_entities, "entities per shard");
    cmd.add_option_function<double>(
           "--shard-mib",
           [&run](double mib) {
             run.write.shard_bytes = static_cast<std::size_t>(mib * (1 << 20));
           },
           "a shard also closes at this many MiB of column data (default " +
               std::to_string(run.write.shard_bytes >> 20) +
               "); the writer holds two shards' buffers, one filling and one being written")
        ->check(CLI::PositiveNumber);
  }
  if (flags & kDeflateFlag)
    cmd.add_option("--deflate", run.write.deflate_level, "zlib level 1-9, 0 = uncompressed");
}

}  // namespace freehoi
