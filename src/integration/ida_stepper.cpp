#include "integration/ida_stepper.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <utility>

#include <Eigen/LU>
#include <Eigen/QR>
#include <ida/ida.h>
#include <ida/ida_ls.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "common/check.h"
#include "common/error.h"
#include "common/sundials.h"
#include "multibody/dynamics.h"
#include "multibody/jacobian.h"
#include "multibody/row_space.h"

namespace dircon::integration {

using multibody::AD;
using multibody::ConstraintSet;
using multibody::Data;
using multibody::MatX;
using multibody::Model;
using multibody::VecX;

const char* toString(IntegratorStatus status) {
  switch (status) {
    case IntegratorStatus::kSuccess: return "success";
    case IntegratorStatus::kTooMuchWork: return "too much work";
    case IntegratorStatus::kTooMuchAccuracy: return "too much accuracy requested";
    case IntegratorStatus::kErrorTestFailure: return "repeated error test failures";
    case IntegratorStatus::kConvergenceFailure: return "nonlinear convergence failure";
    case IntegratorStatus::kLinearSolverFailure: return "linear solver failure";
    case IntegratorStatus::kResidualFailure: return "residual function failure";
    case IntegratorStatus::kIllegalInput: return "illegal input";
    case IntegratorStatus::kRootFunctionFailure: return "root function failure";
    case IntegratorStatus::kOther: return "other failure";
  }
  return "unknown status";
}

IntegratorStatus statusFromIdaFlag(int flag) {
  switch (flag) {
    case IDA_SUCCESS:
    case IDA_TSTOP_RETURN:
      return IntegratorStatus::kSuccess;
    case IDA_TOO_MUCH_WORK:
      return IntegratorStatus::kTooMuchWork;
    case IDA_TOO_MUCH_ACC:
      return IntegratorStatus::kTooMuchAccuracy;
    case IDA_ERR_FAIL:
      return IntegratorStatus::kErrorTestFailure;
    case IDA_CONV_FAIL:
    case IDA_NLS_INIT_FAIL:
    case IDA_NLS_SETUP_FAIL:
    case IDA_NLS_FAIL:
    case IDA_LINESEARCH_FAIL:
    case IDA_NO_RECOVERY:
      return IntegratorStatus::kConvergenceFailure;
    case IDA_LINIT_FAIL:
    case IDA_LSETUP_FAIL:
    case IDA_LSOLVE_FAIL:
      return IntegratorStatus::kLinearSolverFailure;
    case IDA_RES_FAIL:
    case IDA_REP_RES_ERR:
    case IDA_FIRST_RES_FAIL:
      return IntegratorStatus::kResidualFailure;
    case IDA_ILL_INPUT:
    case IDA_BAD_EWT:
    case IDA_BAD_K:
    case IDA_BAD_T:
    case IDA_BAD_DKY:
    case IDA_MEM_NULL:
    case IDA_NO_MALLOC:
      return IntegratorStatus::kIllegalInput;
    case IDA_RTFUNC_FAIL:
      return IntegratorStatus::kRootFunctionFailure;
    // IDA_ROOT_RETURN is a success only where roots were asked for
    // (IdaStepper::step handles it); IDA_WARNING cannot occur (no IDACalcIC).
    // The rest are resource or internal errors.
    case IDA_ROOT_RETURN:
    case IDA_WARNING:
    case IDA_CONSTR_FAIL:
    case IDA_MEM_FAIL:
    case IDA_VECTOROP_ERR:
    case IDA_CONTEXT_ERR:
    case IDA_UNRECOGNIZED_ERROR:
    default:
      return IntegratorStatus::kOther;
  }
}

IntegratorStatus statusFromIdaLsFlag(int flag) {
  switch (flag) {
    case IDALS_SUCCESS:
      return IntegratorStatus::kSuccess;
    case IDALS_MEM_NULL:
    case IDALS_LMEM_NULL:
    case IDALS_ILL_INPUT:
      return IntegratorStatus::kIllegalInput;
    case IDALS_JACFUNC_UNRECVR:
    case IDALS_JACFUNC_RECVR:
    case IDALS_SUNMAT_FAIL:
    case IDALS_SUNLS_FAIL:
    case IDALS_PMEM_NULL:
      return IntegratorStatus::kLinearSolverFailure;
    case IDALS_MEM_FAIL:
    default:
      return IntegratorStatus::kOther;
  }
}

void checkStepperOptions(const char* where, const IdaStepperOptions& opt) {
  auto bad = [&](const std::string& what) {
    throw ArgumentError(std::string(where) + ": argument 'options': " + what);
  };
  if (!(opt.rtol > 0.0) || !std::isfinite(opt.rtol)) bad("rtol must be positive and finite");
  if (!std::isfinite(opt.atol)) bad("atol must be finite");
  if (opt.max_steps <= 0) bad("max_steps must be positive");
  if (!(opt.max_step_size >= 0.0) || !std::isfinite(opt.max_step_size)) bad("max_step_size must be >= 0 and finite");
  if (!(opt.algebraic_atol > 0.0) || !std::isfinite(opt.algebraic_atol)) bad("algebraic_atol must be positive and finite");
  if (!(opt.initial_step >= 0.0) || !std::isfinite(opt.initial_step)) bad("initial_step must be >= 0 and finite");
}

// ---------------------------------------------------------- held rows ----
namespace {

/// Which rows of φ a mode holds, and the extra force terms of sliding
/// normal rows: W.row(i) = J.row(rows[i]) + Σ_(j, c) ∈ extra[i] c J.row(j).
struct HeldLayout {
  std::vector<int> rows;
  std::vector<std::vector<std::pair<int, double>>> extra;
  bool sliding = false;
};

HeldLayout heldLayout(const Model& model, const StepperMode& mode) {
  const int pd = model.pointDim();
  const int nk = static_cast<int>(mode.set.contacts.size());
  std::vector<const SlidingContact*> slide(nk, nullptr);
  for (const SlidingContact& s : mode.sliding) {
    if (s.k < 0 || s.k >= nk) {
      std::ostringstream os;
      os << "heldRows: argument 'mode': sliding contact position " << s.k << " is outside the set's " << nk
         << " contacts";
      throw ArgumentError(os.str());
    }
    checkFinite("heldRows", "mode.sliding.t_W", s.t_W);
    slide[s.k] = &s;
  }
  HeldLayout L;
  const int loop_rows = multibody::contactRowOffset(model, mode.set, 0);
  for (int i = 0; i < loop_rows; ++i) L.rows.push_back(i);
  L.extra.resize(L.rows.size());
  const int nrow = mode.sliding.empty() ? 0 : normalAxisRow(model);
  for (int k = 0; k < nk; ++k) {
    const int off = multibody::contactRowOffset(model, mode.set, k);
    if (!slide[k]) {
      for (int a = 0; a < pd; ++a) {
        L.rows.push_back(off + a);
        L.extra.emplace_back();
      }
      continue;
    }
    L.sliding = true;
    L.rows.push_back(off + nrow);
    std::vector<std::pair<int, double>> terms;
    for (int a = 0; a < pd; ++a)
      if (a != nrow) terms.emplace_back(off + a, slide[k]->t_W(model.constraint_axes[a]));
    L.extra.push_back(std::move(terms));
  }
  return L;
}

}  // namespace

int normalAxisRow(const Model& model) {
  for (int a = 0; a < model.pointDim(); ++a)
    if (model.constraint_axes[a] == 2) return a;
  throw ArgumentError("normalAxisRow: model '" + model.name + "' has no world-z constraint axis");
}

HeldRows heldRows(const Model& model, const StepperMode& mode, const Eigen::MatrixXd& J, const Eigen::VectorXd* Jdotv) {
  const HeldLayout L = heldLayout(model, mode);
  HeldRows h;
  h.rows = L.rows;
  const int k = static_cast<int>(L.rows.size());
  h.G.resize(k, J.cols());
  for (int i = 0; i < k; ++i) h.G.row(i) = J.row(L.rows[i]);
  h.W = h.G;
  for (int i = 0; i < k; ++i)
    for (const auto& [j, c] : L.extra[i]) h.W.row(i) += c * J.row(j);
  if (Jdotv) {
    h.Gdotv.resize(k);
    for (int i = 0; i < k; ++i) h.Gdotv(i) = (*Jdotv)(L.rows[i]);
  }
  return h;
}

HeldSolution solveHeld(const Eigen::MatrixXd& H, const HeldRows& held, const Eigen::VectorXd& f,
                       const Eigen::VectorXd& b) {
  multibody::KktSolution<double> k = multibody::solveKkt(H, held.G, held.W, f, b);
  HeldSolution s;
  s.x = std::move(k.x);
  s.force = std::move(k.force);
  s.rank = k.rank;
  return s;
}

ModeAccel modeDynamics(const Model& model, Data<double>& data, const StepperMode& mode, const Eigen::VectorXd& q,
                       const Eigen::VectorXd& v, const Eigen::VectorXd& u) {
  ModeAccel out;
  if (mode.sliding.empty()) {
    auto acc = multibody::constrainedForwardDynamics(model, data, mode.set, q, v, u);
    out.vdot = std::move(acc.vdot);
    out.lambda = std::move(acc.lambda);
    return out;
  }
  multibody::checkDynamicsInputs("modeDynamics", model, q, v, u);
  multibody::forwardKinematics(model, data, q, v);
  const Eigen::VectorXd tau = model.B * u - multibody::biasForces(model, data, q, v);
  multibody::massMatrix(model, data);
  Eigen::MatrixXd J;
  Eigen::VectorXd Jdotv;
  multibody::constraintKinematics<double>(model, data, mode.set, nullptr, &J, &Jdotv);
  const HeldRows held = heldRows(model, mode, J, &Jdotv);
  const HeldSolution sol = solveHeld(data.H, held, tau, -held.Gdotv);
  out.vdot = sol.x;
  out.lambda = fullForces(model, mode, held, sol.force);
  return out;
}

Eigen::VectorXd fullForces(const Model& model, const StepperMode& mode, const HeldRows& held,
                           const Eigen::VectorXd& held_force) {
  checkSize("fullForces", "held_force", held_force.size(), static_cast<Eigen::Index>(held.rows.size()));
  Eigen::VectorXd lambda = Eigen::VectorXd::Zero(multibody::constraintRows(model, mode.set));
  for (size_t i = 0; i < held.rows.size(); ++i) lambda(held.rows[i]) = held_force(static_cast<Eigen::Index>(i));
  if (mode.sliding.empty()) return lambda;
  const int nrow = normalAxisRow(model);
  for (const SlidingContact& s : mode.sliding) {
    const int off = multibody::contactRowOffset(model, mode.set, s.k);
    for (int a = 0; a < model.pointDim(); ++a)
      if (a != nrow) lambda(off + a) = s.t_W(model.constraint_axes[a]) * lambda(off + nrow);
  }
  return lambda;
}

// ---------------------------------------------------------------- RAII ----
namespace {

using sundials::ContextPtr;
using sundials::LinearSolverPtr;
using sundials::MatrixPtr;
using sundials::VectorPtr;
using sundials::view;
using IdaPtr = sundials::MemoryPtr<IDAFree>;

std::string flagName(long flag, bool linear_solver) {
  char* name = linear_solver ? IDAGetLinReturnFlagName(flag) : IDAGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

}  // namespace

// ------------------------------------------------------------- problem ----
/// Everything the callbacks need. Layout of y: [q (n) | v (n) | μ (r) | λ_r (r)].
struct IdaStepper::Impl {
  const Model& model;
  IdaStepperOptions options;
  StepperMode mode;
  IdaStepper::Input input;
  IdaStepper::Roots roots;
  int n_roots = 0;
  int n = 0;  ///< nq = nv
  int d = 0;  ///< all constraint rows of the set
  int r = 0;  ///< independent held rows integrated
  HeldLayout layout;
  std::vector<int> rows;  ///< the r integrated rows of φ
  std::vector<std::vector<std::pair<int, double>>> extra;  ///< their sliding force terms
  Eigen::VectorXd phi0;   ///< φ(q0), all d rows
  Data<double> data_d;
  Data<AD> data_ad;
  std::string callback_error;  ///< message of an exception caught inside a callback
  std::string ida_message;     ///< last message from IDA's error handler
  std::string message;         ///< failure text of the last non-ok call
  StepperCounters done;        ///< counters of the IDA runs before the last (re)init
  Eigen::VectorXd root_x;      ///< scratch for the root callback

