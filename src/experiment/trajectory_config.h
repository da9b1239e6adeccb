#pragma once
// The config of the trajectory-optimisation experiment (`experiment:
// trajectory_optimization`; schema and examples in experiments/README.md,
// "trajectory_optimization"): one robot, one contact-mode sequence, costs
// and constraints, planned with one or more transcriptions from K seeded
// initial guesses each.
//
// parseTrajectoryProblem reads and checks every key before anything is
// solved: unknown contact or coordinate names, inconsistent bounds, a
// nominal pose inside the terrain, a missing or bad mirror map, and
// everything the Transcription itself refuses (its ArgumentError is
// re-thrown as an InputError naming the config key of the mode it concerns).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "experiment/audit_config.h"
#include "experiment/config.h"
#include "experiment/gait_config.h"
#include "experiment/refinement_config.h"
#include "multibody/model.h"
#include "multibody/terrain.h"
#include "reference/ida_reference.h"

namespace dircon::experiment {

/// `initial_state` / `final_state`: constraints on x at the first knot of
/// the first mode / the last knot of the last mode.
struct StateConstraint {
  bool at_rest = false;         ///< v = 0 (transcription::Rest::kAtRest at that knot)
  bool is_static = false;       ///< v = 0 and f̄ = 0 (Rest::kStatic): statically stable
  std::map<int, double> q, v;   ///< coordinate index -> fixed value
  std::map<int, std::pair<double, double>> q_bounds;  ///< coordinate index -> [min, max] (q_bounds)
  std::optional<Eigen::VectorXd> x;  ///< the whole state (from_trajectory), 2 nq; q, v entries override it
  bool empty() const { return !at_rest && !is_static && q.empty() && v.empty() && q_bounds.empty() && !x; }
};

/// Everything a sub-run needs, parsed and checked.
struct TrajectoryProblem {
  std::string robot;       ///< the robot's label (its directory name)
  std::string model_file;  ///< its model.yaml (Config::robotModelFile)
  multibody::Model model;
  std::vector<transcription::Method> methods;  ///< the first is the primary
  std::vector<transcription::ModeSpec> modes;
  transcription::TranscriptionOptions options;  ///< terrain, limits (method set per sub-run)
  // costs
  Eigen::VectorXd effort_R;  ///< nu, diagonal of R
  double effort_weight = 0.0, acceleration_weight = 0.0, force_regularization = 0.0;
  // constraints
  std::optional<multibody::MirrorMap> periodic_mirror;
  std::vector<std::string> periodic_forward;  ///< coordinates left out of the periodicity rows
  std::string forward_coordinate;  ///< distance, speed and COT along it; "" = none
  int forward_index = -1;
  std::optional<double> min_average_speed;
  /// speed_sweep (speed_sweep.h): one plain run per speed bound, each in
  /// place of min_average_speed; empty: none.
  std::vector<double> speed_sweep;
  std::optional<std::pair<double, double>> total_duration;
  /// coordinate_bounds: coordinate index -> [min, max] at every knot of every
  /// mode (intersected with the joint limits; e.g. the climb's bent knees).
  std::map<int, std::pair<double, double>> coordinate_bounds;
  StateConstraint initial, final;
  // seeding and solving
  double input_amplitude = 0.0;  ///< std. dev. of the white-noise input guess
  /// initial_guess.states: keyframes: the states from each mode's nominal pose
  /// to the next's (transcription::seedKeyframeGuess); nominal (false): constant.
  bool keyframe_guess = false;
  /// initial_guess.from_method: method -> the method whose best plan of the
  /// same run seeds its sub-runs (transcription::seedFromPlan, plus each
  /// seed's white noise of input_amplitude on the inputs); the others start
  /// from the nominal pose (seedNominalGuess).
  std::map<transcription::Method, transcription::Method> seed_from_method;
  int seeds = 1;                 ///< K per method
  int workers = 0;               ///< 0: one per core
  nlp::IpoptOptions ipopt;
  bool accept_acceptable = false;
  /// solver.variable_scaling (forces, inputs): IpoptOptions::variable_scaling
  /// from Transcription::variableScaling per sub-run; absent: none.
  std::optional<std::pair<double, double>> variable_scaling;
  double success_violation = 1e-6;  ///< largest constraint violation of a success
  // the open-loop accuracy check (absent: not run)
  std::optional<reference::IdaOptions> open_loop;
  AuditConfig audit;  ///< `audit:` (audit_config.h; `guards:` goes into options)
  GaitConfig gait;    ///< `gait:`, `gait_bounds:` (gait_config.h)
  /// `refinement:` (refinement_config.h): mesh refinement of every sub-run; none: one solve.
  std::optional<transcription::RefinementOptions> refinement;
};

/// The experiment's schema (validated by the runner on every tier).
const Schema& trajectoryOptimizationSchema();

/// Reads every key of `cfg` (marks them used), checks names and bounds, and
/// builds each method's transcription once (then drops it): InputError
/// "<file>: <key path>: <what>" for anything wrong, before any solve.
TrajectoryProblem parseTrajectoryProblem(const Config& cfg);

/// The problem of tier `tier` of the trajectory_optimization config file
/// `path`, exactly as `dircon run` parses it (the schema, then every check of
/// parseTrajectoryProblem), robots found as the CLI finds them
/// (runner.h, robotSearchPath, `robots` searched first). Tests, benchmarks,
/// `dircon audit` / `kinematics` and users' programs build the paper's
/// problems with it from the configs in experiments/, so each problem is
/// defined once. InputError naming the file and key.
TrajectoryProblem loadTrajectoryProblem(const std::string& path, const std::string& tier,
                                        const std::vector<std::string>& robots = {});

/// The NLP of one sub-run: the transcription of `method` with the costs,
/// periodicity, speed, duration and state constraints of `p` (no initial
/// guess yet: transcription::seedNominalGuess). Throws ArgumentError as
/// the Transcription does (parseTrajectoryProblem has already caught those).
std::unique_ptr<transcription::Transcription> buildTranscription(const TrajectoryProblem& p,
                                                                 transcription::Method method);
/// The same on another mesh of p's modes (e.g. transcription::withKnots(p.modes, knots)).
std::unique_ptr<transcription::Transcription> buildTranscription(const TrajectoryProblem& p, transcription::Method method,
                                                                 const std::vector<transcription::ModeSpec>& modes);

}  // namespace dircon::experiment
