#pragma once
// The gait metrics (trajectory/gait_metrics.h) of a best plan in the
// trajectory-optimisation experiment: metrics <method>.best.gait.<name>,
// and one log line per step, swing, touchdown and impact.
#include <string>

#include "experiment/run_context.h"
#include "experiment/trajectory_config.h"
#include "trajectory/gait_metrics.h"

namespace dircon::experiment {

/// The terrain, audit sampling and `gait:` feet and ankles of `p`.
trajectory::GaitOptions gaitOptions(const TrajectoryProblem& p);

/// Every summary and event, one per line, indented by two spaces.
std::string gaitText(const trajectory::GaitMetrics& g);

/// Measures `plan` and records `<key>.best.gait.<summary>` and gaitText in the log.
void recordGait(RunContext& ctx, const std::string& key, const TrajectoryProblem& p, const trajectory::Trajectory& plan);

}  // namespace dircon::experiment
