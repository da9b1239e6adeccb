// The staging directory of a run on SIGINT / SIGTERM (deleted, then the
// process dies of the signal) and stale staging directories of dead
// processes (swept at the next start). Each signal test runs the experiment
// in a forked child, so the test process itself is never signalled.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "experiment/files.h"
#include "experiment/runner.h"
#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;

namespace {

/// An experiment that writes an extra file into its staging directory and
/// then receives `sig` (as from Ctrl-C or `kill`).
Registry signalledRegistry(int sig) {
  Registry r;
  r.add(Experiment{"toy", toySchema(), [sig](const Config& cfg, RunContext& ctx) {
                     toyRun(cfg, ctx);
                     std::ofstream(ctx.filePath("partial.txt")) << "half-written\n";
                     ::raise(sig);
                   },
                   toyTables()});
  return r;
}

/// Runs the signalled experiment in a child; returns its wait status.
int runSignalledChild(const fs::path& config, const fs::path& out_dir, int sig) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::ostringstream log;
    RunOptions o;
    o.config_path = config.string();
    o.out_dir = out_dir.string();
    try {
      runExperiment(o, signalledRegistry(sig), log);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(0);  // not reached: the signal ends the child
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return status;
}

/// The pid of a process that has exited and been reaped.
pid_t deadPid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}
}  // namespace

TEST(StagingDir, TerminationSignalsDeleteTheStagingDirectoryAndEndTheProcess) {
  for (int sig : {SIGINT, SIGTERM}) {
    ScratchDir dir;
    const fs::path results = dir.path() / "results";
    const int status = runSignalledChild(dir.write("toy_run.yaml", toyConfig()), results, sig);
    ASSERT_TRUE(WIFSIGNALED(status)) << "signal " << sig << ": child exited normally with " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), sig);
    EXPECT_EQ(listDir(results), std::vector<std::string>{}) << "signal " << sig;
  }
}

TEST(StagingDir, AnEarlierResultSurvivesASignalledRerun) {
  ScratchDir dir;
  const fs::path results = dir.path() / "results";
  const fs::path config = dir.write("toy_run.yaml", toyConfig());
  std::ostringstream log;
  RunOptions o;
  o.config_path = config.string();
  o.out_dir = results.string();
  runExperiment(o, toyRegistry(), log);
  const std::string before = readTextFile(results / "toy_run" / "metrics.json", "metrics");
  ASSERT_TRUE(WIFSIGNALED(runSignalledChild(config, results, SIGTERM)));
  EXPECT_EQ(listDir(results), std::vector<std::string>{"toy_run"});
  EXPECT_EQ(readTextFile(results / "toy_run" / "metrics.json", "metrics"), before);
}

TEST(StagingDir, StaleDirectoriesOfDeadProcessesAreSweptAtStart) {
  ScratchDir dir;
  const fs::path results = dir.path() / "results";
  const std::string dead = std::to_string(deadPid()), alive = std::to_string(::getppid());
  for (const std::string& name : std::vector<std::string>{".old_run.tmp-" + dead + "-0", ".old_run.tmp-" + dead + "-3-old",
                                  ".other.tmp-" + alive + "-0", ".not_staging"}) {
    fs::create_directories(results / name);
    std::ofstream(results / name / "metrics.json") << "{}\n";
  }
  std::ostringstream log;
  RunOptions o;
  o.config_path = dir.write("toy_run.yaml", toyConfig()).string();
  o.out_dir = results.string();
  runExperiment(o, toyRegistry(), log);
  // The dead process's directories are gone; a live process's and unrelated ones stay.
  EXPECT_EQ(listDir(results), (std::vector<std::string>{".not_staging", ".other.tmp-" + alive + "-0", "toy_run"}));
  EXPECT_NE(log.str().find(".old_run.tmp-" + dead + "-0 (staging directory of a process that is gone)"), std::string::npos)
      << log.str();
  EXPECT_EQ(sweepStaleStagingDirs(results), std::vector<fs::path>{});
}