  // SUNDIALS objects, freed in reverse order of declaration.
  ContextPtr ctx;
  VectorPtr yy, yp, id, atol, yout;
  MatrixPtr A;
  LinearSolverPtr LS;
  IdaPtr mem;
  double t = 0.0;

  Impl(const Model& m, const IdaStepperOptions& o) : model(m), options(o), data_d(m), data_ad(m) {}
  int size() const { return 2 * n + 2 * r; }
  bool autodiff() const { return options.jacobian == IdaJacobian::kAutodiff; }

  template <class S>
  Data<S>& data() {
    if constexpr (std::is_same_v<S, double>) return data_d;
    else return data_ad;
  }

  /// F(t, y, ẏ) of the GGL system (header comment). ẏ enters linearly.
  template <class S>
  void residual(const VecX<S>& y, const Eigen::VectorXd& ypv, const Eigen::VectorXd& u, VecX<S>& F) {
    Data<S>& dat = data<S>();
    const auto q = y.segment(0, n);
    const auto v = y.segment(n, n);
    multibody::forwardKinematics(model, dat, q, v);
    F.resize(size());
    const VecX<S> C = multibody::biasForces(model, dat, q, v);
    multibody::massMatrix(model, dat);
    F.segment(n, n) = dat.H * ypv.segment(n, n).cast<S>() + C - (model.B * u).cast<S>();
    F.segment(0, n) = ypv.segment(0, n).cast<S>() - v;
    if (r == 0) return;
    VecX<S> phi;
    MatX<S> J;
    multibody::constraintKinematics<S>(model, dat, mode.set, &phi, &J, nullptr);
    const MatX<S> Jr = J(rows, Eigen::all);
    F.segment(2 * n, r) = phi(rows) - phi0(rows).cast<S>();
    const auto mu = y.segment(2 * n, r);
    const auto lam = y.segment(2 * n + r, r);
    F.segment(0, n) -= Jr.transpose() * mu;
    if (layout.sliding) {
      MatX<S> Wr = Jr;
      for (int i = 0; i < r; ++i)
        for (const auto& [j, c] : extra[i]) Wr.row(i) += c * J.row(j);
      F.segment(n, n) -= Wr.transpose() * lam;
    } else {
      F.segment(n, n) -= Jr.transpose() * lam;
    }
    F.segment(2 * n + r, r) = Jr * v;
  }

