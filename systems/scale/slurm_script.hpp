// Slurm scripts for a scaled-out run (--part I/N, engine/part.hpp): an sbatch job array with
// one task a part, a merge job that waits for the whole array, and the two lines that submit
// them. Plain text for a user to read, edit and submit; freehoi does not talk to Slurm.
//
//   DIR/array.sbatch   task i runs `FREEHOI COMMAND ARGS --out OUT.parts/part-i --part i/N`;
//                      a requeued task (preempted, node failure, scontrol requeue) finds its
//                      part store and adds --resume, so finished shards are not redone
//   DIR/merge.sbatch   `FREEHOI merge OUT.parts/part-0 ... part-(N-1) --out OUT` (for
//                      build-dataset: into OUT.unsplit, then `split OUT.unsplit --out OUT`)
//   DIR/submit.sh      sbatch --parsable array.sbatch, then merge.sbatch with
//                      --dependency=afterok:<array job>
#pragma once

#include <string>
#include <vector>

namespace freehoi {

struct SlurmScriptOptions {
  std::string freehoi = "freehoi";   // the binary the tasks run (an absolute path is safest)
  std::vector<std::string> command;  // e.g. {"reconstruct", "CON", "--meshes", "M"}; no --out
  std::string out;                   // the merged store; parts go to OUT.parts/part-I
  int parts = 1;                     // N >= 1: the array's size
  int cpus_per_task = 2;             // --threads of each task
  std::string time_limit = "24:00:00";
  std::string job_name = "freehoi";
  std::string partition;  // "" = the cluster's default
  std::string dir;        // where the scripts (and logs/) go

  template <class Self, class V>
  static void visit(Self& s, V& v) {
    v("freehoi", s.freehoi, "the binary the tasks run (an absolute path is safest)");
    v("command", s.command, "e.g. {\"reconstruct\", \"CON\", \"--meshes\", \"M\"}; no --out");
    v("out", s.out, "the merged store; parts go to OUT.parts/part-I");
    v("parts", s.parts, "N >= 1: the array's size");
    v("cpus_per_task", s.cpus_per_task, "--threads of each task");
    v("time_limit", s.time_limit, "time limit per task");
    v("job_name", s.job_name, "the jobs' name");
    v("partition", s.partition, "\"\" = the cluster's default");
    v("dir", s.dir, "where the scripts (and logs/) go");
  }
};

struct SlurmScripts {
  std::string array_script, merge_script, submit_script;  // paths written
};

// Throws std::invalid_argument for N < 1, an empty command or one that has --out or --part,
// std::runtime_error naming the file that cannot be written.
SlurmScripts write_slurm_scripts(const SlurmScriptOptions& options);

}  // namespace freehoi
