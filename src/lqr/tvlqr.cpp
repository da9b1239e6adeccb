#include "lqr/tvlqr.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "common/check.h"
#include "common/error.h"
#include "common/sundials.h"

namespace dircon::lqr {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using SolverPtr = sundials::NonlinearSolverPtr;
using CvodePtr = sundials::MemoryPtr<CVodeFree>;
using sundials::ContextPtr;
using sundials::VectorPtr;
using sundials::view;


/// Everything the right-hand side needs.
struct Problem {
  ModeLinearization lin;
  MatrixXd Q, Qf;
  VectorXd r_inv;
  int N2 = 0, p = 0;
  PlanPoint point;
  std::string callback_error, cvode_message;

  Problem(const multibody::Model& model, const trajectory::Trajectory& plan, int mode, const TvlqrOptions& o)
      : lin(model, plan, mode, o.q_nominal, o.fdot_step), N2(model.nx()), p(lin.reducedDim()) {}

  int size() const { return p * N2 + p * p; }
  Eigen::Map<const MatrixXd> P(const VectorXd& y) const { return {y.data(), p, N2}; }
  Eigen::Map<const MatrixXd> Sy(const VectorXd& y) const { return {y.data() + p * N2, p, p}; }

  /// Ṗ = −P Ḟᵀ (FFᵀ)⁻¹ F (eq. 21, minimal solution); leaves A, B, F, Ḟ in `point`.
  MatrixXd pdot(double t, const MatrixXd& P) {
    lin.evaluate(t, point);
    if (point.F.rows() == 0) return MatrixXd::Zero(p, N2);
    const MatrixXd G = (point.F * point.F.transpose()).llt().solve(point.F);  // (FFᵀ)⁻¹F
    return -(P * point.Fdot.transpose()) * G;
  }

  /// (Ṗ, Ṡ_y) of the header comment at (t, P, S_y).
  void rates(double t, const MatrixXd& P, const MatrixXd& Sy_in, MatrixXd& Pd, MatrixXd& Syd) {
    Pd = pdot(t, P);
    const MatrixXd Sy = 0.5 * (Sy_in + Sy_in.transpose());
    const MatrixXd Abar = Pd * P.transpose() + P * point.A * P.transpose();
    const MatrixXd Bbar = P * point.B;
    const MatrixXd SB = Sy * Bbar;
    Syd = -(Abar.transpose() * Sy + Sy * Abar - SB * r_inv.asDiagonal() * SB.transpose() + P * Q * P.transpose());
  }

  /// ‖PPᵀ − I‖_F, ‖PFᵀ‖_F and ‖F‖_F at t.
  void drift(double t, const MatrixXd& P, double& ortho, double& null, double& F_norm) {
    MatrixXd F;
    lin.manifold(t, F);
    ortho = (P * P.transpose() - MatrixXd::Identity(p, p)).norm();
    null = F.rows() > 0 ? (P * F.transpose()).norm() : 0.0;
    F_norm = F.norm();
  }