  /// |φ(q) - φ0|∞ and |G v|∞ over the held rows.
  void drift(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double& phi_drift, double& Jv_drift) {
    phi_drift = Jv_drift = 0.0;
    if (layout.rows.empty()) return;
    multibody::forwardKinematics(model, data_d, q);
    Eigen::VectorXd phi;
    Eigen::MatrixXd J;
    multibody::constraintKinematics<double>(model, data_d, mode.set, &phi, &J, nullptr);
    if (!layout.sliding) {
      phi_drift = (phi - phi0).lpNorm<Eigen::Infinity>();
      Jv_drift = (J * v).lpNorm<Eigen::Infinity>();
      return;
    }
    const Eigen::VectorXd Jv = J * v;
    for (int i : layout.rows) {
      phi_drift = std::max(phi_drift, std::abs(phi(i) - phi0(i)));
      Jv_drift = std::max(Jv_drift, std::abs(Jv(i)));
    }
  }

  /// Removes the residual constraint error that IDA's Newton iteration
  /// leaves (of the order of the tolerances) before a restart, so that the
  /// restart, like the start, has F(y, ẏ) = 0 to round-off:
  /// q ← q - G_r⁺(φ_r(q) - φ_r0) (Gauss-Newton, a few passes), then
  /// v ← v - G_r⁺ G_r v, with G_r⁺ = G_rᵀ(G_r G_rᵀ)⁻¹ (the least-norm change).
  void projectOntoManifold(Eigen::Ref<Eigen::VectorXd> y) {
    if (r == 0) return;
    Eigen::VectorXd phi;
    Eigen::MatrixXd J, Jr;
    for (int pass = 0; pass < 3; ++pass) {
      multibody::forwardKinematics(model, data_d, y.segment(0, n));
      multibody::constraintKinematics<double>(model, data_d, mode.set, &phi, &J, nullptr);
      Jr = J(rows, Eigen::all);
      const Eigen::VectorXd e = phi(rows) - phi0(rows);
      if (pass == 2 || e.lpNorm<Eigen::Infinity>() == 0.0) break;
      y.segment(0, n) -= multibody::leastNormStep(Jr, e);
    }
    const Eigen::VectorXd Jv = Jr * y.segment(n, n);
    y.segment(n, n) -= multibody::leastNormStep(Jr, Jv);
  }

