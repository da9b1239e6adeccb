#pragma once
// A restartable SUNDIALS 6.4 IDA stepper for the constrained dynamics of one
// contact mode, shared by the reference integrator (integrateIda,
// ida_reference.h) and the hybrid simulator (src/sim).
//
// Formulation: the stabilised index-2 (Gear-Gupta-Leimkuhler, GGL) DAE of the
// constrained dynamics (paper eqs. 1-5), unknowns y = (q, v, μ, λ_r):
//
//   F_q = q̇ - v - G_r(q)ᵀ μ                      = 0   (nq)    differential
//   F_v = H(q) v̇ + C(q, v) - B u(t) - W_r(q)ᵀ λ_r = 0   (nv)    differential
//   F_φ = φ_r(q) - φ_r0                           = 0   (r)     μ algebraic
//   F_ψ = G_r(q) v                                = 0   (r)     λ_r algebraic
//
// The mode (StepperMode) is a constraint set (loops, then contacts) and, for
// some of its contacts, a sliding law. G stacks the *held* rows of φ's
// Jacobian J: every loop row, every row of a sticking contact, and only the
// normal (world z) row of a sliding contact. W is the matching force map:
// W = G except for a sliding contact, whose normal row carries the Coulomb
// force, W_n = J_n + Σ_a t_a J_a over its tangential axes a, with
// t = tangential force per unit normal force (t = -μ e for slip direction e).
// Without sliding contacts W = G and this is the reference's GGL system.
// The r independent held rows are chosen once per start() by
// multibody::independentRows; φ_r0 is φ_r at that start (contacts are held
// where they are then; loops at their anchors, checked by the caller).
//
// IDA setup: exact dense Jacobian ∂F/∂y + c_j ∂F/∂ẏ with ∂F/∂y by forward
// autodiff (autodiffJacobian, jacobian.h) through the same templated residual
// and ∂F/∂ẏ = blockdiag(I, H(q), 0, 0) (IdaJacobian::kAutodiff, the default);
// IDA's internal difference quotients are available for cross-checks
// (IdaJacobian::kDifferenceQuotient). μ, λ_r are flagged algebraic (IDASetId)
// and excluded from the local error test (IDASetSuppressAlg); their Newton
// weight is IdaStepperOptions::algebraic_atol (see ida_reference.h).
//
// Life cycle: start() builds fresh SUNDIALS objects for a mode at (t, x);
// restart() re-initialises IDA at the current point (after a jump of the
// input or its derivative), first projecting back onto φ_r = φ_r0, G_r v = 0
// (least-norm Gauss-Newton), making ẏ consistent and restarting with the step
// IDA would have tried next; step() takes one internal step that never passes
// a stop time and reports the roots of the caller's root functions g(t, x)
// (IDARootInit) when one changes sign. Every IDA flag maps to
// IntegratorStatus; the stepper never throws on a failed step.
//
// Per-run state: a stepper owns its SUNDIALS context, its Data workspaces and
// its callbacks, and keeps only a reference to the immutable Model, so many
// steppers (simulations) may run in parallel on one Model.
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/constraints.h"
#include "multibody/data.h"
#include "multibody/model.h"

namespace dircon::integration {

/// Outcome of an integration; every IDA return flag maps to one of these.
enum class IntegratorStatus {
  kSuccess,             ///< IDA_SUCCESS, IDA_TSTOP_RETURN, IDA_ROOT_RETURN (when roots are expected)
  kTooMuchWork,         ///< IDA_TOO_MUCH_WORK, or IdaStepperOptions::max_steps exceeded
  kTooMuchAccuracy,     ///< IDA_TOO_MUCH_ACC
  kErrorTestFailure,    ///< IDA_ERR_FAIL
  kConvergenceFailure,  ///< IDA_CONV_FAIL, IDA_NLS_*_FAIL, IDA_LINESEARCH_FAIL, IDA_NO_RECOVERY
  kLinearSolverFailure, ///< IDA_LINIT_FAIL, IDA_LSETUP_FAIL, IDA_LSOLVE_FAIL, any IDALS_* failure
  kResidualFailure,     ///< IDA_RES_FAIL, IDA_REP_RES_ERR, IDA_FIRST_RES_FAIL
  kIllegalInput,        ///< IDA_ILL_INPUT, IDA_BAD_EWT, IDA_BAD_K, IDA_BAD_T, IDA_BAD_DKY, IDA_MEM_NULL, IDA_NO_MALLOC
  kRootFunctionFailure, ///< IDA_RTFUNC_FAIL: a root function threw or returned non-finite values
  kOther,               ///< everything else (memory, vector ops, context, unrecognised, unexpected returns)
};

/// "success", "too much work", …
const char* toString(IntegratorStatus status);

/// Maps a return flag of IDA's main module (ida.h: IDA_*) to a status.
/// IDA_ROOT_RETURN maps to kOther here (unexpected without root functions);
/// IdaStepper::step() treats it as a reported root.
IntegratorStatus statusFromIdaFlag(int flag);
/// Maps a return flag of IDA's linear-solver interface (ida_ls.h: IDALS_*).
IntegratorStatus statusFromIdaLsFlag(int flag);

/// Thrown by IdaResult::orThrow() and the simulator's orThrow() on a failure.
class IntegrationError : public std::runtime_error {
 public:
  IntegrationError(IntegratorStatus status, const std::string& message)
      : std::runtime_error(message), status_(status) {}
  IntegratorStatus status() const { return status_; }

