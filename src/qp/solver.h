#pragma once
// Dense convex QP solver: the dual active-set method of Goldfarb and Idnani
// (Math. Programming 27, 1983), with the numerically stable J = L⁻ᵀQ, R
// updates by Givens rotations, warm started from a previous active set.
//
// Problem (see problem.h):  min ½xᵀHx + gᵀx  s.t.  A_eq x = b_eq,
// c_lo ≤ Cx ≤ c_hi,  x_lo ≤ x ≤ x_hi.
//
// Method. Every constraint is written one-sided, nᵢᵀx ≥ bᵢ (a two-sided row
// gives up to two, with normals ±Cᵢ/‖Cᵢ‖, so that nᵢᵀx − bᵢ is a Euclidean
// distance), and equalities nᵢᵀx = bᵢ. With H = LLᵀ (Eigen::LLT) and the
// active normals N_A (n×q), the solver keeps
//     L⁻¹N_A = Q [R; 0],   J = L⁻ᵀQ = [J₁ J₂]   (J n×n, R q×q upper triangular),
// so that JᵀHJ = I, J₁ᵀN_A = R and J₂ᵀN_A = 0. Starting from the
// unconstrained minimiser x = −H⁻¹g (dual feasible, u = ∅), it
//   1. adds the equalities (a dependent equality, ‖J₂ᵀnᵢ‖ ≤ tol‖Jᵀnᵢ‖, is
//      dropped if consistent with the others and reported as infeasible if
//      not), then the warm-start constraints, then releases those whose
//      multiplier is negative, one at a time (x stays the minimiser on the
//      current face: x = J₁R⁻ᵀb_A − J₂J₂ᵀg, u = R⁻¹J₁ᵀ(Hx + g));
//   2. picks the most violated inactive inequality p; with the primal
//      direction z = J₂J₂ᵀn_p and the dual direction r = R⁻¹J₁ᵀn_p takes the
//      step t = min(t₁, t₂), t₂ = −(n_pᵀx − b_p)/(zᵀn_p) (full step: p becomes
//      active), t₁ = min_{j: r_j > 0} u_j/r_j (partial step: j is released);
//      if z = 0 and no r_j > 0 the problem is infeasible;
//   3. stops when no inactive inequality is violated by more than
//      feasibility_tol·(1 + |bᵢ|).
// The dual objective rises monotonically; every iterate is the minimiser of
// f on its active face, so the result is optimal as soon as it is feasible.
//
// Semidefinite H. Goldfarb–Idnani needs H ≻ 0. If the Cholesky factor of H
// fails or is numerically singular, the solver (a) stops with kNonConvex if
// the smallest eigenvalue is below −nonconvex_tol·max|λ|; (b) otherwise uses
// H + ρA_eqᵀA_eq and g − ρA_eqᵀb_eq, which has the same minimisers on the
// feasible set and is positive definite whenever H is on null(A_eq) (the
// typical case of eq. (24): dynamics fix v̇ given u and β); (c) if that is
// still singular, runs the proximal-point iteration
//     x_{k+1} = argmin f(x) + (ε/2)‖x − x_k‖²  over the feasible set,
// each subproblem warm started from the previous active set, until
// ‖x_{k+1} − x_k‖∞ ≤ prox_tol·(1 + ‖x‖∞); it stops with kUnbounded when the
// step d = x_{k+1} − x_k is a recession direction certificate (Hd = 0,
// A_eq d = 0, d moves only towards infinite sides, gᵀd < 0).
//
// Multipliers (returned in the original scaling) satisfy the KKT conditions
//     Hx + g = A_eqᵀ y + Cᵀ z + w,
// with z_i ≥ 0 on an active lower side, z_i ≤ 0 on an active upper side,
// z_i = 0 on an inactive row; w likewise for the bounds; y free.
#include <memory>
#include <string>

#include <Eigen/Core>

#include "qp/problem.h"
#include "qp/status.h"

namespace dircon::qp {

struct Settings {
  /// Inequality nᵢᵀx ≥ bᵢ (normalised rows) counts as satisfied when
  /// nᵢᵀx − bᵢ ≥ −feasibility_tol·(1 + |bᵢ|); equalities the same in |·|.
  double feasibility_tol = 1e-10;
  /// A constraint is linearly dependent on the active ones when
  /// ‖J₂ᵀnᵢ‖ ≤ dependency_tol·‖Jᵀnᵢ‖.
  double dependency_tol = 1e-10;
  /// H is non-convex when λ_min(H) < −nonconvex_tol·max|λ(H)|.
  double nonconvex_tol = 1e-10;
  /// Active-set changes (adds plus drops) allowed per solve; 0 means
  /// 10·(n + number of one-sided constraints) + 100.
  int max_iterations = 0;
  /// Proximal weight ε = prox_weight·max(1, λ_max(H)) for semidefinite H.
  double prox_weight = 1e-4;
  /// Proximal rounds stop when ‖x_{k+1} − x_k‖∞ ≤ prox_tol·(1 + ‖x‖∞); the
  /// stationarity residual of the original problem is then ε‖x_{k+1} − x_k‖.
  double prox_tol = 1e-10;
  int max_prox_iterations = 2000;
};

struct Result {
  Status status = Status::kNotRun;
  std::string message;  ///< what was found, e.g. which equality is inconsistent
  Eigen::VectorXd x;    ///< the minimiser; meaningful only if status == kOptimal
  double objective = 0.0;  ///< ½xᵀHx + gᵀx at x
  Eigen::VectorXd y;  ///< m_eq, multipliers of A_eq x = b_eq
  Eigen::VectorXd z;  ///< m_in, multipliers of the rows of C (sign gives the side)
  Eigen::VectorXd w;  ///< n (0 without bounds), multipliers of the bounds
  ActiveSet active_set;  ///< pass to the next solve as its warm start
  int iterations = 0;        ///< active-set changes (adds + drops) in step 2, all proximal rounds
  /// Constraints added and released while installing the warm start (on the
  /// proximal path also each round's start from the previous round's active set).
  int warm_start_changes = 0;
  int prox_iterations = 0;   ///< proximal rounds (0 when H, or H + ρA_eqᵀA_eq, is definite)
  double max_violation = 0.0;  ///< Problem::maxViolation(x), unscaled
};

/// Mutable scratch of the solver (factorisations, J, R, the standard form),
/// kept from one solve to the next so that a control loop solving QPs of one
/// size does not allocate (Model / Data style: one Workspace per thread or
/// per controller; solves on different workspaces may run in parallel).
class Workspace {
 public:
  Workspace();
  ~Workspace();
  Workspace(Workspace&&) noexcept;
  Workspace& operator=(Workspace&&) noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend Result solve(const Problem&, const Settings&, const ActiveSet*, Workspace&);
};

/// Solves the QP. Never throws on bad input or solver failure: the status
/// and message say it. `warm` (may be null) is the active set of a previous,
/// similar problem; entries that are dependent or not satisfiable are dropped.
Result solve(const Problem& problem, const Settings& settings, const ActiveSet* warm, Workspace& workspace);
/// The same with a temporary Workspace (allocates its matrices on every call).
Result solve(const Problem& problem, const Settings& settings = {}, const ActiveSet* warm = nullptr);

}  // namespace dircon::qp
