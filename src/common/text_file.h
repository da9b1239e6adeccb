#pragma once
// Reading a whole input file with a size budget: every input (experiment
// configs, model files, URDFs, baselines, metrics, trajectory files) is read
// through readTextFile, so a device such as /dev/zero, a FIFO that never
// ends or a runaway file gives an error naming the file instead of growing
// memory until std::bad_alloc. Outputs are written through
// writeTextFileAtomic (a temporary file next to the destination, renamed
// over it), so a write that fails (a full disk) names the file and leaves
// nothing half-written.
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "common/error.h"

namespace dircon {

/// The size budget of one input file: 64 MiB, about 160 times the largest
/// file the suite reads (a 0.4 MB trajectory file).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{64} << 20;

/// The whole file. InputError "<path>: cannot open <what>" if unreadable,
/// "<path>: <what> is a directory", or "<path>: <what> is larger than the
/// input budget of N MiB" once more than `max_bytes` have been read (checked
/// while reading, so a device or a pipe without end is refused too).
inline std::string readTextFile(const std::filesystem::path& path, const std::string& what,
                                std::uintmax_t max_bytes = kMaxInputFileBytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path.string() + ": " + what + " is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open " + what + ": " + std::strerror(errno));
  std::string text;
  char buf[1 << 16];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes)
      throw InputError(path.string() + ": " + what + " is larger than the input budget of " +
                       std::to_string(max_bytes >> 20) + " MiB (" + std::to_string(max_bytes) +
                       " bytes; a device or a runaway file?)");
  }
  if (in.bad()) throw InputError(path.string() + ": cannot read " + what + ": " + std::strerror(errno));
  return text;
}

/// "<pid>-<n>", distinct for every call in this process and across live
/// processes: the suffix of temporary files and staging directories.
inline std::string uniqueFileSuffix() {
  static std::atomic<unsigned> counter{0};
  return std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

/// Writes `text` to `path`; std::runtime_error "<path>: cannot write
/// <what>: <reason>" on failure.
inline void writeTextFile(const std::filesystem::path& path, const std::string& text,
                          const std::string& what = "the file") {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot write " + what + ": " + std::strerror(errno));
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();  // flushes: a full disk shows here at the latest
  if (!out) throw std::runtime_error(path.string() + ": cannot write " + what + ": " + std::strerror(errno));
}

/// Writes to a temporary file next to `path`, then renames it over `path`.
/// Refuses a destination that exists and is not a regular file (a device
/// such as /dev/full, a directory: "<path>: cannot write <what>: not a
/// regular file"); on any failure the temporary file is deleted and `path`
/// is left as it was.
inline void writeTextFileAtomic(const std::filesystem::path& path, const std::string& text,
                                const std::string& what = "the file") {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_regular_file(path, ec))
    throw std::runtime_error(path.string() + ": cannot write " + what +
                             ": not a regular file (a device or a directory); give the path of a file");
  const fs::path tmp = path.parent_path() / ("." + path.filename().string() + ".tmp-" + uniqueFileSuffix());
  try {
    writeTextFile(tmp, text, what);
    fs::rename(tmp, path);
  } catch (const std::exception& e) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot write " + what + " (" + e.what() + "); left unchanged");
  }
}

}  // namespace dircon
