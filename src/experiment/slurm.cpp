#include "experiment/slurm.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "common/error.h"
#include "experiment/files.h"

extern char** environ;

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {

/// A temporary file for a child's output, deleted with this object.
struct CaptureFile {
  std::string path;
  int fd = -1;
  CaptureFile() {
    std::string tmpl = (fs::temp_directory_path() / "dircon-capture-XXXXXX").string();
    fd = ::mkstemp(tmpl.data());
    if (fd < 0) throw std::runtime_error("runProcess: cannot create a temporary file: " + std::string(std::strerror(errno)));
    path = tmpl;
  }
  ~CaptureFile() {
    ::close(fd);
    ::unlink(path.c_str());
  }
  std::string text() const { return readTextFile(path, "the output of a child process"); }
};

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ' || s.back() == '\r')) s.pop_back();
  return s;
}

/// 'text' quoted for /bin/sh.
std::string shellQuoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

ProcessResult runProcess(const std::vector<std::string>& argv) {
  CaptureFile out, err;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err.fd, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ProcessResult r;
  if (rc != 0) {
    r.err = std::strerror(rc);
    return r;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = out.text();
  r.err = err.text();
  r.started = true;
  return r;
}

void checkSlurm(const SlurmOptions& options) {
  for (const char* program : {"sbatch", "sinfo", "scontrol"}) {
    const ProcessResult r = runProcess({program, "--version"});
    if (!r.started)
      throw InputError(std::string("--slurm: '") + program +
                       "' is not on PATH (install Debian's slurm-wlm, or run without --slurm)");
  }
  const ProcessResult parts = runProcess({"sinfo", "--noheader", "--format=%R"});
  if (parts.status != 0)
    throw InputError("--slurm: the Slurm controller does not answer (sinfo: " + trimmed(parts.err) + ")");
  if (options.partition.empty()) return;
  std::string list;
  bool found = false;
  size_t start = 0;
  const std::string names = parts.out;
  while (start < names.size()) {
    const size_t end = std::min(names.find('\n', start), names.size());
    const std::string name = trimmed(names.substr(start, end - start));
    if (!name.empty()) {
      list += (list.empty() ? "" : ", ") + name;
      found = found || name == options.partition;
    }
    start = end + 1;
  }
  if (!found)
    throw InputError("--partition " + options.partition + ": no such Slurm partition (partitions: " +
                     (list.empty() ? "none" : list) + ")");
}

fs::path taskLogFile(const fs::path& dir, int call, int task) {
  return dir / ("slurm-" + std::to_string(call) + "-" + std::to_string(task) + ".out");
}

std::string submitArrayJob(const fs::path& dir, int call, int tasks, const std::string& name,
                           const SlurmOptions& options, std::string& error) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  const fs::path script = dir / ("stage" + std::to_string(call) + ".sbatch");
  writeTextFileAtomic(script,
                      "#!/bin/sh\n# dircon: sub-runs of call " + std::to_string(call) + " of '" + name + "'\nexec " +
                          shellQuoted(exe.string()) + " slurm-task " + shellQuoted(fs::absolute(dir).string()) +
                          " --stage " + std::to_string(call) + "\n",
                      "the Slurm batch script");
  std::vector<std::string> argv = {"sbatch", "--parsable", "--wait", "--array=0-" + std::to_string(tasks - 1),
                                   "--job-name=dircon-" + name, "--cpus-per-task=1",
                                   "--output=" + (dir / ("slurm-" + std::to_string(call) + "-%a.out")).string()};
  if (!options.partition.empty()) argv.push_back("--partition=" + options.partition);
  for (const auto& o : options.sbatch_options) argv.push_back(o);
  argv.push_back(script.string());
  const ProcessResult r = runProcess(argv);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    error = r.started ? "sbatch exited with status " + std::to_string(r.status) + ": " + trimmed(r.err)
                      : "sbatch could not be run: " + r.err;
    return "";
  }
  return id;
}

}  // namespace dircon::experiment
