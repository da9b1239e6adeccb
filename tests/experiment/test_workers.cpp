// Worker processes and termination signals (worker_pool.h, files.h): a
// worker's SIGTERM must not delete its parent's staging directory (only its
// own sub-run fails, with the reason), and the workers must die with their
// parent. Each test that signals a parent runs it in a forked child, so the
// test process itself is never signalled.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "experiment/files.h"
#include "experiment/runner.h"
#include "experiment/worker_pool.h"
#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;

namespace {

/// A test-only kind: the toy experiment plus three sub-runs on two workers,
/// of which sub-run 1's worker receives SIGTERM (as from `kill <worker pid>`).
Registry workerSignalRegistry() {
  Registry r;
  r.add(Experiment{"toy", toySchema(), [](const Config& cfg, RunContext& ctx) {
                     toyRun(cfg, ctx);
                     const auto outcomes = runTasks(3, 2, [](int i) -> std::string {
                       if (i == 1) ::raise(SIGTERM);
                       return "1";
                     });
                     for (int i = 0; i < 3; ++i) {
                       const std::string name = "workers.subrun" + std::to_string(i);
                       if (outcomes[i].ok) ctx.metric(name, std::stod(outcomes[i].output));
                       else ctx.fail(name, outcomes[i].error);
                     }
                   },
                   toyTables()});
  return r;
}

/// True once `pid` has exited (gone, or a zombie of whoever reaps orphans).
bool exited(pid_t pid) {
  if (::kill(pid, 0) != 0) return errno == ESRCH;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const auto paren = line.rfind(')');
  return paren == std::string::npos || paren + 2 >= line.size() || line[paren + 2] == 'Z' || line[paren + 2] == 'X';
}

}  // namespace

// Before the fix the worker ran the parent's cleanup handler: it deleted the
// parent's staging directory and the run failed at the end ("cannot write").
TEST(Workers, AWorkersSigtermLeavesTheParentsRunAndFailsOnlyItsSubRun) {
  ScratchDir dir;
  const fs::path results = dir.path() / "results";
  std::ostringstream log;
  RunOptions o;
  o.config_path = dir.write("toy_run.yaml", toyConfig()).string();
  o.out_dir = results.string();
  const RunSummary s = runExperiment(o, workerSignalRegistry(), log);
  EXPECT_EQ(s.results_dir, results / "toy_run");
  const auto metrics = readJsonFile(results / "toy_run" / "metrics.json", "metrics");
  EXPECT_EQ(metrics.at("workers.subrun0").get<double>(), 1.0);
  EXPECT_EQ(metrics.at("workers.subrun2").get<double>(), 1.0);
  EXPECT_FALSE(metrics.contains("workers.subrun1"));
  const std::string failures = readTextFile(results / "toy_run" / "failures.json", "failures");
  EXPECT_NE(failures.find("workers.subrun1"), std::string::npos) << failures;
  EXPECT_NE(failures.find("killed by signal 15 (Terminated) before its sub-run finished"), std::string::npos) << failures;
}

// A parent killed by SIGTERM (its handler kills the workers) or by SIGKILL
// (PR_SET_PDEATHSIG) takes its workers with it; before, they kept solving.
// The 30 s allowance is for a loaded machine; the workers would sleep 600 s.
TEST(Workers, DieWithTheirParent) {
  for (int sig : {SIGTERM, SIGKILL}) {
    ScratchDir dir;
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t parent = ::fork();
    ASSERT_GE(parent, 0);
    if (parent == 0) {  // the run's process: a staging directory and two sleeping workers
      ::close(fds[0]);
      StagingDir staging(dir.path(), "run");
      runTasks(2, 2, [&](int) -> std::string {
        const pid_t me = ::getpid();
        if (::write(fds[1], &me, sizeof me) != sizeof me) ::_exit(5);
        ::sleep(600);
        return "";
      });
      ::_exit(0);
    }
    ::close(fds[1]);
    pid_t workers[2] = {0, 0};
    for (pid_t& w : workers) ASSERT_EQ(::read(fds[0], &w, sizeof w), static_cast<ssize_t>(sizeof w)) << "signal " << sig;
    ::close(fds[0]);
    ASSERT_EQ(::kill(parent, sig), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(parent, &status, 0), parent);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ", status " << status;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (pid_t w : workers) {
      while (!exited(w) && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      EXPECT_TRUE(exited(w)) << "signal " << sig << ": worker " << w << " still runs after its parent died";
      if (!exited(w)) ::kill(w, SIGKILL);  // do not leave it behind
    }
    if (sig == SIGTERM) {  // the handler still cleans up
      EXPECT_EQ(listDir(dir.path()), std::vector<std::string>{});
    }
  }
}
