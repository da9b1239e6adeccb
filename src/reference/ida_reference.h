#pragma once
// High-accuracy reference integration of the constrained dynamics with
// SUNDIALS 6.4 IDA (variable-order BDF for DAEs).
//
// Formulation and IDA set-up: the stabilised index-2 GGL DAE of the
// constrained dynamics (paper eqs. 1-5) as integrated by IdaStepper
// (ida_stepper.h), here with every row of the set held (no sliding
// contacts), so W = G = J_r:
//
//   F_q = q̇ - v - J_r(q)ᵀ μ                   = 0   (nq)    differential
//   F_v = H(q) v̇ + C(q, v) - B u(t) - J_r(q)ᵀ λ_r = 0   (nv)    differential
//   F_φ = φ_r(q) - φ_r(q0)                    = 0   (r)     μ algebraic
//   F_ψ = J_r(q) v                            = 0   (r)     λ_r algebraic
//
// φ stacks the loop constraints and the contact points' world positions along
// the model's constraint axes (constraints.h); contacts are held where they
// are at t0. The exact solution has μ ≡ 0; μ only absorbs the drift of φ that
// the index-2 velocity constraint alone would allow, so both φ and J v are
// enforced at every step (no Baumgarte gains).
//
// Rank-deficient J (e.g. a planar biped holding toe and heel of both feet:
// d = 8 rows, rank 6): the r = rank J independent rows are chosen once at the
// initial state by multibody::independentRows (pivoted Gram-Schmidt, the
// same choice constrainedForwardDynamics and DIRCON make) with the tolerance
// kRankTolerance of multibody/kkt.h, and only those rows are integrated (J_r, φ_r above). The
// dependent rows follow; the drift reported covers all d rows. The reported λ
// is the least-norm force over all d rows, recomputed at each output state by
// constrainedForwardDynamics (so it is as accurate as (q, v), not as the
// un-error-controlled algebraic component of y).
//
// u(t) is a first-order hold whose derivative jumps at its knots, so the
// integration stops exactly at every knot (IDASetStopTime) and restarts there
// (IdaStepper::restart: IDAReInit, order 1, fresh history) from the state
// reached, first projected back onto φ_r = φ_r0, J_r v = 0 (least-norm
// Gauss-Newton; removes the Newton-tolerance-sized residue), with ẏ made
// consistent again and the first step set to the step IDA would have tried
// next (IDA's own ~rtol-sized h0 after a restart made the biped fail at
// knots: at h ~ 1e-19 the index-2 Newton matrix, condition ~ 1/h², cannot
// converge). It also stops at every output time (IdaOptions::stop_at_outputs,
// no restart). The drift |φ - φ0|∞ and |J v|∞ is checked after every
// internal step.
//
// Consistent initial values: x0 = (q0, v0) must lie on the manifold, i.e.
// |φ_loops(q0)|∞ and |J(q0) v0|∞ below IdaOptions::manifold_tolerance (else
// ArgumentError naming 'x0'); then μ0 = 0, (v̇0, λ0) from
// constrainedForwardDynamics and q̇0 = v0.
//
// Newton weights of μ, λ_r: their absolute tolerance is IdaOptions::
// algebraic_atol (default 1, i.e. they are effectively left out of IDA's
// Newton convergence test as well). Reason: for index-2 variables round-off δ
// in the constraint residuals shows up amplified as δ/h in μ and λ, and at
// the tiny first steps that rtol 1e-12 forces (h ~ 1e-12 after every restart)
// a tight weight on them made every Newton iteration "fail" (measured: with
// algebraic_atol = rtol the four-bar failed at t = 0 for rtol <= 1e-10).
// q and v keep their tolerances, so they still have to converge; λ is
// recomputed from (q, v) for output anyway.
//
// Linking: libSimTKmath (Simbody) exports its own bundled pre-6.0 N_V*
// functions; dircon_reference therefore links SUNDIALS statically and before
// Simbody (src/reference/CMakeLists.txt), else IDA receives foreign vectors.
//
// Accuracy (measured against finer tolerances, RK4 and energy drift on five
// systems): src/reference/README.md. At the default rtol 1e-12 the reference
// is good to ~1e-10 on smooth O(1) motions, ~3e-9 on the four-bar.
// Limitation: the rank of J is fixed at t0. When a trajectory reaches a
// configuration where it changes (e.g. the double-stance biped straightening
// its knees, rank 6 -> 5), J_r becomes singular and the run ends with
// kConvergenceFailure; it is never returned as a result.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/constraints.h"
#include "multibody/model.h"
#include "integration/ida_stepper.h"
#include "trajectory/first_order_hold.h"

