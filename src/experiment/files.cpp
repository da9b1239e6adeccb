#include "experiment/files.h"

#include <dirent.h>
#include <fcntl.h>  // AT_FDCWD
#include <signal.h>
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <mutex>
#include <regex>
#include <stdexcept>

#include "common/error.h"
#include "experiment/worker_pool.h"

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {
// ---- Deleting live staging directories on SIGINT / SIGTERM / SIGHUP ----
// The handler may only make async-signal-safe calls: the paths live in fixed
// buffers, and the directory is emptied with open/getdents64/unlinkat (a
// staging directory is flat: RunContext::filePath takes plain file names).
constexpr int kSlots = 8;
constexpr size_t kPathMax = 4096;
char g_paths[kSlots][kPathMax];
volatile sig_atomic_t g_used[kSlots];
constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};
struct sigaction g_previous[3];
int g_live = 0;  // slots in use; guarded by g_mutex
volatile pid_t g_owner = 0;  // the process that installed the handler
std::mutex g_mutex;

void removeFlatDirectory(const char* path) {
  const int fd = ::open(path, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    alignas(8) char buf[4096];
    for (;;) {
      const long n = ::syscall(SYS_getdents64, fd, buf, sizeof buf);
      if (n <= 0) break;
      bool removed = false;
      for (long off = 0; off < n;) {
        struct Entry {
          ino64_t d_ino;
          off64_t d_off;
          unsigned short d_reclen;
          unsigned char d_type;
          char d_name[1];
        };
        const Entry* e = reinterpret_cast<const Entry*>(buf + off);
        const char* nm = e->d_name;
        if (!(nm[0] == '.' && (nm[1] == '\0' || (nm[1] == '.' && nm[2] == '\0'))))
          removed |= ::unlinkat(fd, nm, 0) == 0 || ::unlinkat(fd, nm, AT_REMOVEDIR) == 0;
        off += e->d_reclen;
      }
      if (!removed) break;
      ::lseek(fd, 0, SEEK_SET);
    }
    ::close(fd);
  }
  ::rmdir(path);
}

void onTerminationSignal(int sig) {
  // Only the process that made the staging directories deletes them: a
  // forked child (a worker, worker_pool.h) that still runs this handler
  // just dies. The owner first kills its workers, which die with it anyway.
  if (::getpid() == g_owner) {
    killWorkers();
    for (int i = 0; i < kSlots; ++i)
      if (g_used[i]) removeFlatDirectory(g_paths[i]);
  }
  ::signal(sig, SIG_DFL);  // then die of the same signal (exit status 128 + sig)
  ::raise(sig);
}

int registerForSignals(const fs::path& dir) {
  const std::string s = dir.string();
  if (s.size() >= kPathMax) return -1;
  std::lock_guard<std::mutex> lock(g_mutex);
  for (int i = 0; i < kSlots; ++i) {
    if (g_used[i]) continue;
    std::memcpy(g_paths[i], s.c_str(), s.size() + 1);
    g_used[i] = 1;
    if (g_live++ == 0) {
      struct sigaction sa {};
      sa.sa_handler = onTerminationSignal;
      g_owner = ::getpid();
      sigemptyset(&sa.sa_mask);
      for (int k = 0; k < 3; ++k) ::sigaction(kSignals[k], &sa, &g_previous[k]);
    }
    return i;
  }
  return -1;  // more than kSlots at once: only the destructor cleans this one
}

void unregisterForSignals(int slot) {
  if (slot < 0) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  g_used[slot] = 0;
  if (--g_live == 0)
    for (int k = 0; k < 3; ++k) ::sigaction(kSignals[k], &g_previous[k], nullptr);
}

bool processExists(long pid) { return pid > 0 && (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH); }
}  // namespace

std::vector<fs::path> sweepStaleStagingDirs(const fs::path& parent) {
  static const std::regex staging(R"(\..+\.tmp-([0-9]{1,9})-[0-9]+(-old)?)");  // pids fit in 9 digits
  std::vector<fs::path> swept;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (!e.is_directory(ec) || !std::regex_match(name, m, staging)) continue;
    const long pid = std::stol(m[1].str());
    if (pid == ::getpid() || processExists(pid)) continue;
    std::error_code rm;
    fs::remove_all(e.path(), rm);
    if (!rm) swept.push_back(e.path());
  }
  return swept;
}

StagingDir::StagingDir(const fs::path& parent, const std::string& name) : destination_(parent / name) {
  fs::create_directories(parent);
  swept_ = sweepStaleStagingDirs(parent);
  staging_ = parent / ("." + name + ".tmp-" + uniqueFileSuffix());
  if (!fs::create_directory(staging_))
    throw std::runtime_error(staging_.string() + ": staging directory already exists");
  signal_slot_ = registerForSignals(fs::absolute(staging_));
}

StagingDir::~StagingDir() {
  unregisterForSignals(signal_slot_);
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(staging_, ec);
}

void StagingDir::commit() {
  if (!fs::exists(destination_)) {
    fs::rename(staging_, destination_);  // atomic; throws filesystem_error on failure
  } else {
    // Swap old and new in one step, then delete the old results.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, destination_.c_str(), RENAME_EXCHANGE) == 0) {
      std::error_code ec;
      fs::remove_all(staging_, ec);  // now holds the previous results
    } else if (errno == EINVAL || errno == ENOSYS) {
      // File system without exchange: move the old results aside first.
      const fs::path old = staging_.string() + "-old";
      fs::rename(destination_, old);
      fs::rename(staging_, destination_);
      std::error_code ec;
      fs::remove_all(old, ec);
    } else {
      throw std::runtime_error(destination_.string() + ": cannot replace the results directory: " +
                               std::strerror(errno));
    }
  }
  committed_ = true;
}

}  // namespace dircon::experiment
