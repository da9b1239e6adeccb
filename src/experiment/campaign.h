#pragma once
// A run's sub-runs as a resumable campaign (experiments/README.md, "The
// matrix at scale"): every sub-run that finished (RunContext::subRuns) is
// stored as its own file <parent>/.<name>.campaign/subruns/<call>.<index>.json,
// written atomically by the process that ran it, and read back instead of
// being computed again when the run is resumed (--resume), merged (`dircon
// merge`) or handed to Slurm array tasks (--slurm). The directory outlives an
// interrupted run (the results' staging directory does not) and is deleted
// once the results are committed. Its manifest.json names the run (kind,
// name, tier, seed, config hash, build) and how to repeat it; a campaign of
// another run is refused by name, never mixed in.
//
// A sub-run that no process finished (a Slurm task that died, a submission
// that failed, a merge of an incomplete store) is missing: the run stops
// with every missing sub-run listed (MissingSubRuns) unless allow_missing,
// which records each as a failed sub-run ("missing: <why>") and lists them
// in the provenance. A worker that died (TaskOutcome::worker_died) is not
// stored: a resumed run computes that sub-run again.
#include <filesystem>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiment/run_context.h"

namespace dircon::experiment {

enum class CampaignMode {
  kLocal,      ///< compute what the store lacks on local workers
  kSlurm,      ///< submit what the store lacks as a Slurm array job per subRuns call, wait, read back
  kMerge,      ///< compute nothing: read every sub-run from the store (`dircon merge`)
  kSlurmTask,  ///< one array task: compute its chunk of one call, store it, stop (SlurmTaskDone)
};

struct SlurmOptions {
  std::string partition;                    ///< --partition ("": the cluster's default)
  int chunk_size = 1;                       ///< sub-runs per array task (> 0)
  std::vector<std::string> sbatch_options;  ///< --sbatch-option, passed to sbatch as given
};

struct CampaignOptions {
  CampaignMode mode = CampaignMode::kLocal;
  bool resume = false;         ///< continue the stored campaign of this run (else one there is refused)
  bool fresh = false;          ///< discard a stored campaign and start over
  bool allow_missing = false;  ///< results with missing sub-runs, marked failed (else refused)
  std::optional<int> workers;  ///< --workers: overrides the experiment's worker count
  SlurmOptions slurm;
  int task_call = -1;  ///< kSlurmTask: the subRuns call whose chunk this task computes
  int task_id = -1;    ///< kSlurmTask: SLURM_ARRAY_TASK_ID
};

/// <parent>/.<name>.campaign
std::filesystem::path campaignDir(const std::filesystem::path& parent, const std::string& name);

/// Ends the experiment's run in a Slurm array task once its chunk is stored
/// (not a std::exception, so no experiment's catch of those swallows it).
struct SlurmTaskDone {};

/// Sub-runs that no process finished; what() lists each with its reason.
struct MissingSubRuns : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Campaign : public SubRunExecutor {
 public:
  /// `manifest`: {"identity": {...}, "run": {...}} of this run (runner.cpp).
  /// InputError naming the directory: a stored campaign of another identity;
  /// one there without resume or fresh (kLocal, kSlurm); none for kMerge or
  /// kSlurmTask.
  Campaign(std::filesystem::path dir, nlohmann::json manifest, CampaignOptions options, std::ostream& log);

  std::vector<TaskOutcome> run(int call, int n, int workers, const std::function<std::string(int)>& task,
                               const TaskProgress& progress) override;

  /// {"mode", "dir", "resumed", "subruns", "from_store", "computed", "workers", "missing": [...], "slurm": {...}}
  nlohmann::json provenance() const;
  const std::filesystem::path& dir() const { return dir_; }
  /// True once anything is stored (the directory exists).
  bool created() const { return created_; }
  /// After the results were committed: deletes the store.
  void remove();

 private:
  struct Missing {
    int call, index;
    std::string reason;
  };
  void create();
  std::optional<TaskOutcome> load(int call, int index) const;
  void save(int call, int index, const TaskOutcome& outcome) const;
  void computeLocal(int call, const std::vector<int>& todo, int workers, const std::function<std::string(int)>& task,
                    std::vector<TaskOutcome>& out, const std::function<void(int)>& report);
  void computeTaskChunk(int call, const std::function<std::string(int)>& task);
  std::vector<std::string> submit(int call, const std::vector<int>& todo);
  void markMissing(const std::vector<Missing>& missing, std::vector<TaskOutcome>& out);

  std::filesystem::path dir_;
  nlohmann::json manifest_;
  CampaignOptions opt_;
  std::ostream& log_;
  bool created_ = false, resumed_ = false;
  int subruns_ = 0, from_store_ = 0, computed_ = 0, workers_ = 0;
  std::vector<Missing> missing_;
  nlohmann::json jobs_ = nlohmann::json::array();
};

}  // namespace dircon::experiment
