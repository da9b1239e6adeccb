#pragma once
// Mesh refinement in the trajectory-optimisation experiment (issue 18;
// `refinement:` in the config, refinement_config.h): each sub-run solves its
// coarse mesh from its seed, then refines it (transcription::refineMesh)
// with the a-posteriori estimate of transcription/error_estimate.h, each round's
// largest IDA segment replay deviation recorded where the config has
// `open_loop`. The rounds travel with the sub-run's result (JSON), and the
// best plan's rounds become metrics:
//   <method>.refinement.rounds                 refinement rounds after the coarse solve
//   <method>.refinement.round<r>.knots.<mode>  r = 0 (coarse) .. rounds (the stored plan)
//   <method>.refinement.round<r>.cost | .iterations | .cpu_seconds
//   <method>.refinement.round<r>.max_position_estimate | .max_velocity_estimate
//   <method>.refinement.round<r>.max_replay_deviation  (with open_loop)
//   <method>.refinement.cost_change            final cost − coarse cost
//   <method>.refinement.tolerances_met         1 if the stored plan meets both tolerances
// and every sub-run's rounds are rows of the table `refinement`.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "transcription/mesh_refinement.h"
#include "experiment/run_context.h"
#include "trajectory/segment_error.h"
#include "trajectory/trajectory.h"

namespace dircon::experiment {

struct TrajectoryProblem;

/// The estimator of the refinement rounds: transcription::estimateSegmentErrors on p.model.
std::function<trajectory::PlanSegmentErrors(const trajectory::Trajectory&)> segmentEstimator(const TrajectoryProblem& p);
/// The largest IDA segment replay deviation of a plan (reference::checkOpenLoop
/// with p.open_loop, the manifold tolerance at least success_violation); none
/// if a replay failed.
std::optional<double> maxSegmentReplayDeviation(const TrajectoryProblem& p, const trajectory::Trajectory& plan);

/// The rounds of one sub-run's refinement.
struct SubRunRefinement {
  std::string status;  ///< transcription::toString(RefinementStatus)
  std::vector<transcription::RefinementRound> rounds;
  bool toleranceMet() const { return status == "tolerances_met"; }
};

nlohmann::json toJson(const SubRunRefinement& r);
SubRunRefinement subRunRefinementFromJson(const nlohmann::json& j);

/// The table `refinement`: one row per round of every sub-run.
TableSpec refinementTableSpec();
void addRefinementRows(Table& table, const std::string& method, int seed_index, const SubRunRefinement& r);
/// The metrics above of the best plan's refinement.
void recordRefinementMetrics(RunContext& ctx, const std::string& method, const SubRunRefinement& r,
                             const std::vector<transcription::ModeSpec>& modes);

}  // namespace dircon::experiment