  /// Projects P onto null F(t) and orthonormalises it; re-expresses S_y.
  void reorthonormalize(double t, Eigen::Ref<VectorXd> y) {
    MatrixXd F;
    lin.manifold(t, F);
    const MatrixXd P_old = P(y);
    MatrixXd Ph = P_old;
    if (F.rows() > 0) Ph -= (P_old * F.transpose()) * (F * F.transpose()).llt().solve(F);
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(Ph * Ph.transpose());
    const MatrixXd P_new = eig.operatorInverseSqrt() * Ph;
    const MatrixXd T = P_new * P_old.transpose();
    const MatrixXd Sy_new = T * Sy(y) * T.transpose();
    Eigen::Map<MatrixXd>(y.data(), p, N2) = P_new;
    Eigen::Map<MatrixXd>(y.data() + p * N2, p, p) = Sy_new;
  }
};

int rhsCallback(sunrealtype t, N_Vector yv, N_Vector ydotv, void* user) {
  auto* pr = static_cast<Problem*>(user);
  try {
    const VectorXd y = view(yv);
    if (!y.allFinite()) return 1;  // recoverable: CVODE retries with a smaller step
    MatrixXd Pd, Syd;
    pr->rates(t, pr->P(y), pr->Sy(y), Pd, Syd);
    if (!Pd.allFinite() || !Syd.allFinite()) return 1;
    auto out = view(ydotv);
    out.head(pr->p * pr->N2) = Eigen::Map<const VectorXd>(Pd.data(), Pd.size());
    out.tail(pr->p * pr->p) = Eigen::Map<const VectorXd>(Syd.data(), Syd.size());
    return 0;
  } catch (const std::exception& e) {
    pr->callback_error = std::string("right-hand side: ") + e.what();
    return -1;
  }
}

void errorHandler(int /*code*/, const char* module, const char* function, char* msg, void* user) {
  static_cast<Problem*>(user)->cvode_message = std::string(module) + "::" + function + ": " + msg;
}

void checkOptions(const TvlqrOptions& o) {
  auto bad = [](const std::string& what) {
    throw ArgumentError("solveConstrainedTvlqr: argument 'options': " + what);
  };
  if (!(o.rtol > 0.0) || !std::isfinite(o.rtol)) bad("rtol must be positive and finite");
  if (!(o.atol > 0.0) || !std::isfinite(o.atol)) bad("atol must be positive and finite");
  if (o.max_steps <= 0) bad("max_steps must be positive");
  if (!(o.orthonormality_tolerance > 0.0)) bad("orthonormality_tolerance must be positive");
  if (o.samples_per_interval < 1) bad("samples_per_interval must be >= 1");
  if (!(o.fdot_step > 0.0) || !std::isfinite(o.fdot_step)) bad("fdot_step must be positive and finite");
}

TvlqrSolution solveMode(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                        const TvlqrOptions& options, const MatrixXd* S_end);

}  // namespace

void TvlqrSolution::finalize() {
  if (!ok() || times.size() < 2) return;
  nx_ = static_cast<int>(S.front().rows());
  nu_ = static_cast<int>(K.front().rows());
  const Eigen::Index M = times.size();
  MatrixXd vs(nx_ * nx_, M), vsd(nx_ * nx_, M), vk(nu_ * nx_, M);
  for (Eigen::Index i = 0; i < M; ++i) {
    vs.col(i) = Eigen::Map<const VectorXd>(S[i].data(), S[i].size());
    vsd.col(i) = Eigen::Map<const VectorXd>(Sdot[i].data(), Sdot[i].size());
    vk.col(i) = Eigen::Map<const VectorXd>(K[i].data(), K[i].size());
  }
  S_spline_.emplace(times, vs, vsd);
  K_hold_.emplace(times, vk);
}

void TvlqrSolution::requireOk(const char* where) const {
  if (!ok() || !S_spline_) {
    throw LqrFailure(std::string(where) + ": the TVLQR integration failed (" + toString(status) + "): " + message +
                     "; it has no gain");
  }
}

MatrixXd TvlqrSolution::costToGoMatrix(double t) const {
  requireOk("TvlqrSolution::costToGoMatrix");
  const VectorXd s = S_spline_->value(t);
  return Eigen::Map<const MatrixXd>(s.data(), nx_, nx_);
}

MatrixXd TvlqrSolution::gain(double t) const {
  requireOk("TvlqrSolution::gain");
  const VectorXd k = K_hold_->value(t);
  return Eigen::Map<const MatrixXd>(k.data(), nu_, nx_);
}

double TvlqrSolution::costToGo(double t, const VectorXd& x_err) const {
  requireOk("TvlqrSolution::costToGo");
  checkSize("TvlqrSolution::costToGo", "x_err", x_err.size(), nx_);
  checkFinite("TvlqrSolution::costToGo", "x_err", x_err);
  return x_err.dot(costToGoMatrix(t) * x_err);
}

TvlqrSolution solveConstrainedTvlqr(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                                    const TvlqrOptions& options) {
  return solveMode(model, plan, mode, options, nullptr);
}

TvlqrSolution solveConstrainedTvlqr(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                                    const TvlqrOptions& options, const Eigen::MatrixXd& S_end) {
  const char* where = "solveConstrainedTvlqr";
  checkSize(where, "S_end (rows)", S_end.rows(), model.nx());
  checkSize(where, "S_end (cols)", S_end.cols(), model.nx());
  checkFinite(where, "S_end", S_end);
  const double asym = (S_end - S_end.transpose()).norm();
  if (asym > 1e-9 * std::max(1.0, S_end.norm())) {
    std::ostringstream os;
    os << where << ": argument 'S_end' is not symmetric: |S_end − S_endᵀ|_F = " << asym;
    throw ArgumentError(os.str());
  }
  return solveMode(model, plan, mode, options, &S_end);
}

