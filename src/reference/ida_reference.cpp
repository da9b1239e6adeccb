#include "reference/ida_reference.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>

#include <Eigen/LU>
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
#include "trajectory/trajectory.h"

namespace dircon::reference {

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
    // IDA_ROOT_RETURN and IDA_WARNING cannot occur here (no root functions,
    // no IDACalcIC) and are reported as unexpected; the rest are resource or
    // internal errors.
    case IDA_ROOT_RETURN:
    case IDA_WARNING:
    case IDA_RTFUNC_FAIL:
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

const IdaResult& IdaResult::orThrow() const {
  if (!ok()) throw IntegrationError(status, std::string("integrateIda: ") + toString(status) + ": " + message);
  return *this;
}

namespace {

// ---------------------------------------------------------------- RAII ----
using sundials::ContextPtr;
using sundials::VectorPtr;
using sundials::view;
struct MatrixDeleter {
  void operator()(_generic_SUNMatrix* A) const { SUNMatDestroy(A); }
};
struct LinearSolverDeleter {
  void operator()(_generic_SUNLinearSolver* LS) const { SUNLinSolFree(LS); }
};
struct IdaDeleter {
  void operator()(void* mem) const { IDAFree(&mem); }
};
using MatrixPtr = std::unique_ptr<_generic_SUNMatrix, MatrixDeleter>;
using LinearSolverPtr = std::unique_ptr<_generic_SUNLinearSolver, LinearSolverDeleter>;
using IdaPtr = std::unique_ptr<void, IdaDeleter>;


std::string flagName(long flag, bool linear_solver) {
  char* name = linear_solver ? IDAGetLinReturnFlagName(flag) : IDAGetReturnFlagName(flag);
  std::string s = name ? name : "unknown flag";
  std::free(name);
  return s;
}

// ------------------------------------------------------------- problem ----
/// Everything the residual needs. Layout of y: [q (n) | v (n) | μ (r) | λ_r (r)].
struct Problem {
  const Model& model;
  const ConstraintSet& set;
  const FirstOrderHold& input;
  int n = 0;  ///< nq = nv
  int d = 0;  ///< all constraint rows
  int r = 0;  ///< independent rows integrated
  std::vector<int> rows;
  Eigen::VectorXd phi0;  ///< φ(q0), all d rows
  Data<double> data_d;
  Data<AD> data_ad;
  std::string callback_error;  ///< message of an exception caught inside a callback
  std::string ida_message;     ///< last message from IDA's error handler

  Problem(const Model& m, const ConstraintSet& s, const FirstOrderHold& u)
      : model(m), set(s), input(u), data_d(m), data_ad(m) {}
  int size() const { return 2 * n + 2 * r; }

  template <class S>
  Data<S>& data() {
    if constexpr (std::is_same_v<S, double>) return data_d;
    else return data_ad;
  }

  /// F(t, y, ẏ) of the GGL system (header comment). ẏ enters linearly.
  template <class S>
  void residual(double t, const VecX<S>& y, const Eigen::VectorXd& yp, const Eigen::VectorXd& u, VecX<S>& F) {
    Data<S>& dat = data<S>();
    const auto q = y.segment(0, n);
    const auto v = y.segment(n, n);
    multibody::forwardKinematics(model, dat, q, v);
    F.resize(size());
    const VecX<S> C = multibody::biasForces(model, dat, q, v);
    multibody::massMatrix(model, dat);
    F.segment(n, n) = dat.H * yp.segment(n, n).cast<S>() + C - (model.B * u).cast<S>();
    F.segment(0, n) = yp.segment(0, n).cast<S>() - v;
    if (r == 0) return;
    VecX<S> phi;
    MatX<S> J;
    multibody::constraintKinematics<S>(model, dat, set, &phi, &J, nullptr);
    MatX<S> Jr(r, n);
    for (int i = 0; i < r; ++i) {
      Jr.row(i) = J.row(rows[i]);
      F(2 * n + i) = phi(rows[i]) - phi0(rows[i]);
    }
    const auto mu = y.segment(2 * n, r);
    const auto lam = y.segment(2 * n + r, r);
    F.segment(0, n) -= Jr.transpose() * mu;
    F.segment(n, n) -= Jr.transpose() * lam;
    F.segment(2 * n + r, r) = Jr * v;
  }