 private:
  IntegratorStatus status_;
};

enum class IdaJacobian {
  kAutodiff,            ///< exact, forward-mode AD of the residual (default)
  kDifferenceQuotient,  ///< IDA's internal dense difference quotients
};

/// Tolerances and limits of one stepper.
struct IdaStepperOptions {
  double rtol = 1e-12;  ///< relative tolerance (see the accuracy note of ida_reference.h)
  /// Absolute tolerance for q (rad or m) and v (rad/s or m/s); <= 0 means
  /// atol = rtol (states are O(1) in SI units).
  double atol = 0.0;
  /// Total number of internal steps allowed over the stepper's life (all
  /// starts and restarts together); exceeding it gives kTooMuchWork.
  long max_steps = 1000000;
  double max_step_size = 0.0;  ///< 0: no limit
  double initial_step = 0.0;   ///< 0: IDA's own estimate (start) / IDA's next step (restart)
  /// Absolute tolerance of the algebraic variables μ, λ_r in IDA's Newton
  /// convergence test (they are not in the error test).
  double algebraic_atol = 1.0;
  IdaJacobian jacobian = IdaJacobian::kAutodiff;
};

/// Throws ArgumentError "<where>: argument 'options': …" on invalid options.
void checkStepperOptions(const char* where, const IdaStepperOptions& options);

/// A contact of the set that slides: its tangential force is t_W times its
/// normal force (t_W has no world-z part; Coulomb: t_W = -μ e_W, e_W the unit
/// slip direction).
struct SlidingContact {
  int k = 0;  ///< position in ConstraintSet::contacts
  Eigen::Vector3d t_W = Eigen::Vector3d::Zero();
};

/// The constrained dynamics of one phase: the set plus its sliding contacts.
struct StepperMode {
  multibody::ConstraintSet set;
  std::vector<SlidingContact> sliding;
};

/// The held rows of a mode at one configuration (see the file comment).
struct HeldRows {
  std::vector<int> rows;  ///< indices into φ's d rows, ascending
  Eigen::MatrixXd G;      ///< constraint rows, k x nv
  Eigen::MatrixXd W;      ///< force rows, k x nv (= G without sliding)
  Eigen::VectorXd Gdotv;  ///< J̇v of the held rows (only if asked for)
};

/// Row (0 .. pointDim-1) of a contact's world-z (normal) axis; throws if the
/// model's constraint axes lack z.
int normalAxisRow(const multibody::Model& model);

/// Held rows of `mode` from J (d x nv) and, if non-null, J̇v (d). Throws
/// ArgumentError on a sliding contact index outside the set.
HeldRows heldRows(const multibody::Model& model, const StepperMode& mode, const Eigen::MatrixXd& J,
                  const Eigen::VectorXd* Jdotv = nullptr);

/// Solves the mode's saddle-point system for x and the held-row forces Λ:
///   H x = f + Wᵀ Λ,   G x = b
/// on the independent rows of G (r = rank, multibody::independentRows), then
/// Λ over all k held rows as the least-norm solution of Wᵀ Λ = Wᵀ_r Λ_r:
/// multibody::solveKkt (kkt.h) on the held rows. H: nv x nv SPD.
struct HeldSolution {
  Eigen::VectorXd x;       ///< nv
  Eigen::VectorXd force;   ///< k, on the held rows
  int rank = 0;
};
HeldSolution solveHeld(const Eigen::MatrixXd& H, const HeldRows& held, const Eigen::VectorXd& f,
                       const Eigen::VectorXd& b);

/// The set's d-row force λ from forces on the held rows (held.rows order):
/// the held rows carry them, the tangential rows of a sliding contact carry
/// t_W(axis) λ_n, the rest is zero.
Eigen::VectorXd fullForces(const multibody::Model& model, const StepperMode& mode, const HeldRows& held,
                           const Eigen::VectorXd& held_force);

/// Constrained dynamics of a mode (sticking and sliding contacts):
/// H v̇ + C = B u + Wᵀ Λ, G v̇ + Ġ v = 0. λ has the set's d rows: the held
/// rows carry Λ; the tangential rows of a sliding contact carry t_W(axis) λ_n.
/// Without sliding contacts this is multibody::constrainedForwardDynamics
/// (least-norm λ).
struct ModeAccel {
  Eigen::VectorXd vdot;    ///< nv
  Eigen::VectorXd lambda;  ///< d
};
ModeAccel modeDynamics(const multibody::Model& model, multibody::Data<double>& data, const StepperMode& mode,
                       const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u);

/// Result of IdaStepper::step().
struct StepOutcome {
  IntegratorStatus status = IntegratorStatus::kOther;
  double t = 0.0;              ///< time reached (the root's time if roots were found)
  bool reached_stop = false;   ///< t == the stop time
  std::vector<int> roots;      ///< indices of root functions that crossed zero at t (IDAGetRootInfo)
  bool ok() const { return status == IntegratorStatus::kSuccess; }
};

/// Accumulated IDA counters over all starts and restarts.
struct StepperCounters {
  long steps = 0, residual_evals = 0, jacobian_evals = 0, error_test_failures = 0, nonlinear_failures = 0;
  int restarts = 0;  ///< restart() calls
  int starts = 0;    ///< start() calls
};

class IdaStepper {
 public:
  /// u(t), model.nu() rows; evaluated inside the residual, so it must be
  /// smooth between the stepper's stops.
  using Input = std::function<Eigen::VectorXd(double t)>;
  /// Root functions g(t, x) → g (size numRoots), x = (q, v).
  using Roots = std::function<void(double t, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g)>;