namespace {

TvlqrSolution solveMode(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                        const TvlqrOptions& options, const MatrixXd* S_end) {
  checkOptions(options);
  Problem pr(model, plan, mode, options);
  const LqrWeights w = options.weights.q_diag.size() == 0 && options.weights.r_diag.size() == 0
                           ? LqrWeights::paperPlanar(model.nq(), model.nu())
                           : options.weights;
  w.check("solveConstrainedTvlqr", model.nx(), model.nu());
  pr.Q = w.q_diag.asDiagonal();
  pr.Qf = w.qf_diag.asDiagonal();
  pr.r_inv = w.r_diag.cwiseInverse();
  const int p = pr.p, N2 = pr.N2;
  const trajectory::Mode& M = pr.lin.mode();
  const VectorXd& breaks = M.state.times();
  const Eigen::Index N = breaks.size() - 1;
  const double T = breaks(N);

  TvlqrSolution sol;
  std::vector<double> ts;
  std::vector<double> ortho, null;
  double drift_now = 0.0;  // e of the header comment at the last sample
  // Samples are collected backward in time and reversed at the end.
  auto record = [&](double t, const VectorXd& y) {
    const MatrixXd P = pr.P(y), Sy = 0.5 * (pr.Sy(y) + pr.Sy(y).transpose());
    MatrixXd Pd, Syd;
    pr.rates(t, P, Sy, Pd, Syd);
    double e_o, e_n, F_norm;
    pr.drift(t, P, e_o, e_n, F_norm);
    drift_now = std::max(e_o, F_norm > 0.0 ? e_n / F_norm : 0.0);
    MatrixXd S = P.transpose() * Sy * P;
    MatrixXd Sd = Pd.transpose() * Sy * P + P.transpose() * Syd * P + P.transpose() * Sy * Pd;
    S = 0.5 * (S + S.transpose());
    Sd = 0.5 * (Sd + Sd.transpose());
    sol.K.push_back(pr.r_inv.asDiagonal() * (pr.point.B.transpose() * S));
    sol.S.push_back(std::move(S));
    sol.Sdot.push_back(std::move(Sd));
    sol.P.push_back(P);
    ts.push_back(t);
    ortho.push_back(e_o);
    null.push_back(e_n);
  };

  // y(T): P(T) from the QR factor of F(T)ᵀ, S_y(T) = P Q_f Pᵀ.
  VectorXd y0(pr.size());
  {
    MatrixXd F;
    pr.lin.manifold(T, F);
    MatrixXd PT;
    if (F.rows() == 0) {
      PT = MatrixXd::Identity(N2, N2);
    } else {
      const Eigen::HouseholderQR<MatrixXd> qr(F.transpose());
      const MatrixXd Qfull = qr.householderQ();
      PT = Qfull.rightCols(p).transpose();
    }
    MatrixXd SyT = PT * (S_end ? 0.5 * (*S_end + S_end->transpose()) : pr.Qf) * PT.transpose();
    SyT = 0.5 * (SyT + SyT.transpose());
    y0.head(p * N2) = Eigen::Map<const VectorXd>(PT.data(), PT.size());
    y0.tail(p * p) = Eigen::Map<const VectorXd>(SyT.data(), SyT.size());
  }

  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0) {
    sol.status = LqrStatus::kOther;
    sol.message = "SUNContext_Create failed";
    return sol;
  }
  ContextPtr ctx(raw_ctx);
  VectorPtr y(N_VNew_Serial(pr.size(), ctx.get()));
  view(y.get()) = y0;
  CvodePtr mem(CVodeCreate(CV_ADAMS, ctx.get()));
  SolverPtr nls(SUNNonlinSol_FixedPoint(y.get(), 0, ctx.get()));
  auto fail = [&](int flag, const char* call, double t) {
    sol = TvlqrSolution();
    sol.status = statusFromCvodeFlag(flag);
    std::ostringstream os;
    os.precision(17);
    char* name = CVodeGetReturnFlagName(flag);
    os << call << " returned " << (name ? name : "an unknown flag") << " at t = " << t;
    std::free(name);
    if (!pr.callback_error.empty()) os << "; " << pr.callback_error;
    if (!pr.cvode_message.empty()) os << "; " << pr.cvode_message;
    sol.message = os.str();
    if (sol.status == LqrStatus::kSuccess) sol.status = LqrStatus::kOther;
    return sol;
  };
  if (!y || !mem || !nls) return fail(CV_MEM_FAIL, "CVODE setup", T);
  int flag;
  if ((flag = CVodeInit(mem.get(), rhsCallback, T, y.get())) != CV_SUCCESS) return fail(flag, "CVodeInit", T);
  if ((flag = CVodeSetUserData(mem.get(), &pr)) != CV_SUCCESS) return fail(flag, "CVodeSetUserData", T);
  if ((flag = CVodeSetErrHandlerFn(mem.get(), errorHandler, &pr)) != CV_SUCCESS)
    return fail(flag, "CVodeSetErrHandlerFn", T);
  if ((flag = CVodeSStolerances(mem.get(), options.rtol, options.atol)) != CV_SUCCESS)
    return fail(flag, "CVodeSStolerances", T);
  if ((flag = CVodeSetMaxNumSteps(mem.get(), options.max_steps)) != CV_SUCCESS)
    return fail(flag, "CVodeSetMaxNumSteps", T);
  if ((flag = CVodeSetNonlinearSolver(mem.get(), nls.get())) != CV_SUCCESS)
    return fail(flag, "CVodeSetNonlinearSolver", T);

