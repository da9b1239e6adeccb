#pragma once
// Where a result came from: source revision, build, dependency versions,
// machine, date, and the exact configuration text. Written by the runner as
// <results>/provenance.json.
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace dircon::experiment {

/// The run-specific part of the provenance.
struct RunInfo {
  std::string kind;         ///< experiment kind (registry key)
  std::string name;         ///< results directory name
  std::string tier;
  std::uint64_t seed = 0;
  std::string config_file;  ///< path as given
  std::string config_text;  ///< full text of the config file
  std::string invocation;   ///< command line, if run from the CLI
  double wall_time_s = 0;
  std::size_t failures = 0;
};

/// {"commit": 40 hex digits or "unknown", "dirty": bool} of the git
/// checkout at `source_dir` (dirty = tracked files modified; untracked files
/// are ignored).
nlohmann::json gitState(const std::string& source_dir);
/// Versions of every dependency, from their headers where they have a
/// version macro (Eigen, Ipopt, SUNDIALS, nlohmann_json) and from CMake /
/// pkg-config otherwise (Simbody, urdfdom, yaml-cpp).
nlohmann::json dependencyVersions();
/// {"id", "version"} of the compiler and the build type / NDEBUG flag.
nlohmann::json buildInfo();
/// {"hostname", "cpu_model", "cores", "os"}.
nlohmann::json machineInfo();
/// Current time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utcNow();
/// Everything above plus the RunInfo fields, as one JSON object.
nlohmann::json collectProvenance(const RunInfo& run, const std::string& source_dir);

}  // namespace dircon::experiment
