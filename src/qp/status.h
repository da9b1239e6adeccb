#pragma once
// The dense QP solver's one status enum. Only kOptimal carries a solution;
// every other status comes with a message saying what was found.
#include <string>

namespace dircon::qp {

enum class Status {
  kOptimal,         ///< KKT point found: primal feasible to Settings::feasibility_tol, multipliers of the right sign
  kInfeasible,      ///< the constraints have no common point (inconsistent equalities or an empty polyhedron)
  kUnbounded,       ///< H is only semidefinite and a recession direction d (Hd = 0, feasible ray) has gᵀd < 0
  kMaxIterations,   ///< the active-set (or proximal) iteration limit was reached
  kNonConvex,       ///< H has a negative eigenvalue (beyond the tolerance)
  kInvalidInput,    ///< wrong dimensions, NaN, lower > upper, non-symmetric H; nothing was solved
  kNumericalError,  ///< a factorisation failed on a problem that passed the checks (e.g. overflow), or the
                    ///< active constraints still had a residual above feasibility_tol after the refinements
                    ///< (ill-conditioned H; the message and Result::max_violation give the residual)
  kNotRun,
};

std::string toString(Status status);

}  // namespace dircon::qp
