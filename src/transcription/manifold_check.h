#pragma once
// The post-solve check of a transcription's plan against the constraint
// manifold. Ipopt's "solved" only says that the imposed rows hold; it does
// not see rows that were never imposed (rank drops, dropped rows) nor what
// the path does between the knots. After every solve:
//
// 1. Knots, every row of the active set (not only the independent rows that
//    were imposed), for the quantities the method imposes (DIRCON and naive
//    HS: φ, ψ = Jv, α = J̇v + J f̄, eqs. 3-5; backward Euler: φ; Baumgarte HS:
//    its stabilised α + 2aψ + a²(φ − φ_target)). φ's targets come from the
//    constraint definitions (transcription.h, RowDefinition); a tangential
//    contact row must keep its first knot's value over the mode (no slip).
//    Worst |residual| > knot_tol  →  nlp::SolverStatus::kConstraintViolated.
//
//    Jumps between modes (eqs. 15-16): q⁺ = q⁻; after an impact the impulse
//    map H(q⁻)(v⁺ − v⁻) − J(q⁻)ᵀΛ (relative to max(1, ‖H v⁻‖∞)) and every
//    row of J(q⁺)v⁺; without an impact v⁺ = v⁻. Same tolerance and status.
//
// 2. Between the knots, φ on every row at the segment midpoints: the
//    collocation point q_c of the Hermite spline (DIRCON, naive HS), the
//    chord midpoint ½(q_k + q_{k+1}) for backward Euler (Baumgarte: not
//    checked, it does not hold φ at the knots either). On a smooth solution
//    eq. (10) gives φ(q_c) ≈ h⁴/384 · J q⁽⁴⁾ (coefficient measured in the
//    convergence experiment; the paper prints 233/1142), and the chord
//    midpoint of a first-order plan is off by ≈ h²/8 · J q̈. Per segment the
//    prediction p_k uses q⁽⁴⁾ ≈ Δ²a/h² from the knot accelerations
//    a_k = f̄(x_k, u_k, λ_k) (backward Euler: q̈ ≈ a_{k+1}), p_k = c(h) s_k
//    with c(h) = h⁴/384 (chord: h²/8) and s_k = ‖J q⁽⁴⁾‖∞ (‖J q̈‖∞). A
//    spurious plan inflates its own local estimate, so the bound uses the
//    plan's typical (median) prediction, one bound for every mode:
//        bound = colloc_abs_tol + colloc_safety · median_k p_k.
//    Known limit (issue 18, measured in src/transcription/README.md): refining
//    one mode lowers the median for every mode, so refined plans are rejected
//    in their unrefined modes. Two per-mode rules were tried (the mode's own
//    median p_k; the mode's c(h_j) × the plan's median s_k): the first rejects
//    all three coarse full-tier walk plans, the second still rejects round 1
//    of the refined walk and a walk test's coarse plan, so the plan-wide rule
//    stays until a rule is found that passes both.
//    Worst |φ| of mode j > bound  →  nlp::SolverStatus::kOffManifoldBetweenKnots.
//
// 4. Periodicity (periodic.h): if the transcription has it, every row of
//    x_0 − M x_end (all but the forward position rows), whether imposed or
//    not. Worst |row| > periodic_tol  →  nlp::SolverStatus::kNotPeriodic.
//
// 3. DIRCON's velocity correction γ̄ (eq. 11: J(q_c)ᵀγ̄ = O(h³)): the
//    correction it would make through the regular J(q_k) of its segment's
//    first knot, relative to the plan's speed,
//        gamma_velocity_ratio = max_k ‖J(q_k)ᵀγ̄_k‖∞ / max(max_k ‖v_k‖∞, v_floor).
//    Above gamma_tol  →  nlp::SolverStatus::kOffManifoldBetweenKnots (a path
//    through a singular J(q_c), e.g. a pendulum bob through its pivot, needs
//    an unbounded γ̄).
#include <string>
#include <vector>

#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"