  /// Consistent (y, ẏ) at time t from (q, v, μ): v̇ and λ_r from the mode's
  /// dynamics, q̇ = v + G_rᵀμ. Without sliding, the least-norm λ (d rows) of
  /// constrainedForwardDynamics maps to the integrated rows by
  /// λ_r = Tᵀλ with J = T J_r, T = J J_rᵀ (J_r J_rᵀ)⁻¹ (so Jᵀλ = J_rᵀλ_r);
  /// with sliding, λ_r is solveHeld's force on the independent held rows.
  void makeConsistent(double tc, Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::VectorXd> ypv) {
    projectOntoManifold(y);
    const Eigen::VectorXd q = y.segment(0, n), v = y.segment(n, n);
    const Eigen::VectorXd u = input(tc);
    ypv.setZero();
    ypv.segment(0, n) = v;
    if (layout.sliding) {
      multibody::forwardKinematics(model, data_d, q, v);
      const Eigen::VectorXd tau = model.B * u - multibody::biasForces(model, data_d, q, v);
      multibody::massMatrix(model, data_d);
      Eigen::MatrixXd J;
      Eigen::VectorXd Jdotv;
      multibody::constraintKinematics<double>(model, data_d, mode.set, nullptr, &J, &Jdotv);
      HeldRows held = heldRows(model, mode, J, &Jdotv);
      // Only the integrated rows: their forces are the λ_r unknowns.
      HeldRows sub;
      sub.G.resize(r, n);
      sub.W.resize(r, n);
      Eigen::VectorXd b(r);
      for (int i = 0; i < r; ++i) {
        const auto it = std::find(held.rows.begin(), held.rows.end(), rows[i]);
        const Eigen::Index h = it - held.rows.begin();
        sub.G.row(i) = held.G.row(h);
        sub.W.row(i) = held.W.row(h);
        b(i) = -held.Gdotv(h);
      }
      const HeldSolution sol = solveHeld(data_d.H, sub, tau, b);
      ypv.segment(n, n) = sol.x;
      y.segment(2 * n + r, r) = sol.force;
      ypv.segment(0, n) += sub.G.transpose() * y.segment(2 * n, r);
      return;
    }
    const auto acc = multibody::constrainedForwardDynamics(model, data_d, mode.set, q, v, u);
    ypv.segment(n, n) = acc.vdot;
    if (r == 0) return;
    Eigen::MatrixXd J;
    multibody::constraintKinematics<double>(model, data_d, mode.set, nullptr, &J, nullptr);
    const Eigen::MatrixXd Jr = J(rows, Eigen::all);
    const Eigen::MatrixXd T = multibody::rowDependence(J, Jr);  // J = T J_r
    y.segment(2 * n + r, r) = T.transpose() * acc.lambda;
    ypv.segment(0, n) += Jr.transpose() * y.segment(2 * n, r);
  }

