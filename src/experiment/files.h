#pragma once
// File helpers for all-or-nothing output: a staging directory that becomes
// the results directory by one rename, and atomic single-file writes.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace dircon::experiment {

/// A hidden temporary directory <parent>/.<name>.tmp-<pid>-<n> next to the
/// destination <parent>/<name>. commit() moves it into place with a single
/// rename (an atomic exchange when the destination already exists, after
/// which the old results are deleted). If commit() is never reached (an
/// exception), the destructor deletes the staging directory, so neither a
/// half-written nor a missing-but-expected directory remains.
class StagingDir {
 public:
  StagingDir(const std::filesystem::path& parent, const std::string& name);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  const std::filesystem::path& path() const { return staging_; }
  const std::filesystem::path& destination() const { return destination_; }
  void commit();

 private:
  std::filesystem::path staging_, destination_;
  bool committed_ = false;
};

/// Writes `text` to `path`; std::runtime_error naming the file on failure.
void writeTextFile(const std::filesystem::path& path, const std::string& text);
/// Writes to a temporary file next to `path`, then renames over it.
void writeTextFileAtomic(const std::filesystem::path& path, const std::string& text);
/// InputError "<path>: cannot open <what>" if unreadable.
std::string readTextFile(const std::filesystem::path& path, const std::string& what);
/// InputError "<path>: malformed JSON: ..." on a parse error.
nlohmann::json readJsonFile(const std::filesystem::path& path, const std::string& what);

}  // namespace dircon::experiment
