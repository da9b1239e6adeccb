#pragma once
// One sub-run of the trajectory-optimisation experiment: one method, one
// seeded initial guess (paper §V), solved and measured. Runs in a worker
// process (worker_pool.h), so its result travels as JSON text.
#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "experiment/trajectory_config.h"
#include "experiment/trajectory_refinement.h"
#include "trajectory/audit.h"
#include "trajectory/trajectory.h"

namespace dircon::experiment {

struct SubRunSpec {
  transcription::Method method = transcription::Method::kDircon;
  int index = 0;           ///< seed index 0 … K − 1
  std::uint64_t seed = 0;  ///< of the initial guess
  std::string label() const;  ///< "<method>.seed<index>"
};

/// The seed of sub-run (method, index) from the run's seed: a fixed hash
/// (common/random.h), the same on every platform and for any worker count.
std::uint64_t subRunSeed(std::uint64_t run_seed, transcription::Method method, int index);

struct SubRunResult {
  SubRunSpec spec;
  bool success = false;
  std::string status;   ///< "ok", or why not (solver status, violation)
  std::string ipopt_status, message;
  int iterations = 0;
  double cpu_seconds = 0.0, wall_seconds = 0.0, max_violation = 0.0, cost = 0.0;
  double duration = 0.0, distance = 0.0, average_speed = 0.0;
  std::optional<double> cot;  ///< none without forward_coordinate or if |distance| < 1 mm
  Eigen::VectorXd z;          ///< the solution (successes only)
  /// The between-knot audit of the solved plan (plan_audit.h); none if the
  /// solve failed. With audit.enforce, a failed check fails the sub-run.
  std::optional<trajectory::PlanAudit> audit;
  /// With `refinement:` (refinement_config.h): K per mode of the final
  /// mesh (z is on it), and every round; iterations and CPU/wall seconds
  /// above are then summed over the rounds. Empty / none: the config's mesh.
  std::vector<int> knots;
  std::optional<SubRunRefinement> refinement;
  std::string log;
};

nlohmann::json toJson(const SubRunResult& r);
SubRunResult subRunFromJson(const nlohmann::json& j);

/// Builds, seeds (seedNominalGuess, or seedFromPlan from `seed_plan` if
/// given: p.seed_from_method), solves (solveAndCheck; with p.refinement the
/// rounds of transcription::refineMesh, the coarse one from that seed) and
/// measures.
/// Never throws on a solver failure (the status says it).
SubRunResult solveSubRun(const TrajectoryProblem& p, const SubRunSpec& spec,
                         const trajectory::Trajectory* seed_plan = nullptr);

/// The plan of a sub-run's solution (rebuilds the transcription).
trajectory::Trajectory subRunPlan(const TrajectoryProblem& p, const SubRunResult& r);

}  // namespace dircon::experiment
