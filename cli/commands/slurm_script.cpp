// freehoi slurm-script --parts N --store OUT -- COMMAND...: sbatch scripts for a run in parts.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "cli/command.hpp"
#include "graphs/slurm.hpp"

namespace freehoi {
namespace {

class SlurmScript : public Command {
 public:
  std::string name() const override { return "slurm-script"; }
  std::string help() const override {
    return "write sbatch scripts for a run in N parts: a job array (one task a part, --resume "
           "on requeue), a merge job after it, and submit.sh; then edit them and run submit.sh";
  }
  void add_flags(CLI::App& c) override {
    require(c.add_option("--parts", o_.parts, "N: array tasks (parts)"));
    require(c.add_option("--store", o_.out, "the merged store the merge job writes"));
    c.add_option("--dir", o_.dir, "where the scripts go");
    c.add_option("--cpus", o_.cpus_per_task, "CPUs (and --threads) per task");
    c.add_option("--time", o_.time_limit, "time limit per task");
    c.add_option("--job-name", o_.job_name, "the jobs' name");
    c.add_option("--partition", o_.partition, "Slurm partition (\"\": the cluster's)");
    c.add_option("--freehoi", o_.freehoi, "the freehoi binary the tasks run (default: this one)");
    require(c.add_option("COMMAND", o_.command,
                         "after --: the freehoi command and its arguments, without --out and "
                         "--part (e.g. -- reconstruct CON --meshes M --hands H)"));
  }
  int run() override {
    if (o_.dir.empty()) o_.dir = ".";
    const SlurmScripts w = slurm_scripts(o_);
    std::printf("wrote %s, %s and %s\nsubmit with: bash %s\n", w.array_script.c_str(),
                w.merge_script.c_str(), w.submit_script.c_str(), w.submit_script.c_str());
    return 0;
  }

 private:
  SlurmScriptOptions o_;
};

}  // namespace

std::unique_ptr<Command> make_slurm_script_command() { return std::make_unique<SlurmScript>(); }

}  // namespace freehoi
