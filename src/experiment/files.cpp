#include "experiment/files.h"

#include <fcntl.h>  // AT_FDCWD
#include <stdio.h>  // renameat2 (glibc >= 2.28)
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "common/error.h"

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {
std::string uniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}
}  // namespace

StagingDir::StagingDir(const fs::path& parent, const std::string& name) : destination_(parent / name) {
  fs::create_directories(parent);
  staging_ = parent / ("." + name + ".tmp-" + uniqueSuffix());
  if (!fs::create_directory(staging_))
    throw std::runtime_error(staging_.string() + ": staging directory already exists");
}

StagingDir::~StagingDir() {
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

void writeTextFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write the file");
}

void writeTextFileAtomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp-" + uniqueSuffix());
  try {
    writeTextFile(tmp, text);
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

std::string readTextFile(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open " + what);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

nlohmann::json readJsonFile(const fs::path& path, const std::string& what) {
  const std::string text = readTextFile(path, what);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string() + ": malformed JSON: " + e.what());
  }
}

}  // namespace dircon::experiment