  /// Live counters: those of finished IDA runs plus the current one.
  StepperCounters counters() const {
    StepperCounters c = done;
    if (!mem) return c;
    long steps = 0, res = 0, jac = 0, etf = 0, ncf = 0;
    IDAGetNumSteps(mem.get(), &steps);
    IDAGetNumResEvals(mem.get(), &res);
    if (autodiff()) IDAGetNumJacEvals(mem.get(), &jac);
    IDAGetNumErrTestFails(mem.get(), &etf);
    IDAGetNumNonlinSolvConvFails(mem.get(), &ncf);
    c.steps += steps;
    c.residual_evals += res;
    c.jacobian_evals += jac;
    c.error_test_failures += etf;
    c.nonlinear_failures += ncf;
    return c;
  }
  /// Folds the current run's counters into `done` before a (re)init.
  void bankCounters() {
    const StepperCounters c = counters();
    const int restarts = done.restarts, starts = done.starts;
    done = c;
    done.restarts = restarts;
    done.starts = starts;
  }

  IntegratorStatus fail(IntegratorStatus status, const std::string& what, double at) {
    std::ostringstream os;
    os.precision(17);
    os << what << " at t = " << at;
    if (!ida_message.empty()) os << " [" << ida_message << "]";
    if (!callback_error.empty()) os << " [" << callback_error << "]";
    message = os.str();
    return status;
  }
  /// kSuccess, or the failure (message set) of a SUNDIALS set-up call.
  IntegratorStatus check(int flag, const char* call, bool linear_solver = false) {
    if (flag >= 0) return IntegratorStatus::kSuccess;
    return fail(linear_solver ? statusFromIdaLsFlag(flag) : statusFromIdaFlag(flag),
                std::string(call) + " returned " + flagName(flag, linear_solver), t);
  }