  /// |φ(q) - φ0|∞ and |J v|∞ over all d rows.
  void drift(const Eigen::VectorXd& q, const Eigen::VectorXd& v, double& phi_drift, double& Jv_drift) {
    phi_drift = Jv_drift = 0.0;
    if (d == 0) return;
    multibody::forwardKinematics(model, data_d, q);
    Eigen::VectorXd phi;
    Eigen::MatrixXd J;
    multibody::constraintKinematics<double>(model, data_d, set, &phi, &J, nullptr);
    phi_drift = (phi - phi0).lpNorm<Eigen::Infinity>();
    Jv_drift = (J * v).lpNorm<Eigen::Infinity>();
  }

  /// Removes the residual constraint error that IDA's Newton iteration
  /// leaves (of the order of the tolerances) before a restart, so that the
  /// restart, like the start, has F(y, ẏ) = 0 to round-off:
  /// q ← q - J_r⁺(φ_r(q) - φ_r0) (Gauss-Newton, a few passes), then
  /// v ← v - J_r⁺ J_r v, with J_r⁺ = J_rᵀ(J_r J_rᵀ)⁻¹ (the least-norm change).
  void projectOntoManifold(Eigen::Ref<Eigen::VectorXd> y) {
    if (r == 0) return;
    Eigen::VectorXd phi;
    Eigen::MatrixXd J, Jr(r, n);
    Eigen::VectorXd e(r);
    for (int pass = 0; pass < 3; ++pass) {
      multibody::forwardKinematics(model, data_d, y.segment(0, n));
      multibody::constraintKinematics<double>(model, data_d, set, &phi, &J, nullptr);
      for (int i = 0; i < r; ++i) {
        Jr.row(i) = J.row(rows[i]);
        e(i) = phi(rows[i]) - phi0(rows[i]);
      }
      if (pass == 2 || e.lpNorm<Eigen::Infinity>() == 0.0) break;
      y.segment(0, n) -= Jr.transpose() * (Jr * Jr.transpose()).ldlt().solve(e);
    }
    const Eigen::VectorXd Jv = Jr * y.segment(n, n);
    y.segment(n, n) -= Jr.transpose() * (Jr * Jr.transpose()).ldlt().solve(Jv);
  }

