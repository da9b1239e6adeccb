#pragma once
// The Slurm side of a campaign (campaign.h): the checks before a submission
// and one array job per subRuns call, submitted with `sbatch --wait` so the
// driving `dircon run --slurm` reads the stored sub-runs back when every task
// has ended (experiments/README.md, "The matrix at scale").
#include <filesystem>
#include <string>
#include <vector>

#include "experiment/campaign.h"

namespace dircon::experiment {

/// What a child process printed and how it ended.
struct ProcessResult {
  bool started = false;  ///< false: the program could not be run (not on PATH)
  int status = -1;       ///< exit status, or 128 + signal
  std::string out, err;
};

/// Runs `argv` (argv[0] looked up on PATH) to its end; its stdout and stderr
/// go to files and are read back (no pipe to fill up).
ProcessResult runProcess(const std::vector<std::string>& argv);

/// Before anything runs: InputError unless sbatch, sinfo and scontrol are on
/// PATH, the controller answers, and `options.partition` (if given) is one of
/// its partitions ("--partition gpu: no such Slurm partition (partitions: debug)").
void checkSlurm(const SlurmOptions& options);

/// One array job: tasks 0 .. tasks-1, each running `dircon slurm-task <dir>
/// --stage <call>` (campaign.h), its log in <dir>/slurm-<call>-<task>.out.
/// Waits for its end (sbatch --wait). Returns the job id, or "" with `error`
/// set when the submission failed.
std::string submitArrayJob(const std::filesystem::path& dir, int call, int tasks, const std::string& name,
                           const SlurmOptions& options, std::string& error);

/// The log file of array task `task` of call `call`.
std::filesystem::path taskLogFile(const std::filesystem::path& dir, int call, int task);

}  // namespace dircon::experiment
