#include "experiment/worker_pool.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <thread>

namespace dircon::experiment {
namespace {

double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

TaskOutcome runHere(const std::function<std::string(int)>& task, int i) {
  TaskOutcome o;
  try {
    o.output = task(i);
    o.ok = true;
  } catch (const std::exception& e) {
    o.error = e.what();
  }
  return o;
}

/// Writes all of `s` to fd (the child's end of the pipe).
bool writeAll(int fd, const std::string& s) {
  size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    off += static_cast<size_t>(n);
  }
  return true;
}

struct Child {
  int index = -1;
  pid_t pid = -1;
  int fd = -1;
  std::string data;
};

// ---- The live workers, for killWorkers() in a signal handler ----
// Fixed slots of atomic pids (lock-free, so async-signal-safe to read).
// Workers beyond kWorkerSlots are not listed; they still die with the
// parent by PR_SET_PDEATHSIG.
constexpr int kWorkerSlots = 256;
std::atomic<pid_t> g_workers[kWorkerSlots];

void listWorker(pid_t pid) {
  for (auto& slot : g_workers) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pid)) return;
  }
}

void unlistWorker(pid_t pid) {
  for (auto& slot : g_workers) {
    pid_t mine = pid;
    if (slot.compare_exchange_strong(mine, 0)) return;
  }
}

/// In the child, first thing after fork(): the parent's termination handlers
/// (the staging directories' cleanup, files.h) are not the worker's, so
/// SIGINT, SIGTERM and SIGHUP get their default action again; and the
/// worker dies (SIGKILL) when the parent does, even if the parent is
/// SIGKILLed. getppid() after prctl() catches a parent that died in between.
void detachFromParentHandlers(pid_t parent) {
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) ::signal(sig, SIG_DFL);
  for (auto& slot : g_workers) slot.store(0);  // the parent's list, not ours
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (::getppid() != parent) ::_exit(4);
}

/// The child: run the task, send "1" + output or "0" + error, exit without
/// running the parent's atexit handlers or flushing its stdio buffers.
[[noreturn]] void childMain(const std::function<std::string(int)>& task, int i, int fd) {
  const TaskOutcome o = runHere(task, i);
  std::fflush(stdout);  // the task's own prints
  const bool sent = writeAll(fd, (o.ok ? "1" : "0") + (o.ok ? o.output : o.error));
  ::close(fd);
  ::_exit(sent ? 0 : 3);
}

TaskOutcome reap(Child& c) {
  int status = 0;
  while (::waitpid(c.pid, &status, 0) < 0 && errno == EINTR) {
  }
  ::close(c.fd);
  unlistWorker(c.pid);
  TaskOutcome o;
  o.worker_died = WIFSIGNALED(status) || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || c.data.empty();
  if (WIFSIGNALED(status)) {
    o.error = "worker process " + std::to_string(c.pid) + " killed by signal " + std::to_string(WTERMSIG(status)) +
              " (" + strsignal(WTERMSIG(status)) + ") before its sub-run finished";
  } else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || c.data.empty()) {
    o.error = "worker process exited with status " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
              " without a result";
  } else {
    o.ok = c.data[0] == '1';
    (o.ok ? o.output : o.error) = c.data.substr(1);
  }
  return o;
}

/// Kills and reaps the children still running (runTasks left by an exception).
struct KillOnUnwind {
  std::vector<Child>& running;
  ~KillOnUnwind() {
    for (Child& c : running) {
      ::kill(c.pid, SIGKILL);
      reap(c);
    }
  }
};

}  // namespace

void killWorkers() {
  for (auto& slot : g_workers) {
    const pid_t pid = slot.load();
    if (pid > 0) ::kill(pid, SIGKILL);
  }
}

int resolveWorkers(int workers) {
  if (workers > 0) return workers;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

std::vector<TaskOutcome> runTasks(int n, int workers, const std::function<std::string(int)>& task,
                                  const TaskProgress& progress) {
  std::vector<TaskOutcome> out(n);
  int done = 0;
  if (workers <= 1) {
    for (int i = 0; i < n; ++i) {
      out[i] = runHere(task, i);
      ++done;
      if (progress) progress(i, out[i], done);
    }
    return out;
  }
  std::fflush(stdout);  // no buffered output duplicated into the children
  std::fflush(stderr);
  std::vector<Child> running;
  const KillOnUnwind kill_on_unwind{running};
  const pid_t parent = ::getpid();
  int next = 0;
  while (done < n) {
    while (next < n && static_cast<int>(running.size()) < workers) {
      int fds[2];
      if (::pipe(fds) != 0) throw std::runtime_error(std::string("runTasks: pipe: ") + std::strerror(errno));
      const pid_t pid = ::fork();
      if (pid < 0) throw std::runtime_error(std::string("runTasks: fork: ") + std::strerror(errno));
      if (pid == 0) {
        detachFromParentHandlers(parent);
        ::close(fds[0]);
        for (const Child& c : running) ::close(c.fd);
        childMain(task, next, fds[1]);
      }
      ::close(fds[1]);
      listWorker(pid);
      running.push_back({next++, pid, fds[0], {}});
    }
    std::vector<pollfd> polls;
    for (const Child& c : running) polls.push_back({c.fd, POLLIN, 0});
    if (::poll(polls.data(), polls.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("runTasks: poll: ") + std::strerror(errno));
    }
    for (size_t i = running.size(); i-- > 0;) {
      if (!(polls[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[65536];
      const ssize_t r = ::read(running[i].fd, buf, sizeof buf);
      if (r < 0 && errno == EINTR) continue;
      if (r > 0) {
        running[i].data.append(buf, static_cast<size_t>(r));
        continue;
      }
      Child c = running[i];  // end of file: the child is done
      running.erase(running.begin() + static_cast<long>(i));
      out[c.index] = reap(c);
      ++done;
      if (progress) progress(c.index, out[c.index], done);
    }
  }
  return out;
}

namespace {
std::atomic<int> g_progress_mode{static_cast<int>(ProgressMode::kAuto)};
std::atomic<int> g_resumed_tasks{0};
}  // namespace

void setProgressMode(ProgressMode mode) { g_progress_mode = static_cast<int>(mode); }
void setResumedTasks(int n) { g_resumed_tasks = n; }

ProgressLine::ProgressLine(std::string label, int total)
    : label_(std::move(label)),
      total_(total),
      tty_(::isatty(STDERR_FILENO) == 1),
      draw_(g_progress_mode == static_cast<int>(ProgressMode::kAlways) ||
            (g_progress_mode == static_cast<int>(ProgressMode::kAuto) && tty_)),
      start_(now()) {}

void ProgressLine::update(int done, int failed) {
  done_ = done;
  failed_ = failed;
  if (!draw_) return;
  const int resumed = std::min(g_resumed_tasks.load(), done);
  const double elapsed = now() - start_;
  char eta[48] = "ETA --";
  if (done > resumed && done < total_)
    std::snprintf(eta, sizeof eta, "ETA %.0f s", elapsed / (done - resumed) * (total_ - done));
  else if (done >= total_)
    std::snprintf(eta, sizeof eta, "ETA 0 s");
  std::fprintf(stderr, "%s%s: %d/%d done, %d failed, %d resumed, %.1f s elapsed, %s   %s", tty_ ? "\r" : "",
               label_.c_str(), done, total_, failed, resumed, elapsed, eta, tty_ ? "" : "\n");
  std::fflush(stderr);
}

void ProgressLine::finish() {
  if (!draw_) return;
  update(done_, failed_);
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace dircon::experiment