  /// Consistent (y, ẏ) at time t from (q, v, μ): v̇ and λ_r from the
  /// constrained dynamics, q̇ = v + J_rᵀμ. The least-norm λ (d rows) of
  /// constrainedForwardDynamics maps to the integrated rows by
  /// λ_r = Tᵀλ with J = T J_r, T = J J_rᵀ (J_r J_rᵀ)⁻¹ (so Jᵀλ = J_rᵀλ_r).
  void makeConsistent(double t, Eigen::Ref<Eigen::VectorXd> y, Eigen::Ref<Eigen::VectorXd> yp) {
    projectOntoManifold(y);
    const Eigen::VectorXd q = y.segment(0, n), v = y.segment(n, n);
    const auto acc = multibody::constrainedForwardDynamics(model, data_d, set, q, v, input.value(t));
    yp.setZero();
    yp.segment(n, n) = acc.vdot;
    yp.segment(0, n) = v;
    if (r == 0) return;
    Eigen::MatrixXd J;
    multibody::constraintKinematics<double>(model, data_d, set, nullptr, &J, nullptr);
    Eigen::MatrixXd Jr(r, n);
    for (int i = 0; i < r; ++i) Jr.row(i) = J.row(rows[i]);
    const Eigen::MatrixXd T = (Jr * Jr.transpose()).ldlt().solve(Jr * J.transpose()).transpose();
    y.segment(2 * n + r, r) = T.transpose() * acc.lambda;
    yp.segment(0, n) += Jr.transpose() * y.segment(2 * n, r);
  }
};

/// Autodiff functor z = y ↦ F(t, y, ẏ) at fixed t, ẏ.
struct ResidualOfY {
  Problem* p;
  double t;
  const Eigen::VectorXd* yp;
  const Eigen::VectorXd* u;
  template <class S>
  void operator()(const VecX<S>& y, VecX<S>& F) const {
    p->residual<S>(t, y, *yp, *u, F);
  }
};

int residualCallback(sunrealtype t, N_Vector yy, N_Vector yp, N_Vector rr, void* user) {
  auto* p = static_cast<Problem*>(user);
  try {
    const Eigen::VectorXd y = view(yy), ydot = view(yp);
    if (!y.allFinite()) return 1;  // recoverable: IDA retries with a smaller step
    Eigen::VectorXd F;
    p->residual<double>(t, y, ydot, p->input.value(t), F);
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
  auto* p = static_cast<Problem*>(user);
  try {
    const Eigen::VectorXd y = view(yy), ydot = view(yp);
    if (!y.allFinite()) return 1;
    const Eigen::VectorXd u = p->input.value(t);
    Eigen::MatrixXd dF_dy;
    multibody::autodiffJacobian(ResidualOfY{p, t, &ydot, &u}, y, nullptr, dF_dy);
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

void errorHandler(int /*code*/, const char* module, const char* function, char* msg, void* user) {
  auto* p = static_cast<Problem*>(user);
  p->ida_message = std::string(module) + "::" + function + ": " + msg;
}

// ------------------------------------------------------------ checks -----
void checkArguments(const Model& model, const FirstOrderHold& input, const Eigen::VectorXd& x0,
                    const Eigen::VectorXd& output_times, const IdaOptions& opt) {
  const char* where = "integrateIda";
  checkSize(where, "x0", x0.size(), model.nx());
  checkFinite(where, "x0", x0);
  if (input.nu() != model.nu()) {
    std::ostringstream os;
    os << where << ": argument 'input' has " << input.nu() << " channels, the model '" << model.name << "' has nu = "
       << model.nu();
    throw ArgumentError(os.str());
  }
  if (output_times.size() == 0) throw ArgumentError(std::string(where) + ": argument 'output_times' is empty");
  checkFinite(where, "output_times", output_times);
  for (Eigen::Index k = 0; k < output_times.size(); ++k) {
    std::ostringstream os;
    os.precision(17);
    if (output_times(k) < input.startTime() || output_times(k) > input.endTime()) {
      os << where << ": argument 'output_times' entry " << k << " = " << output_times(k)
         << " is outside the input's span [" << input.startTime() << ", " << input.endTime() << "]";
      throw ArgumentError(os.str());
    }
    if (k > 0 && output_times(k) < output_times(k - 1)) {
      os << where << ": argument 'output_times' must be non-decreasing, but entry " << k << " = " << output_times(k)
         << " < entry " << k - 1 << " = " << output_times(k - 1);
      throw ArgumentError(os.str());
    }
  }
  auto bad = [&](const std::string& what) {
    throw ArgumentError(std::string(where) + ": argument 'options': " + what);
  };
  if (!(opt.rtol > 0.0) || !std::isfinite(opt.rtol)) bad("rtol must be positive and finite");
  if (!std::isfinite(opt.atol)) bad("atol must be finite");
  if (opt.max_steps <= 0) bad("max_steps must be positive");
  if (!(opt.max_step_size >= 0.0) || !std::isfinite(opt.max_step_size)) bad("max_step_size must be >= 0 and finite");
  if (!(opt.manifold_tolerance > 0.0)) bad("manifold_tolerance must be positive");
  if (!(opt.algebraic_atol > 0.0) || !std::isfinite(opt.algebraic_atol)) bad("algebraic_atol must be positive and finite");
  if (!(opt.initial_step >= 0.0) || !std::isfinite(opt.initial_step)) bad("initial_step must be >= 0 and finite");
}

/// Independent rows of J at q0 (multibody::independentRows, tolerance kRankTolerance),
/// φ0, and the manifold check of x0.
void setUpConstraints(Problem& p, const Eigen::VectorXd& x0, double tolerance) {
  const Model& model = p.model;
  p.n = model.nq();
  p.d = multibody::constraintRows(model, p.set);
  p.phi0 = Eigen::VectorXd::Zero(p.d);
  if (p.d == 0) return;
  const Eigen::VectorXd q0 = x0.head(p.n), v0 = x0.tail(p.n);
  multibody::forwardKinematics(model, p.data_d, q0);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model, p.data_d, p.set, &p.phi0, &J, nullptr);
  // Loops must be closed at q0; contacts are held wherever they are.
  const int loop_rows = multibody::contactRowOffset(model, p.set, 0);
  const double loop_error = loop_rows > 0 ? p.phi0.head(loop_rows).lpNorm<Eigen::Infinity>() : 0.0;
  const double Jv_error = (J * v0).lpNorm<Eigen::Infinity>();
  if (loop_error > tolerance || Jv_error > tolerance) {
    std::ostringstream os;
    os << "integrateIda: argument 'x0' is off the constraint manifold of model '" << model.name
       << "': |phi_loops(q0)| = " << loop_error << ", |J(q0) v0| = " << Jv_error << " (tolerance " << tolerance
       << ")";
    throw ArgumentError(os.str());
  }
  p.r = multibody::independentRows(J, p.rows);  // the rows constrainedForwardDynamics uses
}

/// Accumulated IDA counters (IDAReInit resets them).
struct Counters {
  long steps = 0, res = 0, jac = 0, etf = 0, ncf = 0;
  void read(void* mem, bool autodiff) {
    IDAGetNumSteps(mem, &steps);
    IDAGetNumResEvals(mem, &res);
    if (autodiff) IDAGetNumJacEvals(mem, &jac);
    IDAGetNumErrTestFails(mem, &etf);
    IDAGetNumNonlinSolvConvFails(mem, &ncf);
  }
};

}  // namespace

IdaResult integrateIda(const Model& model, const ConstraintSet& set, const FirstOrderHold& input,
                       const Eigen::VectorXd& x0, const Eigen::VectorXd& output_times, const IdaOptions& options) {
  checkArguments(model, input, x0, output_times, options);
  Problem p(model, set, input);
  setUpConstraints(p, x0, options.manifold_tolerance);
  const int n = p.n, N = p.size();
  const double t0 = input.startTime();
  const double t_end = output_times(output_times.size() - 1);

  IdaResult result;
  result.rank = p.r;
  result.independent_rows = p.rows;
  const bool autodiff = options.jacobian == IdaJacobian::kAutodiff;
  Counters total;

  auto fail = [&](IntegratorStatus status, const std::string& what, double t) {
    std::ostringstream os;
    os.precision(17);
    os << what << " at t = " << t;
    if (!p.ida_message.empty()) os << " [" << p.ida_message << "]";
    if (!p.callback_error.empty()) os << " [" << p.callback_error << "]";
    result.status = status;
    result.message = os.str();
    result.t.resize(0);
    result.x.resize(0, 0);
    result.lambda.resize(0, 0);
    return result;
  };

  // --- SUNDIALS objects, freed in reverse order of declaration.
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0 || !raw_ctx)
    return fail(IntegratorStatus::kOther, "SUNContext_Create failed", t0);
  ContextPtr ctx(raw_ctx);
  VectorPtr yy(N_VNew_Serial(N, ctx.get())), yp(N_VNew_Serial(N, ctx.get())), id(N_VNew_Serial(N, ctx.get())),
      atol(N_VNew_Serial(N, ctx.get())), yout(N_VNew_Serial(N, ctx.get()));
  if (!yy || !yp || !id || !atol || !yout) return fail(IntegratorStatus::kOther, "N_VNew_Serial failed", t0);
  MatrixPtr A(SUNDenseMatrix(N, N, ctx.get()));
  if (!A) return fail(IntegratorStatus::kOther, "SUNDenseMatrix failed", t0);
  LinearSolverPtr LS(SUNLinSol_Dense(yy.get(), A.get(), ctx.get()));
  if (!LS) return fail(IntegratorStatus::kOther, "SUNLinSol_Dense failed", t0);
  IdaPtr mem(IDACreate(ctx.get()));
  if (!mem) return fail(IntegratorStatus::kOther, "IDACreate failed", t0);

  // --- Consistent initial values.
  auto y = view(yy.get());
  auto ydot = view(yp.get());
  y.setZero();
  y.head(2 * n) = x0;
  try {
    p.makeConsistent(t0, y, ydot);
  } catch (const std::exception& e) {
    throw ArgumentError(std::string("integrateIda: argument 'x0': consistent initial values failed: ") + e.what());
  }
  view(id.get()).head(2 * n).setOnes();
  view(id.get()).tail(2 * p.r).setZero();
  view(atol.get()).head(2 * n).setConstant(options.atol > 0.0 ? options.atol : options.rtol);
  view(atol.get()).tail(2 * p.r).setConstant(options.algebraic_atol);

  auto check = [&](int flag, const char* call, bool linear_solver = false) {
    if (flag >= 0) return true;
    fail(linear_solver ? statusFromIdaLsFlag(flag) : statusFromIdaFlag(flag),
         std::string(call) + " returned " + flagName(flag, linear_solver), t0);
    return false;
  };
  if (!check(IDAInit(mem.get(), residualCallback, t0, yy.get(), yp.get()), "IDAInit")) return result;
  if (!check(IDASetErrHandlerFn(mem.get(), errorHandler, &p), "IDASetErrHandlerFn")) return result;
  if (!check(IDASVtolerances(mem.get(), options.rtol, atol.get()), "IDASVtolerances")) return result;
  if (!check(IDASetUserData(mem.get(), &p), "IDASetUserData")) return result;
  if (!check(IDASetLinearSolver(mem.get(), LS.get(), A.get()), "IDASetLinearSolver", true)) return result;
  if (autodiff && !check(IDASetJacFn(mem.get(), jacobianCallback), "IDASetJacFn", true)) return result;
  if (!check(IDASetId(mem.get(), id.get()), "IDASetId")) return result;
  if (!check(IDASetSuppressAlg(mem.get(), SUNTRUE), "IDASetSuppressAlg")) return result;
  if (!check(IDASetMaxNumSteps(mem.get(), options.max_steps), "IDASetMaxNumSteps")) return result;
  if (options.initial_step > 0.0 && !check(IDASetInitStep(mem.get(), options.initial_step), "IDASetInitStep"))
    return result;
  if (options.max_step_size > 0.0 &&
      !check(IDASetMaxStep(mem.get(), options.max_step_size), "IDASetMaxStep"))
    return result;

  // --- Outputs.
  const Eigen::Index nt = output_times.size();
  result.t = output_times;
  result.x.resize(2 * n, nt);
  result.lambda.resize(p.d, nt);
  Eigen::Index next_out = 0;
  auto record = [&](const Eigen::VectorXd& ys) {
    const double to = output_times(next_out);
    const Eigen::VectorXd q = ys.head(n), v = ys.segment(n, n);
    result.x.col(next_out) = ys.head(2 * n);
    const auto acc = multibody::constrainedForwardDynamics(model, p.data_d, set, q, v, input.value(to));
    result.lambda.col(next_out) = acc.lambda;
    ++next_out;
  };
  auto track_drift = [&](const Eigen::VectorXd& ys) {
    double dphi, dJv;
    p.drift(ys.head(n), ys.segment(n, n), dphi, dJv);
    result.max_phi_drift = std::max(result.max_phi_drift, dphi);
    result.max_Jv_drift = std::max(result.max_Jv_drift, dJv);
  };
  track_drift(y);
  while (next_out < nt && output_times(next_out) <= t0) record(y);

  // --- Knot intervals: stop at every knot, restart with fresh history.
  const Eigen::VectorXd& knots = input.times();
  double t = t0;
  for (Eigen::Index k = 1; k < knots.size() && next_out < nt; ++k) {
    if (knots(k) <= t) continue;
    const double t_stop = std::min(knots(k), t_end);
    if (t > t0) {
      Eigen::Map<Eigen::VectorXd> ys = view(yy.get()), yps = view(yp.get());
      p.makeConsistent(t, ys, yps);
      // Restart with the step size IDA would have tried next (IDA's own h0
      // estimate after a restart is ~rtol-sized, and at h ~ 1e-12 the index-2
      // Newton matrix, condition ~ 1/h², is too ill-conditioned to converge);
      // the error test shrinks it as far as order 1 needs.
      sunrealtype h_next = 0.0;
      IDAGetCurrentStep(mem.get(), &h_next);
      if (!check(IDAReInit(mem.get(), t, yy.get(), yp.get()), "IDAReInit")) return result;
      const double h_restart = options.initial_step > 0.0 ? options.initial_step : h_next;
      if (h_restart > 0.0 && !check(IDASetInitStep(mem.get(), h_restart), "IDASetInitStep")) return result;
      ++result.restarts;
    }
    const long steps_before_interval = total.steps;
    for (;;) {
      // Stop exactly at the knot, and (without a restart) at output times.
      double t_target = t_stop;
      if (options.stop_at_outputs && next_out < nt && output_times(next_out) > t) t_target = std::min(t_target, output_times(next_out));
      if (!check(IDASetStopTime(mem.get(), t_target), "IDASetStopTime")) return result;
      sunrealtype t_ret = t;
      const int flag = IDASolve(mem.get(), t_target, &t_ret, yy.get(), yp.get(), IDA_ONE_STEP);
      if (flag < 0) {
        Counters c;
        c.read(mem.get(), autodiff);
        result.steps = steps_before_interval + c.steps;
        return fail(statusFromIdaFlag(flag), "IDASolve returned " + flagName(flag, false), t_ret);
      }
      if (flag != IDA_SUCCESS && flag != IDA_TSTOP_RETURN)
        return fail(statusFromIdaFlag(flag), "IDASolve returned unexpected " + flagName(flag, false), t_ret);
      t = t_ret;
      Counters c;
      c.read(mem.get(), autodiff);
      if (steps_before_interval + c.steps > options.max_steps) {
        result.steps = steps_before_interval + c.steps;
        std::ostringstream os;
        os << "more than max_steps = " << options.max_steps << " internal steps";
        return fail(IntegratorStatus::kTooMuchWork, os.str(), t);
      }
      const Eigen::VectorXd ys = view(yy.get());
      track_drift(ys);
      while (next_out < nt && output_times(next_out) <= t) {
        if (output_times(next_out) == t) {
          record(ys);
        } else {
          const int dflag = IDAGetDky(mem.get(), output_times(next_out), 0, yout.get());
          if (dflag < 0) return fail(statusFromIdaFlag(dflag), "IDAGetDky returned " + flagName(dflag, false), t);
          record(view(yout.get()));
        }
      }
      if (t >= t_stop) {
        total.steps = steps_before_interval + c.steps;
        total.res += c.res;
        total.jac += c.jac;
        total.etf += c.etf;
        total.ncf += c.ncf;
        break;
      }
    }
  }
  result.steps = total.steps;
  result.residual_evals = total.res;
  result.jacobian_evals = total.jac;
  result.error_test_failures = total.etf;
  result.nonlinear_failures = total.ncf;
  if (next_out < nt) return fail(IntegratorStatus::kOther, "integration ended before the last output time", t);
  result.status = IntegratorStatus::kSuccess;
  return result;
}

IdaResult replayMode(const Model& model, const trajectory::Trajectory& plan, int mode,
                     const Eigen::VectorXd& output_times, const IdaOptions& options) {
  plan.checkModel("replayMode", model);
  const trajectory::Mode& M = plan.mode(mode);
  const ConstraintSet set = multibody::makeConstraintSet(model, M.contacts);
  return integrateIda(model, set, M.input, M.state.value(M.startTime()), output_times, options);
}

}  // namespace dircon::reference
