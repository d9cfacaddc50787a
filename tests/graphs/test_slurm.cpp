// Scale-out on a real Slurm (Debian's slurm-wlm and munge, started on localhost by the test):
// slurm-script's 3-task array over 6 synthetic clips, one task requeued mid-run, the merge job
// after the array, and the merged store compared with one machine's (same entities, same bytes).
// Skips, saying why, where Slurm cannot start (not installed, not root, daemons failing).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <thread>

#include "components/catalog.hpp"
#include "engine/store/store_reader.hpp"
#include "graphs/construct.hpp"
#include "graphs/reconstruct.hpp"
#include "product_util.hpp"
#include "systems/data/data_dir.hpp"
#include "systems/scale/slurm_script.hpp"
#include "systems/synth/synthetic_clip.hpp"
#include "test_util.hpp"

namespace freehoi {
namespace {

namespace fs = std::filesystem;

std::string sh(const std::string& cmd, int* rc = nullptr) {
  std::string out;
  const int r = test::run_command(cmd + " 2>&1", &out);
  if (rc) *rc = r;
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

bool poll(const std::function<bool()>& ok, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (ok()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  return ok();
}

// A one-node cluster in `dir`; the destructor stops the daemons it started.
class LocalSlurm {
 public:
  explicit LocalSlurm(const std::string& dir) : dir_(dir) {}
  ~LocalSlurm() {
    for (const char* pid : {"slurmd.pid", "slurmctld.pid"})
      sh("kill $(cat " + dir_ + "/" + pid + ") 2>/dev/null; true");
  }
  // "" when it runs, else why not.
  std::string start() {
    for (const char* tool : {"slurmctld", "slurmd", "sbatch", "munged", "munge"}) {
      int rc = 0;
      sh(std::string("command -v ") + tool, &rc);
      if (rc) return std::string(tool) + " is not installed (Debian: slurm-wlm, munge)";
    }
    if (geteuid() != 0) return "not root (slurmd and munged need it)";
    int rc = 0;
    sh("munge -n | unmunge", &rc);
    if (rc) {
      sh("test -s /etc/munge/munge.key || (dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 "
         "count=1 && chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key); "
         "mkdir -p /run/munge && chown munge:munge /run/munge && runuser -u munge -- "
         "/usr/sbin/munged");
      if (!poll([] { return test::run_command("munge -n | unmunge >/dev/null 2>&1") == 0; }, 10))
        return "munged does not start: " + sh("munge -n | unmunge");
    }
    const std::string host = sh("hostname -s");
    conf_ = dir_ + "/slurm.conf";
    std::ofstream(conf_) << "ClusterName=freehoi\nSlurmctldHost=" << host
                         << "\nSlurmUser=root\nAuthType=auth/munge\n"
                            "ProctrackType=proctrack/linuxproc\nTaskPlugin=task/none\n"
                            "SelectType=select/cons_tres\nSelectTypeParameters=CR_Core\n"
                            "JobAcctGatherType=jobacct_gather/none\nMpiDefault=none\n"
                            "ReturnToService=2\nKillWait=5\nMinJobAge=600\n"
                            // A requeued job waits cred_expire seconds before it starts
                            // again (slurm.conf(5)); the default 120 s was most of this
                            // test's time.
                            "AuthInfo=cred_expire=10\n"
                            "StateSaveLocation="
                         << dir_ << "/state\nSlurmdSpoolDir=" << dir_
                         << "/spool\nSlurmctldPidFile=" << dir_
                         << "/slurmctld.pid\nSlurmdPidFile=" << dir_
                         << "/slurmd.pid\nSlurmctldLogFile=" << dir_
                         << "/slurmctld.log\nSlurmdLogFile=" << dir_
                         << "/slurmd.log\nNodeName=" << host
                         << " CPUs=2 State=UNKNOWN\nPartitionName=test Nodes=" << host
                         << " Default=YES MaxTime=INFINITE State=UP\n";
    fs::create_directories(dir_ + "/state");
    fs::create_directories(dir_ + "/spool");
    setenv("SLURM_CONF", conf_.c_str(), 1);
    sh("slurmctld -c && slurmd -c", &rc);  // -c: a clean start, no state of an earlier cluster
    if (rc) return "slurmctld/slurmd do not start: " + sh("tail -5 " + dir_ + "/slurmctld.log");
    if (!poll([] { return sh("sinfo -h -o %t").find("idle") != std::string::npos; }, 30))
      return "the node does not come up: " + sh("sinfo; tail -5 " + dir_ + "/slurmd.log");
    return "";
  }
  // The state of one array task ("JOB_I"), "" once it has left the queue.
  static std::string state(const std::string& task) {
    const std::string all = sh("squeue -h -r -o '%i %T'");  // -r: one line per array task
    const auto at = all.find(task + " ");
    if (at == std::string::npos) return "";
    const auto end = all.find('\n', at);
    return all.substr(at + task.size() + 1,
                      end == std::string::npos ? end : end - at - task.size() - 1);
  }

 private:
  std::string dir_, conf_;
};

TEST(Slurm, ArrayWithARequeuedTaskMergesToTheOneMachineStore) {
  if (FREEHOI_SANITIZED) GTEST_SKIP() << "the Slurm run is checked in the release suite";
  test::TempDir dir;
  LocalSlurm slurm(dir / "slurm");
  fs::create_directories(dir / "slurm");
  if (const std::string why = slurm.start(); !why.empty()) GTEST_SKIP() << "no Slurm: " << why;

  // 6 synthetic clips through construct; reconstruct is what the array runs, in 3 parts.
  SyntheticDatasetOptions syn;
  syn.inputs = input_profile("oracle");  // the exact inputs these figures are for
  syn.clips = 6;
  syn.mesh_files = open_clip_meshes();
  syn.background_files = {data_path("open/images/building.jpg")};
  ASSERT_EQ(test::construct_synthetic_clips(dir, syn), 6u);
  setenv("SOURCE_DATE_EPOCH", "1700000000", 1);  // sbatch passes the environment on
  ReconstructOptions one;
  one.construct_store = dir / "con";
  use_synthetic_clip_adapters(one, syn.out_dir);
  one.store_dir = dir / "one";
  one.run.threads = 2;
  one.run.progress = false;
  reconstruct(one);

  SlurmScriptOptions so;
  so.freehoi = test::freehoi_bin();
  so.command = {"reconstruct", dir / "con",   "--meshes",         one.meshes_dir,
                "--hands",     one.hands_dir, "--keypoints",      one.keypoints_dir,
                "--depth",     one.depth_dir, "--shard-entities", "1"};
  so.out = dir / "merged";
  so.parts = 3;
  so.cpus_per_task = 2;  // on --threads 1 the writer may hold the shards until the end
  so.time_limit = "10:00";
  so.dir = dir / "jobs";
  const SlurmScripts scripts = write_slurm_scripts(so);
  const std::string submitted = sh("bash " + scripts.submit_script);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(submitted, m, std::regex("array job (\\d+), merge job (\\d+)")))
      << submitted;
  const std::string array = m[1], merge = m[2];

  // Requeue task 1 once it has finished a clip (a preemption), while it runs.
  const std::string task = array + "_1", part2 = dir / "merged.parts/part-1";
  std::string seen;
  const bool mid = poll(
      [&] {
        const int shards = test::count_files(part2, ".h5");
        const std::string st = slurm.state(task);
        seen += std::to_string(shards) + ":" + st + " ";
        return shards >= 1 && st == "RUNNING";
      },
      120);
  ASSERT_TRUE(mid) << "task 1 was not seen running: " << seen.substr(0, 2000) << "\n"
                   << sh("squeue -r -h -o '%i %T'");
  ASSERT_EQ(sh("scontrol requeue " + task), "");
  // Everything, the merge last, leaves the queue.
  ASSERT_TRUE(poll([&] { return sh("squeue -h -o %i | wc -l") == "0"; }, 300))
      << sh("squeue; cat " + so.dir + "/logs/*");
  const std::string log2 = sh("cat " + so.dir + "/logs/freehoi-" + array + "_1.out");
  EXPECT_NE(log2.find("restart 1"), std::string::npos) << log2;  // it did run again
  ASSERT_TRUE(fs::exists(so.out)) << sh("cat " + so.dir + "/logs/*");
  unsetenv("SOURCE_DATE_EPOCH");
  EXPECT_EQ(StoreReader(so.out, component_catalog()).entities(), 6u);
  std::string out;
  // The one-machine store is written from code, the parts by the command line: their
  // Provenance says how each was run (the command and its settings), the rest is the same.
  EXPECT_EQ(
      test::run_python(
          "compare_entities.py",
          so.out + " " + one.store_dir + " --skip Provenance/command,Provenance/settings", &out),
      0)
      << out;
}

}  // namespace
}  // namespace freehoi