  try {
    record(T, y0);
    for (Eigen::Index i = N - 1; i >= 0; --i) {
      const double t_lo = breaks(i), t_hi = breaks(i + 1);
      if ((flag = CVodeSetStopTime(mem.get(), t_lo)) != CV_SUCCESS) return fail(flag, "CVodeSetStopTime", t_hi);
      const int K = options.samples_per_interval;
      for (int j = 1; j <= K; ++j) {
        const double tout = j == K ? t_lo : t_hi - (t_hi - t_lo) * j / K;
        double tret = t_hi;
        flag = CVode(mem.get(), tout, y.get(), &tret, CV_NORMAL);
        if (flag < 0) return fail(flag, "CVode", tret);
        if (j == K) tret = t_lo;  // at the stop time exactly
        record(tret, view(y.get()));
      }
      long steps = 0, rhs = 0;
      CVodeGetNumSteps(mem.get(), &steps);
      CVodeGetNumRhsEvals(mem.get(), &rhs);
      sol.steps += steps;
      sol.rhs_evaluations += rhs;
      if (i == 0) break;
      // Restart past the breakpoint; re-orthonormalise P on drift.
      Eigen::Map<VectorXd> yv = view(y.get());
      if (drift_now > options.orthonormality_tolerance) {
        pr.reorthonormalize(t_lo, yv);
        ++sol.reorthonormalizations;
      }
      if ((flag = CVodeReInit(mem.get(), t_lo, y.get())) != CV_SUCCESS) return fail(flag, "CVodeReInit", t_lo);
    }
  } catch (const std::exception& e) {  // from the linearisation outside CVODE's calls (e.g. a rank change)
    sol = TvlqrSolution();
    sol.status = LqrStatus::kRhsFailure;
    sol.message = std::string("right-hand side: ") + e.what();
    return sol;
  }
  const Eigen::Index S = static_cast<Eigen::Index>(ts.size());
  sol.times.resize(S);
  sol.orthonormality_error.resize(S);
  sol.nullspace_error.resize(S);
  for (Eigen::Index k = 0; k < S; ++k) {
    sol.times(k) = ts[S - 1 - k];
    sol.orthonormality_error(k) = ortho[S - 1 - k];
    sol.nullspace_error(k) = null[S - 1 - k];
  }
  std::reverse(sol.S.begin(), sol.S.end());
  std::reverse(sol.Sdot.begin(), sol.Sdot.end());
  std::reverse(sol.K.begin(), sol.K.end());
  std::reverse(sol.P.begin(), sol.P.end());
  sol.status = LqrStatus::kSuccess;
  sol.finalize();
  return sol;
}

}  // namespace

}  // namespace dircon::lqr
