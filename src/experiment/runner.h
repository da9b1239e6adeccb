#pragma once
// Runs one experiment file for one tier and writes its results directory
// <out_dir>/<name>/ all at once:
//   metrics.json     {"metric name": number, ...} (flat, sorted)
//   <table>.csv      one per RunContext::table()
//   failures.json    [{"name": ..., "reason": ...}, ...] (failed sub-runs)
//   log.txt          everything the experiment logged
//   provenance.json  see provenance.h
// Files go to a hidden staging directory next to the destination, which is
// renamed into place only after the experiment returned and every key of
// the config was read; on any exception nothing is left behind and a
// previous results directory of the same name is untouched.
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

#include "experiment/registry.h"

namespace dircon::experiment {

/// Seed used when neither the config nor the command line gives one.
inline constexpr std::uint64_t kDefaultSeed = 1;

/// <repo>/results (the source tree this program was built from).
std::string defaultResultsDir();
/// The robots directory compiled in (DIRCON_ROBOTS_DIR).
std::string defaultRobotsDir();
/// The source tree this program was built from (for git provenance).
std::string sourceDir();

struct RunOptions {
  std::string config_path;
  std::string tier = "quick";
  std::optional<std::uint64_t> seed;  ///< overrides the config's seed
  std::string out_dir = defaultResultsDir();
  std::string robots_dir = defaultRobotsDir();
  std::string invocation;             ///< recorded in provenance.json
};

struct RunSummary {
  std::filesystem::path results_dir;
  std::size_t metrics = 0;
  std::size_t failures = 0;
};

/// Loads, validates (every tier against the experiment's schema), runs and
/// writes. InputError for a bad config; anything the experiment throws is
/// propagated after the staging directory is removed.
RunSummary runExperiment(const RunOptions& options, const Registry& registry, std::ostream& out);

}  // namespace dircon::experiment
