// A 2-shard sweep through a real single-node Slurm (examples/slurm/): the job array's shards
// and the merge job, compared with the same sweep run whole on this machine. The cluster is
// configured, started and stopped (by PID) by slurm_cluster.sh, everything under a temporary
// folder; it needs root (slurmctld and slurmd run as root, munged as the munge user).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "process.hpp"
#include "sweep_files.hpp"

namespace furrow::testing {
namespace {

const std::string kSource = FURROW_SOURCE_DIR;

int shell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

/// Stops the cluster when the test ends, however it ends.
class SlurmCluster {
 public:
  explicit SlurmCluster(std::string directory) : directory_(std::move(directory)) {}
  ~SlurmCluster() { shell(script() + " stop " + directory_); }
  int start() const {
    return shell("mkdir -p " + directory_ + " && " + script() + " start " + directory_ + " > " +
                 directory_ + "/start.log 2>&1");
  }
  std::string config() const { return directory_ + "/slurm.conf"; }

 private:
  static std::string script() { return kSource + "/tests/integration/sweep/slurm_cluster.sh"; }
  std::string directory_;
};

/// Polls squeue until no job is left; false after `limit_s`.
bool wait_for_jobs(double limit_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (shell("test -z \"$(squeue -h 2>/dev/null)\" && squeue > /dev/null 2>&1") == 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  return false;
}

TEST(SlurmSweep, TwoShardsOfAJobArrayMergeIntoTheWholeSweep) {
  if (geteuid() != 0) {
    GTEST_SKIP() << "needs root: the test starts slurmctld and slurmd as root and munged as the "
                    "munge user";
  }
  const std::string directory = temporary_directory("slurm");
  const std::string sweep = directory + "/tiny.toml";
  write_text_file(sweep, "strategies = [\"" + kSource + "/configs/ekf_pure_pursuit.toml\", \"" +
                             kSource +
                             "/configs/ekf_nmpc.toml\"]\nseeds = [7, 3]\n"
                             "set = [\"run.duration_s=20\"]\n"
                             "[vary]\n\"reference.speed_mps\" = [1.0, 1.2]\n");
  SlurmCluster cluster(directory + "/cluster");
  ASSERT_EQ(cluster.start(), 0) << read_file(directory + "/cluster/start.log");
  setenv("SLURM_CONF", cluster.config().c_str(), 1);
  setenv("FURROW", (std::string(FURROW_BINARY_DIR) + "/bin/furrow").c_str(), 1);

  const std::string out = directory + "/slurm";
  ASSERT_EQ(shell("cd " + directory + " && " + kSource + "/examples/slurm/submit_sweep.sh " +
                  sweep + " " + out + " 2 > submit.log 2>&1"),
            0)
      << read_file(directory + "/submit.log");
  ASSERT_TRUE(wait_for_jobs(240.0))
      << "jobs still queued: " << read_file(directory + "/submit.log");
  ASSERT_EQ(run_furrow({"sweep", sweep, "--out", directory + "/whole"}).exit_code, 0);

  EXPECT_EQ(read_csv_table(out + "/shard-1/runs.csv").rows.size(), 4u);
  EXPECT_EQ(read_csv_table(out + "/shard-2/runs.csv").rows.size(), 4u);
  const CsvTable merged = read_csv_table(out + "/merged/runs.csv");
  ASSERT_EQ(merged.rows.size(), 8u) << read_file(directory + "/submit.log");
  EXPECT_EQ(first_difference(read_csv_table(directory + "/whole/runs.csv"), merged), "");
  EXPECT_EQ(read_file(directory + "/whole/summary.md"), read_file(out + "/merged/summary.md"));
}

}  // namespace
}  // namespace furrow::testing
