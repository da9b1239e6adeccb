#pragma once
// File helpers for all-or-nothing output: a staging directory that becomes
// the results directory by one rename, and atomic single-file writes.
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/json_file.h"

namespace dircon::experiment {

/// A hidden temporary directory <parent>/.<name>.tmp-<pid>-<n> next to the
/// destination <parent>/<name>. commit() moves it into place with a single
/// rename (an atomic exchange when the destination already exists, after
/// which the old results are deleted). If commit() is never reached (an
/// exception), the destructor deletes the staging directory, so neither a
/// half-written nor a missing-but-expected directory remains.
///
/// Signals: while a StagingDir exists, SIGINT, SIGTERM and SIGHUP delete it
/// (its files and then the directory, with async-signal-safe calls only)
/// and then terminate the process with the same signal (default action).
/// The handler first kills the process's workers (worker_pool.h); in a
/// forked child it deletes nothing (the parent owns its staging directories).
/// Only SIGKILL, a crash or a power cut can leave one behind, and those are
/// swept at the next start: the constructor deletes every
/// <parent>/.<any>.tmp-<pid>-<n> directory whose process <pid> no longer
/// exists (swept() lists them).
class StagingDir {
 public:
  StagingDir(const std::filesystem::path& parent, const std::string& name);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& destination() const { return destination_; }
  /// Stale staging directories of dead processes deleted by the constructor.
  const std::vector<std::filesystem::path>& swept() const { return swept_; }
  void commit();

 private:
  std::filesystem::path staging_, destination_;
  std::vector<std::filesystem::path> swept_;
  int signal_slot_ = -1;
  bool committed_ = false;
};

/// Deletes the <parent>/.<any>.tmp-<pid>-<n>[-old] directories whose process
/// is gone; returns them.
std::vector<std::filesystem::path> sweepStaleStagingDirs(const std::filesystem::path& parent);

/// writeTextFile, writeTextFileAtomic (temp file + rename; refuses a
/// destination that is not a regular file) and uniqueFileSuffix, shared with
/// the trajectory files: common/text_file.h.
using dircon::uniqueFileSuffix;
using dircon::writeTextFile;
using dircon::writeTextFileAtomic;
/// readTextFile (InputError "<path>: cannot open <what>") and readJsonFile
/// (also "<path>: malformed JSON: ..." and "<path>: <key path>: duplicate
/// key"), shared with the trajectory files: common/json_file.h.
using dircon::readJsonFile;
using dircon::readTextFile;

}  // namespace dircon::experiment
