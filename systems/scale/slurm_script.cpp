#include "systems/scale/slurm_script.hpp"

#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace freehoi {

namespace fs = std::filesystem;

namespace {

// Single-quoted for bash: a ' inside becomes '\''.
std::string quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void write_file(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  f.close();
  if (!f) throw std::runtime_error("cannot write " + path);
  ::chmod(path.c_str(), 0755);
}

// The merge job's commands: merge the parts; for build-dataset, into OUT.unsplit, then the
// 4:1 split over all of it (a part's run leaves the split out).
std::string merge_lines(const SlurmScriptOptions& o, const std::string& inputs) {
  const std::string bin = quoted(o.freehoi);
  if (o.command.front() != "build-dataset")
    return "exec " + bin + " merge" + inputs + " --out " + quoted(o.out) + "\n";
  return bin + " merge" + inputs + " --out " + quoted(o.out + ".unsplit") + "\n" + "exec " + bin +
         " split " + quoted(o.out + ".unsplit") + " --out " + quoted(o.out) + " --no-progress\n";
}

}  // namespace

SlurmScripts write_slurm_scripts(const SlurmScriptOptions& o) {
  if (o.parts < 1) throw std::invalid_argument("slurm-script: --parts must be at least 1");
  if (o.command.empty()) throw std::invalid_argument("slurm-script: no freehoi command given");
  for (const auto& a : o.command)
    if (a == "--out" || a == "--part" || a.starts_with("--out=") || a.starts_with("--part="))
      throw std::invalid_argument("slurm-script: leave " + a +
                                  " out of the command: each task gets its own");
  if (o.out.empty())
    throw std::invalid_argument("slurm-script: --store (the merged store) is required");
  const std::string dir = o.dir.empty() ? "." : o.dir;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "logs", ec);
  if (ec) throw std::runtime_error("cannot create " + dir + "/logs: " + ec.message());
  const std::string logs = fs::absolute(fs::path(dir) / "logs").string();
  const std::string parts_dir = o.out + ".parts";
  std::string cmd = quoted(o.freehoi);
  for (const auto& a : o.command) cmd += " " + quoted(a);
  const std::string header_common =
      "#SBATCH --time=" + o.time_limit + "\n" +
      (o.partition.empty() ? "" : "#SBATCH --partition=" + o.partition + "\n");

  SlurmScripts s;
  s.array_script = (fs::path(dir) / "array.sbatch").string();
  write_file(s.array_script,
             "#!/bin/bash\n"
             "# freehoi: one array task per part of " +
                 std::to_string(o.parts) +
                 " (written by `freehoi slurm-script`; edit freely).\n"
                 "#SBATCH --job-name=" +
                 o.job_name +
                 "\n"
                 "#SBATCH --array=0-" +
                 std::to_string(o.parts - 1) +
                 "\n"
                 "#SBATCH --cpus-per-task=" +
                 std::to_string(o.cpus_per_task) + "\n" + header_common +
                 "#SBATCH --requeue\n"
                 "#SBATCH --open-mode=append\n"
                 "#SBATCH --output=" +
                 logs +
                 "/%x-%A_%a.out\n"
                 "set -euo pipefail\n"
                 "I=${SLURM_ARRAY_TASK_ID:?run this with sbatch (a job array)}\n"
                 "PARTS=" +
                 quoted(parts_dir) +
                 "\n"
                 "STORE=\"$PARTS/part-$I\"\n"
                 "mkdir -p \"$PARTS\"\n"
                 "# A requeued task finds its part's store and continues it.\n"
                 "RESUME=()\n"
                 "if [ -e \"$STORE\" ]; then RESUME=(--resume); fi\n"
                 "echo \"freehoi part $I/" +
                 std::to_string(o.parts) +
                 " on $(hostname), restart ${SLURM_RESTART_COUNT:-0}\"\n"
                 "exec " +
                 cmd + " --out \"$STORE\" --part \"$I/" + std::to_string(o.parts) +
                 "\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --no-progress \"${RESUME[@]}\"\n");

  std::string inputs;
  for (int i = 0; i < o.parts; ++i)
    inputs += " " + quoted(parts_dir + "/part-" + std::to_string(i));
  s.merge_script = (fs::path(dir) / "merge.sbatch").string();
  write_file(s.merge_script,
             "#!/bin/bash\n"
             "# freehoi: merges the parts once the whole array has succeeded.\n"
             "#SBATCH --job-name=" +
                 o.job_name +
                 "-merge\n"
                 "#SBATCH --cpus-per-task=1\n" +
                 header_common + "#SBATCH --output=" + logs +
                 "/%x-%j.out\n"
                 "set -euo pipefail\n" + merge_lines(o, inputs));

  s.submit_script = (fs::path(dir) / "submit.sh").string();
  write_file(s.submit_script,
             "#!/bin/bash\n"
             "# Submits the array, then the merge that waits for all of it (afterok).\n"
             "set -euo pipefail\n"
             "cd \"$(dirname \"$0\")\"\n"
             "ARRAY=$(sbatch --parsable array.sbatch)\n"
             "ARRAY=${ARRAY%%;*}\n"
             "MERGE=$(sbatch --parsable --dependency=afterok:$ARRAY merge.sbatch)\n"
             "echo \"array job $ARRAY, merge job ${MERGE%%;*}\"\n");
  return s;
}

}  // namespace freehoi
