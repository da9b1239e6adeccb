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
#include <vector>

#include "experiment/campaign.h"
#include "experiment/registry.h"

namespace dircon::experiment {

/// Seed used when neither the config nor the command line gives one.
inline constexpr std::uint64_t kDefaultSeed = 1;

/// <repo>/results (the source tree this program was built from).
std::string defaultResultsDir();
/// Where a run of `config_path` writes by default: the suite's results/
/// (defaultResultsDir()) for a config in (a subdirectory of) the
/// experiments/ of the source tree this program was built from, else a
/// results/ directory next to the config file.
std::string defaultResultsDir(const std::string& config_path);
/// The suite's own robots: <prefix>/share/dircon/robots of an installed
/// program, else the source tree's robots/ (DIRCON_ROBOTS_DIR).
std::string defaultRobotsDir();
/// The suite's experiment configs, found the same way (share/dircon/experiments
/// or the source tree's experiments/).
std::string defaultExperimentsDir();
/// The source tree this program was built from (for git provenance).
std::string sourceDir();
/// Where robot names are looked up: `extra` (the --robots directories) in
/// order, then the ':'-separated directories of $DIRCON_ROBOTS, then
/// defaultRobotsDir().
RobotSearchPath robotSearchPath(const std::vector<std::string>& extra);

struct RunOptions {
  std::string config_path;
  std::string tier = "quick";
  std::optional<std::uint64_t> seed;  ///< overrides the config's seed
  std::optional<std::string> out_dir;  ///< default: defaultResultsDir(config_path)
  std::vector<std::string> robot_dirs;  ///< --robots DIR..., searched before $DIRCON_ROBOTS and the suite's
  bool replace = false;  ///< --replace: replace unreadable results or another tier's (refuseReplacement)
  std::string invocation;             ///< recorded in provenance.json
  /// How the sub-runs are computed: local workers, resumed, merged, Slurm (campaign.h).
  CampaignOptions campaign;
};

struct RunSummary {
  std::filesystem::path results_dir;
  std::size_t metrics = 0;
  std::size_t failures = 0;
};

/// InputError (naming `destination`, before anything runs) unless a run of
/// tier `tier` of experiment `kind` may replace what is at `destination`:
/// nothing, an empty directory, or results of the same experiment and tier.
/// With `replace` a results directory that cannot be read (e.g. a damaged
/// metrics.json) or holds another tier's or experiment's results is
/// replaced too; anything but a directory (a regular file, a link) never is.
void refuseReplacement(const std::filesystem::path& destination, const std::string& kind, const std::string& tier,
                       bool replace);

/// Loads, validates (every tier: validateTiers), runs and writes. InputError for a bad config; anything the experiment throws is
/// propagated after the staging directory is removed.
/// With options.campaign: the sub-runs go through a Campaign in
/// <out>/.<name>.campaign (resumed, merged or submitted to Slurm; checked
/// before anything runs), which is deleted once the results are written.
RunSummary runExperiment(const RunOptions& options, const Registry& registry, std::ostream& out);

/// `dircon slurm-task <campaign-dir> --stage <call>` (what an array task
/// runs): the run of the campaign's manifest up to subRuns call `call`, whose
/// chunk of task `task_id` (SLURM_ARRAY_TASK_ID) it computes and stores.
/// Returns 0 once the chunk is stored.
int runSlurmTask(const std::filesystem::path& campaign_dir, int call, int task_id, const Registry& registry,
                 std::ostream& out);

}  // namespace dircon::experiment
