// The flags of RunSettings (engine/run_settings.hpp), parsed once for every command:
//   --threads N  --no-progress  --resume  --part I/N  --max-in-flight N
//   --shard-entities N  --shard-mib M  --deflate L
// A command names the ones that apply to it.
#pragma once

namespace CLI {
class App;
}

namespace freehoi {

struct RunSettings;

enum RunFlag : unsigned {
  kThreadsFlag = 1,
  kProgressFlag = 2,
  kResumeFlag = 4,
  kPartFlag = 8,
  kInFlightFlag = 16,
  kShardFlags = 32,  // --shard-entities, --shard-mib
  kDeflateFlag = 64,
  kRunFlags = kThreadsFlag | kProgressFlag,
  kStoreFlags = kRunFlags | kResumeFlag | kPartFlag | kInFlightFlag | kShardFlags,
};

// `resume_help`: what --resume continues, in the command's words.
void add_run_flags(CLI::App& cmd, RunSettings& run, unsigned flags,
                   const char* resume_help = "continue the output store: skip what it holds");

}  // namespace freehoi