  // The stages of IdaStepper::start (defined after the callbacks).
  /// Frees the previous run's SUNDIALS objects (its counters are kept) and its messages.
  void release();
  /// The rows of `mode` held from q: φ(q) (phi0) and the independent held rows integrated (rows, extra, r).
  void holdRows(const Eigen::VectorXd& q);
  /// The SUNDIALS context, vectors, dense matrix, linear solver and IDA memory.
  IntegratorStatus createObjects(double t0);
  /// Consistent (y, ẏ) from x (exceptions propagate), the differential components and the tolerances.
  void setInitialValues(double t0, const Eigen::VectorXd& x);
  /// IDA's set-up calls in turn; the first failure's status.
  IntegratorStatus configure(double t0, const std::vector<int>& directions, double initial_step);
};

// ----------------------------------------------------------- callbacks ----
namespace {

using Impl = IdaStepper::Impl;

/// Autodiff functor z = y ↦ F(t, y, ẏ) at fixed t, ẏ.
struct ResidualOfY {
  Impl* p;
  const Eigen::VectorXd* yp;
  const Eigen::VectorXd* u;
  template <class S>
  void operator()(const VecX<S>& y, VecX<S>& F) const {
    p->residual<S>(y, *yp, *u, F);
  }
};

int residualCallback(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user) {
  auto* p = static_cast<Impl*>(user);
  try {
    const Eigen::VectorXd y = view(yy), ydot = view(yp);
    if (!y.allFinite()) return 1;  // recoverable: IDA retries with a smaller step
    Eigen::VectorXd F;
    p->residual<double>(y, ydot, p->input(t), F);
    if (!F.allFinite()) return 1;
    view(rr) = F;
    return 0;
  } catch (const std::exception& e) {
    p->callback_error = std::string("residual: ") + e.what();
    return -1;
  }
}

int jacobianCallback(sunrealtype t, sunrealtype cj, N_Vector yy, N_Vector yp, N_Vector /*rr*/, SUNMatrix Jac,
                     void* user, N_Vector, N_Vector, N_Vector) {
  auto* p = static_cast<Impl*>(user);
  try {
    const Eigen::VectorXd y = view(yy), ydot = view(yp);
    if (!y.allFinite()) return 1;
    const Eigen::VectorXd u = p->input(t);
    Eigen::MatrixXd dF_dy;
    multibody::autodiffJacobian(ResidualOfY{p, &ydot, &u}, y, nullptr, dF_dy);
    // + c_j ∂F/∂ẏ = c_j blockdiag(I, H(q), 0, 0); H is left in data_ad by the pass.
    const int n = p->n;
    dF_dy.block(0, 0, n, n).diagonal().array() += cj;
    dF_dy.block(n, n, n, n) += cj * multibody::valuesOf(p->data_ad.H);
    if (!dF_dy.allFinite()) return 1;
    const int N = p->size();
    Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(Jac), N, N) = dF_dy;  // column-major, ld = N
    return 0;
  } catch (const std::exception& e) {
    p->callback_error = std::string("jacobian: ") + e.what();
    return -1;
  }
}

int rootCallback(sunrealtype t, N_Vector yy, N_Vector /*yp*/, sunrealtype* gout, void* user) {
  auto* p = static_cast<Impl*>(user);
  try {
    p->root_x = view(yy).head(2 * p->n);
    Eigen::Map<Eigen::VectorXd> g(gout, p->n_roots);
    p->roots(t, p->root_x, g);
    if (!g.allFinite()) {
      p->callback_error = "root function: non-finite value";
      return -1;
    }
    return 0;
  } catch (const std::exception& e) {
    p->callback_error = std::string("root function: ") + e.what();
    return -1;
  }
}

void errorHandler(int /*code*/, const char* module, const char* function, char* msg, void* user) {
  auto* p = static_cast<Impl*>(user);
  p->ida_message = std::string(module) + "::" + function + ": " + msg;
}

/// IdaStepper::start's arguments, checked before anything is released.
void checkStartArguments(const Model& model, double t0, const Eigen::VectorXd& x, const IdaStepper::Input& input,
                         int n_roots, const IdaStepper::Roots& roots, const std::vector<int>& directions,
                         double initial_step) {
  const char* where = "IdaStepper::start";
  checkSize(where, "x", x.size(), model.nx());
  checkFinite(where, "x", x);
  if (!std::isfinite(t0)) throw ArgumentError(std::string(where) + ": argument 't' is not finite");
  if (!input) throw ArgumentError(std::string(where) + ": argument 'input' is empty");
  if (n_roots < 0 || (n_roots > 0 && !roots))
    throw ArgumentError(std::string(where) + ": argument 'roots' is empty but n_roots > 0");
  if (!directions.empty() && static_cast<int>(directions.size()) != n_roots)
    checkSize(where, "directions", static_cast<Eigen::Index>(directions.size()), n_roots);
  if (!(initial_step >= 0.0) || !std::isfinite(initial_step))
    throw ArgumentError(std::string(where) + ": argument 'initial_step' must be >= 0 and finite");
}

}  // namespace

void IdaStepper::Impl::release() {
  bankCounters();
  mem.reset();
  LS.reset();
  A.reset();
  yy.reset(), yp.reset(), id.reset(), atol.reset(), yout.reset();
  ctx.reset();
  callback_error.clear();
  ida_message.clear();
  message.clear();
}

void IdaStepper::Impl::holdRows(const Eigen::VectorXd& q) {
  n = model.nq();
  d = multibody::constraintRows(model, mode.set);
  layout = heldLayout(model, mode);
  phi0 = Eigen::VectorXd::Zero(d);
  rows.clear();
  extra.clear();
  r = 0;
  if (d == 0) return;
  multibody::forwardKinematics(model, data_d, q);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model, data_d, mode.set, &phi0, &J, nullptr);
  const HeldRows held = heldRows(model, mode, J);
  std::vector<int> ind;
  r = multibody::independentRows(held.G, ind);  // the rows constrainedForwardDynamics uses
  for (int i : ind) {
    rows.push_back(held.rows[i]);
    extra.push_back(layout.extra[i]);
  }
}

