#pragma once
// Error-driven mesh refinement with continuation (issue 18). Knots are
// uniform per mode (ModeSpec::num_knots K, one h per mode), so refining a
// mode means raising its K. Round 0 solves the coarse mesh from the caller's
// seed; after each successful round the plan's per-segment error estimate
// (any estimator, e.g. transcription::estimateSegmentErrors) is compared with
// the tolerances, every mode whose largest segment error exceeds them gets
// more knots (refinedKnots), the new mesh is seeded from the previous plan
// (seedFromPlan, no input noise) and solved again. It stops when every mode
// meets the tolerances, after max_rounds refinement rounds, when every mode
// over tolerance is at max_knots, or at the first failed solve or estimate
// (continuation: a round Solved at its knots but off the manifold between
// them, kOffManifoldBetweenKnots, is refined from like a success, since that
// error is its mesh's; it fails the result only as the last round or where
// no mode can be refined); a failure is the result's status, and the plan of an earlier round is then
// not offered as the result. Design notes and measurements:
// src/transcription/README.md, "Mesh refinement".
#include <cmath>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "trajectory/segment_error.h"
#include "trajectory/trajectory.h"

namespace dircon::transcription {

struct RefinementOptions {
  double position_tol = 1e-3;  ///< [m|rad]: largest position error of any segment of a mode
  double velocity_tol = 1e-2;  ///< [m/s|rad/s]: the same for the velocity
  int max_rounds = 3;          ///< refinement rounds after the coarse solve (>= 1)
  int max_knots = 200;         ///< K of any mode, at most (>= every mode's coarse K)
  /// p of the error model e ∝ h^p behind refinedKnots (the one-step error
  /// of a third-order Hermite–Simpson plan is O(h^4) to O(h^5); 4 errs on
  /// the side of more knots).
  double order = 4.0;
  /// The factor on the segments (K − 1) of a refined mode, clamped to
  /// [min_growth, max_growth]: at least this much finer, so that a round is
  /// never wasted on a mesh barely finer than the last ...
  double min_growth = 1.5;
  /// ... and at most this much, so that one bad estimate (e.g. an unstable
  /// segment's blow-up, +∞) cannot ask for an enormous mesh in one step.
  double max_growth = 4.0;
};

/// Throws ArgumentError naming the field unless the tolerances are positive
/// and finite, max_rounds >= 1, max_knots >= 2, order > 0 and 1 < min_growth
/// <= max_growth (all finite).
void checkRefinementOptions(const RefinementOptions& options);

/// The new K of a mode with K knots whose largest segment error is `ratio`
/// times its tolerance (max of position / position_tol and velocity /
/// velocity_tol; > 1 when it is refined):
///   K_new = 1 + ceil((K − 1) · clamp(ratio^(1/order), min_growth, max_growth)),
/// at most max_knots (so possibly K itself, when K is at the cap).
int refinedKnots(int K, double ratio, const RefinementOptions& options);

/// `modes` with mode j at knots[j]: each time step scaled by (K_j − 1) /
/// (knots[j] − 1) (h, h_min, h_max), so that the mode's duration, its bounds
/// and its initial guess stay those of the coarse mesh. ArgumentError if the
/// sizes differ or a K is below 2.
std::vector<ModeSpec> withKnots(std::vector<ModeSpec> modes, const std::vector<int>& knots);

/// One round's solve as the caller judges it (e.g. solveAndCheck, then its
/// own success rule: status and violation).
struct RoundSolve {
  nlp::SolveResult result;
  bool success = false;
  std::string status;  ///< "ok", or why the round failed
};

struct RefinementProblem {
  std::vector<int> coarse_knots;  ///< round 0's K per mode
  /// The transcription of the problem at the given K per mode (with costs
  /// and constraints; no initial guess needed).
  std::function<std::unique_ptr<Transcription>(const std::vector<int>& knots)> build;
  /// Round 0's initial guess (e.g. seedNominalGuess).
  std::function<void(Transcription&)> seed;
  std::function<RoundSolve(const Transcription&)> solve;
  /// The per-segment error of a solved plan: one entry per mode, K − 1
  /// segments each (+∞ is an unbounded error; NaN fails the round).
  std::function<trajectory::PlanSegmentErrors(const trajectory::Trajectory&)> estimate;
  /// Optional: a reference figure per round (e.g. the largest IDA segment
  /// replay deviation), only recorded; none if it could not be computed.
  std::function<std::optional<double>(const trajectory::Trajectory&)> replay;
};

enum class RefinementStatus {
  kTolerancesMet,   ///< every mode's segments within both tolerances
  kMaxRounds,       ///< max_rounds refinement rounds done, some mode still over
  kKnotCap,         ///< every mode still over tolerance is at max_knots
  kSolveFailed,     ///< a round's solve failed (RefinementRound::status says why)
  kEstimateFailed,  ///< the estimator threw or gave NaN
};
std::string toString(RefinementStatus status);

struct RefinementRound {
  std::vector<int> knots;  ///< K per mode
  bool success = false;    ///< the round's solve succeeded (RoundSolve::success)
  std::string status;      ///< RoundSolve::status
  double cost = 0.0, max_violation = 0.0, cpu_seconds = 0.0, wall_seconds = 0.0;
  int iterations = 0;
  /// Largest estimate over every segment of every mode; NaN if not estimated.
  double max_position_estimate = NAN, max_velocity_estimate = NAN;
  std::optional<double> max_replay_deviation;  ///< RefinementProblem::replay, if given and computed
  std::vector<int> over_tolerance;             ///< modes whose estimate exceeds a tolerance
};

struct RefinementResult {
  RefinementStatus status = RefinementStatus::kSolveFailed;
  std::string message;                  ///< what stopped it, in words
  std::vector<RefinementRound> rounds;  ///< round 0 is the coarse solve
  /// The last round's transcription and solve: its z is the result when
  /// success(); after a failure it is the failed round's, never an earlier plan.
  std::unique_ptr<Transcription> transcription;
  nlp::SolveResult solve;
  trajectory::PlanSegmentErrors estimate;  ///< of the last plan estimated
  /// The last round solved and was estimated (kTolerancesMet, kMaxRounds or kKnotCap).
  bool success() const;
  std::vector<int> knots() const { return rounds.empty() ? std::vector<int>{} : rounds.back().knots; }
};

/// Runs the rounds (see the top of this file). Writes one line per round to
/// `log` unless it is null. Throws ArgumentError for bad options, a
/// coarse K above max_knots, or an estimate whose modes or segment counts are
/// not those of the plan (an estimator's bug); solver and estimator failures
/// are statuses.
RefinementResult refineMesh(const RefinementProblem& problem, const RefinementOptions& options, std::ostream* log);

}  // namespace dircon::transcription