namespace dircon::transcription {

struct ManifoldCheckOptions {
  double knot_tol = 1e-6;        ///< absolute, on every row of φ, ψ, α at the knots
  double colloc_abs_tol = 1e-6;  ///< absolute floor of the between-knots bound
  double colloc_safety = 100.0;  ///< κ: multiple of the median eq.-(10) prediction
  double gamma_tol = 0.1;        ///< bound on gamma_velocity_ratio
  double v_floor = 1e-3;         ///< speed scale floor of gamma_velocity_ratio
  double periodic_tol = 1e-6;    ///< absolute, on every row of x_0 − M x_end (m, rad, m/s, rad/s)
};

/// The between-knots check of one mode, against its own bound.
struct ModeBetweenKnots {
  std::string mode;
  double residual = 0.0;            ///< worst |φ| row at its collocation points (chord midpoints)
  std::string worst;
  std::vector<double> predictions;  ///< p_k = c(h) s_k per segment (eq. 10 / chord prediction)
  double prediction = 0.0;          ///< c(h_j) · the plan's median s_k
  double bound = 0.0;               ///< colloc_abs_tol + colloc_safety · prediction
};

struct ManifoldCheck {
  double knot_residual = 0.0;     ///< worst imposed-quantity row at a knot (all rows)
  std::string knot_worst;         ///< e.g. "mode 'stance' knot 4: psi row 2"
  /// Between the knots, of the mode whose worst |φ| is the largest fraction
  /// of its own bound (all three from that mode):
  double colloc_residual = 0.0;   ///< worst |φ| row between the knots
  double colloc_prediction = 0.0; ///< that mode's prediction (ModeBetweenKnots::prediction)
  double colloc_bound = 0.0;      ///< the bound the residual was held to
  std::string colloc_worst;
  std::vector<ModeBetweenKnots> between;  ///< per mode with constraints (empty for Baumgarte)
  bool checked_periodic = false;  ///< the transcription has periodicity rows
  double periodic_residual = 0.0; ///< worst |row| of x_0 − M x_end
  std::string periodic_worst;     ///< e.g. "x_0 - M x_end row q[right_knee]"
  bool periodic_ok() const { return !(periodic_residual > periodic_tol_used); }
  double gamma_max = 0.0;         ///< max_k ‖γ̄_k‖∞ (DIRCON)
  double gamma_velocity_ratio = 0.0;
  bool checked_between = false;   ///< false for Baumgarte (nothing to compare)
  bool knots_ok() const { return !(knot_residual > knot_tol_used); }
  bool between_ok() const {
    return !(colloc_residual > colloc_bound) && !(gamma_velocity_ratio > gamma_tol_used);
  }
  double knot_tol_used = 0.0, gamma_tol_used = 0.0, periodic_tol_used = 0.0;
  /// One line for logs.
  std::string summary() const;
};

/// Checks the plan z of `tr` (every mode). Throws ArgumentError on a wrong size.
ManifoldCheck checkManifold(const Transcription& tr, const Eigen::VectorXd& z,
                            const ManifoldCheckOptions& options = {});

/// The status of a plan after the check: a success (kSolved or
/// kSolvedToAcceptableLevel) that fails it becomes kConstraintViolated
/// (knots), kNotPeriodic or kOffManifoldBetweenKnots, in that order; any
/// other status is kept.
nlp::SolverStatus applyCheck(nlp::SolverStatus ipopt_status, const ManifoldCheck& check);

/// Solves tr's NLP with Ipopt, then checks the plan. A success (kSolved or
/// kSolvedToAcceptableLevel) that fails the check becomes
/// kConstraintViolated or kOffManifoldBetweenKnots, with the reason appended
/// to the message; other statuses are kept. `check` (may be null) receives
/// the check, which is run whatever the status.
nlp::SolveResult solveAndCheck(const Transcription& tr, const nlp::IpoptOptions& ipopt,
                          const ManifoldCheckOptions& options = {}, ManifoldCheck* check = nullptr);

}  // namespace dircon::transcription