IntegratorStatus IdaStepper::Impl::createObjects(double t0) {
  const int N = size();
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0 || !raw_ctx)
    return fail(IntegratorStatus::kOther, "SUNContext_Create failed", t0);
  ctx.reset(raw_ctx);
  yy.reset(N_VNew_Serial(N, ctx.get()));
  yp.reset(N_VNew_Serial(N, ctx.get()));
  id.reset(N_VNew_Serial(N, ctx.get()));
  atol.reset(N_VNew_Serial(N, ctx.get()));
  yout.reset(N_VNew_Serial(N, ctx.get()));
  if (!yy || !yp || !id || !atol || !yout) return fail(IntegratorStatus::kOther, "N_VNew_Serial failed", t0);
  A.reset(SUNDenseMatrix(N, N, ctx.get()));
  if (!A) return fail(IntegratorStatus::kOther, "SUNDenseMatrix failed", t0);
  LS.reset(SUNLinSol_Dense(yy.get(), A.get(), ctx.get()));
  if (!LS) return fail(IntegratorStatus::kOther, "SUNLinSol_Dense failed", t0);
  mem.reset(IDACreate(ctx.get()));
  if (!mem) return fail(IntegratorStatus::kOther, "IDACreate failed", t0);
  return IntegratorStatus::kSuccess;
}

void IdaStepper::Impl::setInitialValues(double t0, const Eigen::VectorXd& x) {
  auto y = view(yy.get());
  auto ydot = view(yp.get());
  y.setZero();
  y.head(2 * n) = x;
  makeConsistent(t0, y, ydot);
  view(id.get()).head(2 * n).setOnes();
  view(id.get()).tail(2 * r).setZero();
  view(atol.get()).head(2 * n).setConstant(options.atol > 0.0 ? options.atol : options.rtol);
  view(atol.get()).tail(2 * r).setConstant(options.algebraic_atol);
}

IntegratorStatus IdaStepper::Impl::configure(double t0, const std::vector<int>& directions, double initial_step) {
  void* ida = mem.get();
  const IdaStepperOptions& o = options;
  IntegratorStatus s = IntegratorStatus::kSuccess;
  // Each set-up call in turn; the first failure's status is returned.
  const auto ok = [&](int flag, const char* call, bool linear_solver = false) {
    s = check(flag, call, linear_solver);
    return s == IntegratorStatus::kSuccess;
  };
  if (!ok(IDAInit(ida, residualCallback, t0, yy.get(), yp.get()), "IDAInit")) return s;
  if (!ok(IDASetErrHandlerFn(ida, errorHandler, this), "IDASetErrHandlerFn")) return s;
  if (!ok(IDASVtolerances(ida, o.rtol, atol.get()), "IDASVtolerances")) return s;
  if (!ok(IDASetUserData(ida, this), "IDASetUserData")) return s;
  if (!ok(IDASetLinearSolver(ida, LS.get(), A.get()), "IDASetLinearSolver", true)) return s;
  if (autodiff() && !ok(IDASetJacFn(ida, jacobianCallback), "IDASetJacFn", true)) return s;
  if (!ok(IDASetId(ida, id.get()), "IDASetId")) return s;
  if (!ok(IDASetSuppressAlg(ida, SUNTRUE), "IDASetSuppressAlg")) return s;
  if (!ok(IDASetMaxNumSteps(ida, o.max_steps), "IDASetMaxNumSteps")) return s;
  const double h0 = initial_step > 0.0 ? initial_step : o.initial_step;
  if (h0 > 0.0 && !ok(IDASetInitStep(ida, h0), "IDASetInitStep")) return s;
  if (o.max_step_size > 0.0 && !ok(IDASetMaxStep(ida, o.max_step_size), "IDASetMaxStep")) return s;
  if (n_roots > 0) {
    root_x.resize(2 * n);
    if (!ok(IDARootInit(ida, n_roots, rootCallback), "IDARootInit")) return s;
    std::vector<int> dir = directions;
    if (!dir.empty() && !ok(IDASetRootDirection(ida, dir.data()), "IDASetRootDirection")) return s;
  }
  return IntegratorStatus::kSuccess;
}