  /// Keeps a reference to `model`; throws ArgumentError on invalid options.
  IdaStepper(const multibody::Model& model, const IdaStepperOptions& options);
  ~IdaStepper();
  IdaStepper(const IdaStepper&) = delete;
  IdaStepper& operator=(const IdaStepper&) = delete;

  /// Starts a phase of `mode` at (t, x), x = (q, v) with G(q) v = 0 to the
  /// caller's tolerance (the residue is projected away). Root functions are
  /// optional; `directions` (size n_roots, entries -1, 0, +1; empty = both)
  /// restrict the crossing direction as IDASetRootDirection. initial_step
  /// overrides the options' for this start (0: the options'). Returns the
  /// status of the SUNDIALS set-up (never throws on its failure; a non-ok
  /// status leaves the stepper unusable until the next start); throws
  /// ArgumentError on bad sizes or a non-finite x.
  IntegratorStatus start(double t, const Eigen::VectorXd& x, const StepperMode& mode, Input input,
                         int n_roots = 0, Roots roots = {}, const std::vector<int>& directions = {},
                         double initial_step = 0.0);

  /// Re-initialises IDA at the current time and state (projected, ẏ
  /// consistent), same mode, φ_r0 and roots; the first step is the one IDA
  /// would have tried next (or options.initial_step).
  IntegratorStatus restart();

  /// One internal step towards t_stop (> time()), never past it.
  StepOutcome step(double t_stop);

  /// State (q, v) at an earlier time of the last step (IDAGetDky).
  IntegratorStatus interpolate(double t, Eigen::VectorXd& x) const;

  double time() const;
  /// Current (q, v).
  Eigen::VectorXd state() const;
  /// Current full IDA vector y = (q, v, μ, λ_r).
  Eigen::VectorXd fullState() const;
  int rank() const;
  /// The held rows integrated (indices into φ's d rows).
  const std::vector<int>& independentRows() const;
  const Eigen::VectorXd& phi0() const;  ///< φ(q) at start(), all d rows
  /// |φ(q) - φ0|∞ over the held rows and |G v|∞ at (q, v).
  void drift(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double& phi_drift, double& Gv_drift);
  StepperCounters counters() const;
  /// The failure text of the last non-ok call: the call, flag name, time,
  /// IDA's own message and any exception caught inside a callback.
  const std::string& message() const;

  struct Impl;  ///< opaque (SUNDIALS objects and callbacks live in the .cpp)

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace dircon::integration
