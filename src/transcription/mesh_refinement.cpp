#include "transcription/mesh_refinement.h"

#include <algorithm>
#include <ostream>

#include "common/error.h"
#include "transcription/initial_guess.h"
#include "transcription/plan_trajectory.h"

namespace dircon::transcription {
namespace {

bool positiveFinite(double v) { return std::isfinite(v) && v > 0.0; }

/// The part-wise max over one mode's segments (0 without segments); NaN if any entry is NaN.
trajectory::SegmentError modeMax(const trajectory::ModeSegmentErrors& mode) {
  trajectory::SegmentError out;
  for (const auto& s : mode.segments) {
    if (std::isnan(s.position) || std::isnan(s.velocity)) return {NAN, NAN};
    out.position = std::max(out.position, s.position);
    out.velocity = std::max(out.velocity, s.velocity);
  }
  return out;
}

void checkEstimateShape(const trajectory::PlanSegmentErrors& e, const trajectory::Trajectory& plan) {
  if (static_cast<int>(e.size()) != plan.numModes())
    throw ArgumentError("refineMesh: the estimate has " + std::to_string(e.size()) + " modes, the plan " +
                        std::to_string(plan.numModes()));
  for (int j = 0; j < plan.numModes(); ++j) {
    const auto segments = static_cast<Eigen::Index>(e[j].segments.size());
    if (segments != plan.mode(j).knot_times.size() - 1)
      throw ArgumentError("refineMesh: the estimate of mode '" + plan.mode(j).name + "' has " +
                          std::to_string(segments) + " segments, the plan " +
                          std::to_string(plan.mode(j).knot_times.size() - 1));
  }
}

/// Solves `tr` and records the round.
RefinementRound solveRound(const RefinementProblem& problem, const Transcription& tr, const std::vector<int>& knots,
                           nlp::SolveResult* result) {
  RoundSolve s = problem.solve(tr);
  RefinementRound r;
  r.knots = knots;
  r.success = s.success;
  r.status = s.status;
  r.cost = s.result.cost;
  r.max_violation = s.result.max_violation;
  r.cpu_seconds = s.result.cpu_total;
  r.wall_seconds = s.result.seconds_total;
  r.iterations = s.result.iterations;
  *result = std::move(s.result);
  return r;
}

/// The estimate of a round's plan into `round` and `out`; false (with `why`) if it failed.
bool estimateRound(const RefinementProblem& problem, const trajectory::Trajectory& plan,
                   const RefinementOptions& options, RefinementRound& round, trajectory::PlanSegmentErrors& out,
                   std::string& why) {
  try {
    out = problem.estimate(plan);
  } catch (const std::exception& e) {
    why = std::string("the estimator failed: ") + e.what();
    return false;
  }
  checkEstimateShape(out, plan);
  round.max_position_estimate = round.max_velocity_estimate = 0.0;
  for (size_t j = 0; j < out.size(); ++j) {
    const trajectory::SegmentError m = modeMax(out[j]);
    if (std::isnan(m.position)) {
      why = "the estimate of mode '" + out[j].mode + "' is NaN";
      return false;
    }
    round.max_position_estimate = std::max(round.max_position_estimate, m.position);
    round.max_velocity_estimate = std::max(round.max_velocity_estimate, m.velocity);
    if (m.position > options.position_tol || m.velocity > options.velocity_tol)
      round.over_tolerance.push_back(static_cast<int>(j));
  }
  if (problem.replay) round.max_replay_deviation = problem.replay(plan);
  return true;
}

/// The next mesh: every mode over tolerance refined (refinedKnots); the others kept.
std::vector<int> nextKnots(const RefinementRound& round, const trajectory::PlanSegmentErrors& estimate,
                           const RefinementOptions& options) {
  std::vector<int> knots = round.knots;
  for (int j : round.over_tolerance) {
    const trajectory::SegmentError m = modeMax(estimate[j]);
    const double ratio = std::max(m.position / options.position_tol, m.velocity / options.velocity_tol);
    knots[j] = refinedKnots(knots[j], ratio, options);
  }
  return knots;
}

void logRound(std::ostream* log, int index, const RefinementRound& r) {
  if (!log) return;
  *log << "refinement round " << index << ": knots";
  for (int K : r.knots) *log << " " << K;
  *log << ", " << r.status << ", " << r.iterations << " iterations, " << r.cpu_seconds << " s CPU, cost " << r.cost;
  if (!std::isnan(r.max_position_estimate))
    *log << ", max estimate " << r.max_position_estimate << " (q) " << r.max_velocity_estimate << " (v)";
  if (r.max_replay_deviation) *log << ", max replay deviation " << *r.max_replay_deviation;
  *log << ", " << r.over_tolerance.size() << " mode(s) over tolerance\n";
}

}  // namespace

void checkRefinementOptions(const RefinementOptions& o) {
  const auto fail = [](const std::string& field, const std::string& what) {
    throw ArgumentError("RefinementOptions::" + field + ": " + what);
  };
  if (!positiveFinite(o.position_tol)) fail("position_tol", "must be positive and finite");
  if (!positiveFinite(o.velocity_tol)) fail("velocity_tol", "must be positive and finite");
  if (o.max_rounds < 1) fail("max_rounds", "must be at least 1");
  if (o.max_knots < 2) fail("max_knots", "must be at least 2");
  if (!positiveFinite(o.order)) fail("order", "must be positive and finite");
  if (!(std::isfinite(o.min_growth) && o.min_growth > 1.0)) fail("min_growth", "must be finite and > 1");
  if (!(std::isfinite(o.max_growth) && o.max_growth >= o.min_growth)) fail("max_growth", "must be finite and >= min_growth");
}

int refinedKnots(int K, double ratio, const RefinementOptions& o) {
  const double growth = std::pow(ratio, 1.0 / o.order);
  const double clamped = std::isnan(growth) ? o.min_growth : std::clamp(growth, o.min_growth, o.max_growth);
  return static_cast<int>(std::min<double>(o.max_knots, 1.0 + std::ceil((K - 1) * clamped)));
}

std::vector<ModeSpec> withKnots(std::vector<ModeSpec> modes, const std::vector<int>& knots) {
  if (knots.size() != modes.size())
    throw ArgumentError("withKnots: " + std::to_string(knots.size()) + " knot counts for " +
                        std::to_string(modes.size()) + " modes");
  for (size_t j = 0; j < modes.size(); ++j) {
    if (knots[j] < 2) throw ArgumentError("withKnots: mode '" + modes[j].name + "' needs at least 2 knots");
    const double scale = (modes[j].num_knots - 1.0) / (knots[j] - 1.0);
    modes[j].num_knots = knots[j];
    modes[j].h *= scale;
    modes[j].h_min *= scale;
    modes[j].h_max *= scale;
  }
  return modes;
}

std::string toString(RefinementStatus s) {
  switch (s) {
    case RefinementStatus::kTolerancesMet: return "tolerances_met";
    case RefinementStatus::kMaxRounds: return "max_rounds";
    case RefinementStatus::kKnotCap: return "knot_cap";
    case RefinementStatus::kSolveFailed: return "solve_failed";
    case RefinementStatus::kEstimateFailed: return "estimate_failed";
  }
  return "unknown";
}

bool RefinementResult::success() const {
  return status == RefinementStatus::kTolerancesMet || status == RefinementStatus::kMaxRounds ||
         status == RefinementStatus::kKnotCap;
}

RefinementResult refineMesh(const RefinementProblem& problem, const RefinementOptions& options, std::ostream* log) {
  checkRefinementOptions(options);
  for (int K : problem.coarse_knots)
    if (K > options.max_knots)
      throw ArgumentError("refineMesh: a coarse mode has " + std::to_string(K) + " knots, above max_knots " +
                          std::to_string(options.max_knots));
  RefinementResult out;
  std::vector<int> knots = problem.coarse_knots;
  std::optional<trajectory::Trajectory> previous;
  for (int round = 0;; ++round) {
    out.transcription = problem.build(knots);
    if (previous) seedFromPlan(*out.transcription, *previous, 0, 0.0, nullptr);
    else problem.seed(*out.transcription);
    RefinementRound r = solveRound(problem, *out.transcription, knots, &out.solve);
    // Continuation: a round solved at its knots but off the manifold between
    // them is an error of its mesh, which the next round refines from it.
    const bool continuable = !r.success && round < options.max_rounds &&
                             out.solve.status == nlp::SolverStatus::kOffManifoldBetweenKnots;
    if (!r.success && !continuable) {
      out.status = RefinementStatus::kSolveFailed;
      out.message = "round " + std::to_string(round) + ": " + r.status;
      out.rounds.push_back(std::move(r));
      logRound(log, round, out.rounds.back());
      return out;
    }
    previous = planTrajectory(*out.transcription, out.solve.z);
    std::string why;
    const bool estimated = estimateRound(problem, *previous, options, r, out.estimate, why);
    out.rounds.push_back(r);
    logRound(log, round, r);
    if (!estimated) {
      out.status = RefinementStatus::kEstimateFailed;
      out.message = "round " + std::to_string(round) + ": " + why;
      return out;
    }
    const std::vector<int> next = nextKnots(r, out.estimate, options);
    if (continuable && next != knots) {
      knots = next;
      continue;
    }
    if (!r.success) {  // off the manifold and nothing left to refine
      out.status = RefinementStatus::kSolveFailed;
      out.message = "round " + std::to_string(round) + ": " + r.status;
      return out;
    }
    if (r.over_tolerance.empty()) out.status = RefinementStatus::kTolerancesMet;
    else if (next == knots) out.status = RefinementStatus::kKnotCap;
    else if (round == options.max_rounds) out.status = RefinementStatus::kMaxRounds;
    else {
      knots = next;
      continue;
    }
    out.message = toString(out.status) + " after round " + std::to_string(round);
    return out;
  }
}

}  // namespace dircon::transcription