// -------------------------------------------------------------- stepper ----
IdaStepper::IdaStepper(const Model& model, const IdaStepperOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {
  checkStepperOptions("IdaStepper", options);
}

IdaStepper::~IdaStepper() = default;

IntegratorStatus IdaStepper::start(double t0, const Eigen::VectorXd& x, const StepperMode& mode, Input input,
                                   int n_roots, Roots roots, const std::vector<int>& directions,
                                   double initial_step) {
  Impl& p = *impl_;
  checkStartArguments(p.model, t0, x, input, n_roots, roots, directions, initial_step);
  p.release();
  ++p.done.starts;
  p.mode = mode;
  p.input = std::move(input);
  p.roots = std::move(roots);
  p.n_roots = n_roots;
  p.t = t0;
  p.holdRows(x.head(p.model.nq()));
  if (const IntegratorStatus s = p.createObjects(t0); s != IntegratorStatus::kSuccess) return s;
  p.setInitialValues(t0, x);
  return p.configure(t0, directions, initial_step);
}

IntegratorStatus IdaStepper::restart() {
  Impl& p = *impl_;
  if (!p.mem) return p.fail(IntegratorStatus::kIllegalInput, "restart before a successful start", p.t);
  Eigen::Map<Eigen::VectorXd> ys = view(p.yy.get()), yps = view(p.yp.get());
  p.makeConsistent(p.t, ys, yps);
  // Restart with the step size IDA would have tried next (IDA's own h0
  // estimate after a restart is ~rtol-sized, and at h ~ 1e-12 the index-2
  // Newton matrix, condition ~ 1/h², is too ill-conditioned to converge);
  // the error test shrinks it as far as order 1 needs.
  sunrealtype h_next = 0.0;
  IDAGetCurrentStep(p.mem.get(), &h_next);
  p.bankCounters();
  IntegratorStatus s = p.check(IDAReInit(p.mem.get(), p.t, p.yy.get(), p.yp.get()), "IDAReInit");
  if (s != IntegratorStatus::kSuccess) return s;
  const double h_restart = p.options.initial_step > 0.0 ? p.options.initial_step : h_next;
  if (h_restart > 0.0 && (s = p.check(IDASetInitStep(p.mem.get(), h_restart), "IDASetInitStep")) !=
                             IntegratorStatus::kSuccess)
    return s;
  ++p.done.restarts;
  return IntegratorStatus::kSuccess;
}

StepOutcome IdaStepper::step(double t_stop) {
  Impl& p = *impl_;
  StepOutcome out;
  out.t = p.t;
  if (!p.mem) {
    out.status = p.fail(IntegratorStatus::kIllegalInput, "step before a successful start", p.t);
    return out;
  }
  if ((out.status = p.check(IDASetStopTime(p.mem.get(), t_stop), "IDASetStopTime")) != IntegratorStatus::kSuccess)
    return out;
  sunrealtype t_ret = p.t;
  const int flag = IDASolve(p.mem.get(), t_stop, &t_ret, p.yy.get(), p.yp.get(), IDA_ONE_STEP);
  out.t = t_ret;
  if (flag < 0) {
    out.status = p.fail(statusFromIdaFlag(flag), "IDASolve returned " + flagName(flag, false), t_ret);
    return out;
  }
  if (flag == IDA_ROOT_RETURN && p.n_roots > 0) {
    std::vector<int> info(p.n_roots, 0);
    IDAGetRootInfo(p.mem.get(), info.data());
    for (int i = 0; i < p.n_roots; ++i)
      if (info[i] != 0) out.roots.push_back(i);
  } else if (flag != IDA_SUCCESS && flag != IDA_TSTOP_RETURN) {
    out.status = p.fail(statusFromIdaFlag(flag), "IDASolve returned unexpected " + flagName(flag, false), t_ret);
    return out;
  }
  p.t = t_ret;
  if (p.counters().steps > p.options.max_steps) {
    std::ostringstream os;
    os << "more than max_steps = " << p.options.max_steps << " internal steps";
    out.status = p.fail(IntegratorStatus::kTooMuchWork, os.str(), t_ret);
    return out;
  }
  out.reached_stop = t_ret >= t_stop;
  out.status = IntegratorStatus::kSuccess;
  return out;
}

IntegratorStatus IdaStepper::interpolate(double t, Eigen::VectorXd& x) const {
  Impl& p = *impl_;
  if (!p.mem) return p.fail(IntegratorStatus::kIllegalInput, "interpolate before a successful start", p.t);
  const int flag = IDAGetDky(p.mem.get(), t, 0, p.yout.get());
  if (flag < 0) return p.fail(statusFromIdaFlag(flag), "IDAGetDky returned " + flagName(flag, false), p.t);
  x = view(p.yout.get()).head(2 * p.n);
  return IntegratorStatus::kSuccess;
}

double IdaStepper::time() const { return impl_->t; }
Eigen::VectorXd IdaStepper::state() const {
  if (!impl_->yy) return Eigen::VectorXd();
  return view(impl_->yy.get()).head(2 * impl_->n);
}
Eigen::VectorXd IdaStepper::fullState() const {
  if (!impl_->yy) return Eigen::VectorXd();
  return view(impl_->yy.get());
}
int IdaStepper::rank() const { return impl_->r; }
const std::vector<int>& IdaStepper::independentRows() const { return impl_->rows; }
const Eigen::VectorXd& IdaStepper::phi0() const { return impl_->phi0; }
void IdaStepper::drift(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double& phi_drift, double& Gv_drift) {
  impl_->drift(q, v, phi_drift, Gv_drift);
}
StepperCounters IdaStepper::counters() const { return impl_->counters(); }
const std::string& IdaStepper::message() const { return impl_->message; }

}  // namespace dircon::integration