namespace dircon::trajectory {
class Trajectory;
}

namespace dircon::reference {

/// The input signal the reference integrates (trajectory/first_order_hold.h).
using trajectory::FirstOrderHold;

/// Options of the reference run: the stepper's tolerances and limits
/// (IdaStepperOptions: rtol, atol, max_steps over the whole run,
/// max_step_size, initial_step, algebraic_atol, jacobian) plus these.
struct IdaOptions : integration::IdaStepperOptions {
  /// Also stop exactly at every output time (no restart there) instead of
  /// interpolating IDA's history polynomial to it.
  bool stop_at_outputs = true;
  /// Largest allowed |φ_loops(q0)|∞ and |J(q0) v0|∞ of the initial state.
  double manifold_tolerance = 1e-9;
};

/// The reference trajectory. Callers must check ok() (or call orThrow()):
/// on failure the trajectory fields are empty and only status, message and
/// the statistics are meaningful.
struct IdaResult {
  integration::IntegratorStatus status = integration::IntegratorStatus::kOther;
  std::string message;  ///< empty on success; else the flag name, time and IDA's own message

  Eigen::VectorXd t;       ///< output times, nt
  Eigen::MatrixXd x;       ///< states (q; v), nx x nt
  Eigen::MatrixXd lambda;  ///< least-norm constraint forces, d x nt (d = constraintRows)
  double max_phi_drift = 0.0;  ///< max over internal steps of |φ(q) - φ(q0)|∞, all d rows
  double max_Jv_drift = 0.0;   ///< max over internal steps of |J(q) v|∞, all d rows

  int rank = 0;                         ///< r, rank of J(q0)
  std::vector<int> independent_rows;    ///< the r rows of φ that are integrated
  long steps = 0;                       ///< IDA internal steps, all intervals
  long residual_evals = 0;              ///< residual evaluations (excl. difference quotients' own)
  long jacobian_evals = 0;
  long error_test_failures = 0;
  long nonlinear_failures = 0;
  int restarts = 0;                     ///< IDAReInit calls at input knots

  bool ok() const { return status == integration::IntegratorStatus::kSuccess; }
  /// Returns *this if ok(), else throws IntegrationError with the message.
  const IdaResult& orThrow() const;
};

/// Integrates the constrained dynamics from x0 at input.startTime() and
/// reports the state at each of `output_times` (non-decreasing, inside
/// [input.startTime(), input.endTime()]; the run stops at the last one).
///
/// model: the system; set: active constraints (loops and contacts);
/// input: u(t), model.nu() rows; x0 = (q0; v0), nx.
/// Throws ArgumentError (naming the argument) on bad sizes, non-finite
/// values, an x0 off the constraint manifold or invalid options. A failed
/// integration is not an exception: it comes back as a non-ok IdaResult.
IdaResult integrateIda(const multibody::Model& model, const multibody::ConstraintSet& set,
                       const FirstOrderHold& input, const Eigen::VectorXd& x0, const Eigen::VectorXd& output_times,
                       const IdaOptions& options = {});

/// Open-loop replay of one mode of a plan (issue 6's accuracy check): IDA
/// from the mode's first state x(t_start), under the plan's first-order-hold
/// input, with the mode's contacts held and the model's loops, reporting the
/// state at `output_times` (inside the mode's span). The plan's forces are
/// not used: the reference computes its own from the constrained dynamics.
/// Throws ArgumentError if the plan is not one of `model`
/// (Trajectory::checkModel) or `mode` is not a mode index, then as integrateIda.
IdaResult replayMode(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                     const Eigen::VectorXd& output_times, const IdaOptions& options = {});

}  // namespace dircon::reference
