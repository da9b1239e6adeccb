#pragma once
// The project's one status enum for NLP solves (OSQP style). Every Ipopt
// return code maps to exactly one of these; only kSolved (and, when the
// caller allows it, kSolvedToAcceptableLevel) may be presented as a result.
#include <string>

namespace dircon::transcription {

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
  kInvalidProblem,           ///< bad problem definition / invalid option / invalid number
  kUserStop,
  kInternalError,            ///< anything else reported by Ipopt
  kNotRun,
};

std::string toString(SolverStatus status);
/// True for kSolved, or for kSolvedToAcceptableLevel if accept_acceptable.
bool isSuccess(SolverStatus status, bool accept_acceptable = false);

}  // namespace dircon::transcription
