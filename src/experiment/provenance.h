#pragma once
// Where a result came from: source revision, build, dependency versions,
// machine, date, and the exact configuration text. Written by the runner as
// <results>/provenance.json.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/sha256.h"
#include "experiment/config.h"

namespace dircon::experiment {

/// The run-specific part of the provenance.
struct RunInfo {
  std::string kind;         ///< experiment kind (registry key)
  std::string name;         ///< results directory name
  std::string tier;
  std::uint64_t seed = 0;
  std::string config_file;  ///< path as given
  std::string config_text;  ///< full text of the config file
  std::map<std::string, ResolvedRobot> robots;  ///< robot value as written -> where it was found
  std::string invocation;   ///< command line, if run from the CLI
  double wall_time_s = 0;
  std::size_t failures = 0;
  /// How the sub-runs were computed (Campaign::provenance): resumed, merged,
  /// on Slurm, missing ones; null for none.
  nlohmann::json campaign;
};

/// {"commit": 40 hex digits or "unknown", "dirty": bool} of the git
/// checkout at `source_dir` (dirty = tracked files modified; untracked files
/// are ignored).
nlohmann::json gitState(const std::string& source_dir);
/// The same for the tree this program was built from, recorded at build
/// time and compiled in (build_info.cpp); "dirty" is null if unknown.
nlohmann::json buildCommit();
/// {"repository": its top level or null, "tracked": bool, "unmodified":
/// bool or null} of one file: whether git tracks it and it has no
/// uncommitted changes (staged or not).
nlohmann::json fileGitState(const std::string& file);
/// Lower-case hexadecimal SHA-256 of `bytes` (common/sha256.h).
using dircon::sha256Hex;
/// {"path", "model_sha256", "files": {name: sha256}} of a robot: the hash
/// covers model.yaml and the URDF it names (file names and contents).
nlohmann::json robotProvenance(const ResolvedRobot& robot);
/// Why a provenance record is not a committed state: modified tracked
/// files at run or build time, a build commit other than the run-time one,
/// a config file that git does not track or that has uncommitted changes.
/// Empty for a clean run (and for fields an older record lacks).
std::vector<std::string> modifiedTreeReasons(const nlohmann::json& provenance);
/// Versions of every dependency, from their headers where they have a
/// version macro (Eigen, Ipopt, SUNDIALS, nlohmann_json) and from CMake /
/// pkg-config otherwise (Simbody, urdfdom, yaml-cpp).
nlohmann::json dependencyVersions();
/// The BLAS, LAPACK and MUMPS shared libraries mapped into this process, read
/// from /proc/self/maps, i.e. what the dynamic loader actually chose through
/// Debian's libblas.so.3 / liblapack.so.3 alternatives (or LD_LIBRARY_PATH):
/// {"blas": [paths], "lapack": [paths], "mumps": [paths]}, each list sorted,
/// empty if no such library is loaded (e.g. a program without Ipopt).
nlohmann::json linearAlgebraLibraries();
/// {"id", "version"} of the compiler and the build type / NDEBUG flag.
nlohmann::json buildInfo();
/// {"hostname", "cpu_model", "cores", "os"}.
nlohmann::json machineInfo();
/// Current time as "YYYY-MM-DDTHH:MM:SSZ".
std::string utcNow();
/// Everything above plus the RunInfo fields, as one JSON object.
nlohmann::json collectProvenance(const RunInfo& run, const std::string& source_dir);

}  // namespace dircon::experiment
