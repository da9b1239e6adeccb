#pragma once
// The project's one status enum for NLP solves (OSQP style). Every Ipopt
// return code maps to exactly one of these; only kSolved (and, when the
// caller allows it, kSolvedToAcceptableLevel) may be presented as a result.
// The last two are set after an Ipopt success by the transcription's
// post-solve check; they are failures.
#include <string>

namespace dircon::nlp {

enum class SolverStatus {
  kSolved,                   ///< converged to the requested tolerance
  kSolvedToAcceptableLevel,  ///< converged to Ipopt's "acceptable" tolerance only
  kInfeasible,               ///< locally infeasible (constraints cannot be met)
  kMaxIterations,            ///< iteration limit reached
  kMaxTime,                  ///< time limit reached
  kSearchDirectionTooSmall,
  kDiverging,                ///< iterates diverging
  kRestorationFailed,
  kErrorInStepComputation,
  kNotEnoughDegreesOfFreedom,
  kFeasiblePointFound,       ///< Ipopt's square-problem "feasible point found": not an optimum
  kInvalidProblem,           ///< bad problem definition / invalid option / invalid number
  kUserStop,
  kInternalError,            ///< anything else reported by Ipopt
  kNotRun,
  // Ipopt reported success, but the post-solve manifold check
  // (transcription/manifold_check.h) rejects the plan:
  kConstraintViolated,       ///< an active constraint row (any, not only the imposed ones) fails at a knot
  kOffManifoldBetweenKnots,  ///< knots on the manifold, but the path leaves it between them (eq. 10 bound)
  kNotPeriodic,              ///< a periodic cycle's x_0 is not M x_end on some row (periodic.h)
};

std::string toString(SolverStatus status);
/// True for kSolved, or for kSolvedToAcceptableLevel if accept_acceptable.
bool isSuccess(SolverStatus status, bool accept_acceptable = false);

}  // namespace dircon::nlp
