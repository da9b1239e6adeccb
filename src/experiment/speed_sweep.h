#pragma once
// The speed sweep of a trajectory experiment (issue 18, "Cost of transport
// against speed"): `speed_sweep: [v_1, ..., v_n]` (m/s, strictly ascending,
// positive, at most kMaxSweepSpeeds, needs forward_coordinate) solves the
// config's problem once per speed with min_average_speed = v_i in place of
// the config's own bound, every method and seed as in a plain run. Each
// speed's metrics are those of a plain run under the prefix `v<v_i>.`
// (e.g. `v0.6.dircon.best.cot`), its best plan `v<v_i>.<method>.best`, and
// the table `speed_sweep` has one row per speed and method: successes, the
// best plan's cost, COT, step length (the distance of the plan: one step
// for the half-cycle gaits), cadence and average speed.
#include <string>
#include <vector>

#include "experiment/config.h"
#include "experiment/run_context.h"

namespace dircon::experiment {

struct TrajectoryProblem;

inline constexpr int kMaxSweepSpeeds = 32;

/// The declared columns of the speed_sweep table.
TableSpec speedSweepTableSpec();

/// `speed_sweep` of `cfg` (empty if absent), checked: InputError naming the
/// key and the entry for an empty or unsorted list, a repeated, non-positive
/// or non-finite speed, more than kMaxSweepSpeeds entries, or no
/// forward_coordinate.
std::vector<double> parseSpeedSweep(const Config& cfg, int forward_index);

/// The metric prefix of speed v ("v0.6.").
std::string speedPrefix(double v);

/// One row per method of the speed_sweep table from the metrics the plain
/// run under `prefix` recorded.
void addSweepRows(Table& table, const RunContext& ctx, const TrajectoryProblem& p, double speed);

}  // namespace dircon::experiment
