#pragma once
// Independent sub-runs (e.g. seeds × methods of an experiment) on worker
// processes: task(i) for i = 0 … n − 1, at most `workers` at a time, each in
// a child process made by fork() (so solvers that are not thread-safe, and
// their CPU time, stay apart). A task returns its result as text (e.g. JSON);
// the results come back in task order, so what the caller makes of them
// cannot depend on the worker count or on which task finished first, as
// long as each task is seeded by its index and not by shared state.
//
// workers <= 1 runs every task in this process, in order (no fork).
// A task that throws, or a child that dies (signal, nonzero exit), gives an
// outcome with ok = false and the reason; the other tasks still run.
//
// Signals: a worker does not inherit the parent's termination handlers (a
// worker's SIGTERM must not delete the parent's staging directory,
// files.h): it restores the default action of SIGINT, SIGTERM and SIGHUP.
// A worker dies with its parent: PR_SET_PDEATHSIG (SIGKILL) covers every
// death of the parent, SIGKILL included, and the parent's own termination
// handler calls killWorkers().
#include <functional>
#include <string>
#include <vector>

namespace dircon::experiment {

struct TaskOutcome {
  bool ok = false;
  std::string output;  ///< what task(i) returned (ok)
  std::string error;   ///< why not (exception text, exit status or signal)
  /// The worker died (a signal, an exit without a result) instead of the
  /// task returning or throwing: not the sub-run's own outcome, so a
  /// resumable campaign (campaign.h) does not store it and computes it again.
  bool worker_died = false;
};

/// Called in the parent after each finished task: (index, its outcome,
/// tasks done so far).
using TaskProgress = std::function<void(int index, const TaskOutcome& outcome, int done)>;

/// SIGKILL to every live worker of this process (async-signal-safe: for a
/// signal handler).
void killWorkers();

/// One per online core (at least 1) for workers == 0, else workers.
int resolveWorkers(int workers);

/// Runs the tasks; returns their outcomes by index.
std::vector<TaskOutcome> runTasks(int n, int workers, const std::function<std::string(int)>& task,
                                  const TaskProgress& progress = nullptr);

/// When ProgressLine draws: kAuto only if stderr is a terminal (the
/// default), kAlways also into a file or pipe (`dircon run --progress`: one
/// line per update), kNever not at all.
enum class ProgressMode { kAuto, kAlways, kNever };
void setProgressMode(ProgressMode mode);
/// Tasks of the batch now running that came from a store instead of being
/// computed (a resumed campaign, campaign.h): counted as done, left out of
/// the ETA's rate. Set by the campaign before it reports them.
void setResumedTasks(int n);

/// "label: done/total, F failed, R resumed, elapsed s, ETA s" on stderr
/// (ProgressMode), rewritten in place on a terminal, ended by a newline in
/// finish(). The ETA is (elapsed / computed so far) x remaining.
class ProgressLine {
 public:
  ProgressLine(std::string label, int total);
  void update(int done, int failed);
  void finish();

 private:
  std::string label_;
  int total_;
  bool tty_, draw_;
  double start_;
  int done_ = 0, failed_ = 0;
};

}  // namespace dircon::experiment
