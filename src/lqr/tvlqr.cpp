#include "lqr/tvlqr.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <memory>
#include <optional>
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
#include "lqr/matrix_hermite.h"

namespace dircon::lqr {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

using SolverPtr = sundials::NonlinearSolverPtr;
using CvodePtr = sundials::MemoryPtr<CVodeFree>;
using sundials::ContextPtr;
using sundials::VectorPtr;
using sundials::view;


/// The Riccati ODE of one mode: everything its right-hand side needs.
struct RiccatiOde {
  ModeLinearization lin;
  MatrixXd Q, Qf;
  VectorXd r_inv;
  int N2 = 0, p = 0;
  PlanPoint point;
  Eigen::Index piece = -1;  ///< the spline interval being integrated (its cubic at both ends)
  std::string callback_error, cvode_message;

  RiccatiOde(const multibody::Model& model, const trajectory::Trajectory& plan, int mode, const TvlqrOptions& o)
      : lin(model, plan, mode, o.q_nominal, o.fdot_step), N2(model.nx()), p(lin.reducedDim()) {}

  int size() const { return p * N2 + p * p; }
  Eigen::Map<const MatrixXd> P(const VectorXd& y) const { return {y.data(), p, N2}; }
  Eigen::Map<const MatrixXd> Sy(const VectorXd& y) const { return {y.data() + p * N2, p, p}; }

  /// Ṗ = −P Ḟᵀ (FFᵀ)⁻¹ F (eq. 21, minimal solution); leaves A, B, F, Ḟ in `point`.
  MatrixXd pdot(double t, const MatrixXd& P) {
    lin.evaluate(t, point, piece);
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
  auto* pr = static_cast<RiccatiOde*>(user);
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
  static_cast<RiccatiOde*>(user)->cvode_message = std::string(module) + "::" + function + ": " + msg;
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
  if (!(o.sample_tolerance > 0.0)) bad("sample_tolerance must be positive (+inf: no refinement)");
  if (o.max_samples < 2) bad("max_samples must be >= 2");
  if (o.output_times.size() > 1000000) bad("output_times has more than 1e6 entries");
  for (double t : o.output_times)
    if (!std::isfinite(t)) bad("output_times has a non-finite entry");
}

TvlqrSolution solveMode(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                        const TvlqrOptions& options, const MatrixXd* S_end);

}  // namespace

void TvlqrSolution::requireOk(const char* where) const {
  if (!ok() || times.size() == 0) {
    throw LqrFailure(std::string(where) + ": the TVLQR integration failed (" + toString(status) + "): " + message +
                     "; it has no gain");
  }
}

void TvlqrSolution::checkTime(const char* where, double t) const {
  const double t0 = times(0), t1 = times(times.size() - 1);
  if (!std::isfinite(t) || t < t0 || t > t1) {
    std::ostringstream os;
    os.precision(17);
    os << where << ": argument 't' = " << t << " is outside the samples [" << t0 << ", " << t1 << "]";
    throw ArgumentError(os.str());
  }
}

MatrixXd TvlqrSolution::costToGoMatrix(double t) const {
  requireOk("TvlqrSolution::costToGoMatrix");
  checkTime("TvlqrSolution::costToGoMatrix", t);
  return MatrixHermiteSamples{times, S, Sdot, breakpoint_samples, Sdot_before}.value(t);
}

MatrixXd TvlqrSolution::gain(double t) const {
  requireOk("TvlqrSolution::gain");
  checkTime("TvlqrSolution::gain", t);
  return MatrixHermiteSamples{times, K, Kdot, breakpoint_samples, Kdot_before}.value(t);
}

double TvlqrSolution::costToGo(double t, const VectorXd& x_err) const {
  requireOk("TvlqrSolution::costToGo");
  checkSize("TvlqrSolution::costToGo", "x_err", x_err.size(), S.front().rows());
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

MatrixXd symmetric(const MatrixXd& X) { return 0.5 * (X + X.transpose()); }

double relativeError(const MatrixXd& approx, const MatrixXd& exact) {
  const double e = (approx - exact).norm(), n = exact.norm();
  return n > 0.0 ? e / n : e;
}

/// S, K and their slopes at one time (tvlqr.h, "Samples").
struct Sample {
  double t = 0.0;
  MatrixXd P, S, Sd, Sd_before, K, Kd, Kd_before;
  double ortho = 0.0, null = 0.0, drift = 0.0;  ///< ‖PPᵀ − I‖_F, ‖PFᵀ‖_F, e of the file comment
  bool breakpoint = false;                      ///< Sd_before, Kd_before from the earlier spline interval
};

/// The samples of one mode, collected backward in time, with the midpoint
/// refinement of the file comment inside each CVODE step.
class Sampler {
 public:
  static constexpr int kOverBudget = 1;  ///< cover(): more than max_samples samples

  Sampler(RiccatiOde& pr, const TvlqrOptions& o) : pr_(pr), tol_(o.sample_tolerance), budget_(o.max_samples) {}

  /// The sample at (t, y) on spline interval `piece`.
  Sample make(double t, const VectorXd& y, Eigen::Index piece) {
    Sample s;
    s.t = t;
    s.P = pr_.P(y);
    const MatrixXd Sy = symmetric(pr_.Sy(y));
    MatrixXd Pd, Syd;
    const Eigen::Index integrating = pr_.piece;
    pr_.piece = piece;
    pr_.rates(t, s.P, Sy, Pd, Syd);
    pr_.piece = integrating;
    s.S = symmetric(s.P.transpose() * Sy * s.P);
    s.Sd = symmetric(Pd.transpose() * Sy * s.P + s.P.transpose() * Syd * s.P + s.P.transpose() * Sy * Pd);
    const MatrixXd B = pr_.point.B;
    MatrixXd Bdot;
    pr_.lin.inputMatrixRate(t, piece, Bdot);
    s.K = pr_.r_inv.asDiagonal() * (B.transpose() * s.S);
    s.Kd = pr_.r_inv.asDiagonal() * (Bdot.transpose() * s.S + B.transpose() * s.Sd);
    s.Sd_before = s.Sd;
    s.Kd_before = s.Kd;
    double F_norm;
    pr_.drift(t, s.P, s.ortho, s.null, F_norm);
    s.drift = std::max(s.ortho, F_norm > 0.0 ? s.null / F_norm : 0.0);
    return s;
  }

  /// The last sample is the spline breakpoint where interval `before`
  /// ends: its slopes before it come from that interval's cubic.
  void slopesBefore(Eigen::Index before, const VectorXd& y) {
    Sample& last = samples.back();
    const Sample s = make(last.t, y, before);
    last.Sd_before = s.Sd;
    last.Kd_before = s.Kd;
    last.breakpoint = true;
  }

  /// Records `a`, earlier than the last sample and inside CVODE's last step,
  /// after the samples between them that the midpoint test needs. Returns 0,
  /// a CVodeGetDky flag, or kOverBudget.
  int cover(Sample a, int depth, void* cvode, N_Vector scratch) {
    const Sample& b = samples.back();
    const double tm = 0.5 * (a.t + b.t);
    int flag = CVodeGetDky(cvode, tm, 0, scratch);
    if (flag != CV_SUCCESS) return flag;
    // S and K at the midpoint (their slopes only if it becomes a sample).
    const VectorXd y_mid = view(scratch);
    const MatrixXd P = pr_.P(y_mid), Sy = symmetric(pr_.Sy(y_mid));
    const MatrixXd S_mid = symmetric(P.transpose() * Sy * P);
    const MatrixXd K_mid = pr_.r_inv.asDiagonal() * (pr_.lin.inputMatrix(tm, pr_.piece).transpose() * S_mid);
    const double e = std::max(relativeError(cubicHermite(a.t, a.S, a.Sd, b.t, b.S, b.Sd_before, tm), S_mid),
                              relativeError(cubicHermite(a.t, a.K, a.Kd, b.t, b.K, b.Kd_before, tm), K_mid));
    const bool limit = depth >= 30 || b.t - a.t <= 1e-13 * std::max(1.0, std::abs(b.t));
    if (e <= tol_ || limit) {
      max_error = std::max(max_error, e);
      if (static_cast<long>(samples.size()) >= budget_) return kOverBudget;
      samples.push_back(std::move(a));
      return 0;
    }
    if ((flag = cover(make(tm, y_mid, pr_.piece), depth + 1, cvode, scratch)) != 0) return flag;
    return cover(std::move(a), depth + 1, cvode, scratch);
  }

  std::vector<Sample> samples;  ///< descending in time
  double max_error = 0.0;

 private:
  RiccatiOde& pr_;
  double tol_;
  long budget_;
};

/// The stop times of spline interval [t_lo, t_hi], descending, ending at
/// t_lo: samples_per_interval equally spaced ones and the output_times inside.
std::vector<double> stopTimes(double t_lo, double t_hi, const TvlqrOptions& o) {
  std::vector<double> stops;
  const int K = o.samples_per_interval;
  for (int j = 1; j < K; ++j) stops.push_back(t_hi - (t_hi - t_lo) * j / K);
  for (double t : o.output_times)
    if (t > t_lo && t < t_hi) stops.push_back(t);
  std::sort(stops.begin(), stops.end(), std::greater<double>());
  stops.erase(std::unique(stops.begin(), stops.end()), stops.end());
  stops.push_back(t_lo);
  return stops;
}

/// The backward integration of one mode (file comment of tvlqr.h).
class ModeIntegrator {
 public:
  ModeIntegrator(RiccatiOde& pr, const TvlqrOptions& o) : pr_(pr), o_(o), sampler_(pr, o) {}

  /// CVODE from y(T); the first sample. An empty optional on success.
  std::optional<TvlqrSolution> start(double T, const VectorXd& y0);
  /// Spline interval i, from its end to its start (and the restart there).
  std::optional<TvlqrSolution> interval(Eigen::Index i, double t_lo, double t_hi);
  /// The samples ascending in time.
  TvlqrSolution result() const;

 private:
  TvlqrSolution failure(int flag, const char* call, double t) const;

  RiccatiOde& pr_;
  const TvlqrOptions& o_;
  Sampler sampler_;
  ContextPtr ctx_;
  VectorPtr y_, scratch_;
  CvodePtr mem_;
  SolverPtr nls_;
  int reorthonormalizations_ = 0;
  long steps_ = 0, rhs_ = 0;
};

TvlqrSolution ModeIntegrator::failure(int flag, const char* call, double t) const {
  TvlqrSolution sol;
  sol.status = flag == Sampler::kOverBudget ? LqrStatus::kTooMuchWork : statusFromCvodeFlag(flag);
  std::ostringstream os;
  os.precision(17);
  if (flag == Sampler::kOverBudget) {
    os << "more than max_samples = " << o_.max_samples << " samples at t = " << t
       << " (sample_tolerance = " << o_.sample_tolerance << ")";
  } else if (flag == CV_TOO_MUCH_WORK && std::string(call) == "CVode") {
    os << "CV_TOO_MUCH_WORK: CVode took more than max_steps = " << o_.max_steps << " steps in one spline interval at t = " << t;
  } else {
    char* name = CVodeGetReturnFlagName(flag);
    os << call << " returned " << (name ? name : "an unknown flag") << " at t = " << t;
    std::free(name);
  }
  if (!pr_.callback_error.empty()) os << "; " << pr_.callback_error;
  if (!pr_.cvode_message.empty()) os << "; " << pr_.cvode_message;
  sol.message = os.str();
  if (sol.status == LqrStatus::kSuccess) sol.status = LqrStatus::kOther;
  return sol;
}

std::optional<TvlqrSolution> ModeIntegrator::start(double T, const VectorXd& y0) {
  SUNContext raw_ctx = nullptr;
  if (SUNContext_Create(nullptr, &raw_ctx) != 0) {
    TvlqrSolution sol;
    sol.status = LqrStatus::kOther;
    sol.message = "SUNContext_Create failed";
    return sol;
  }
  ctx_.reset(raw_ctx);
  y_.reset(N_VNew_Serial(pr_.size(), ctx_.get()));
  scratch_.reset(N_VNew_Serial(pr_.size(), ctx_.get()));
  mem_.reset(CVodeCreate(CV_ADAMS, ctx_.get()));
  if (!y_ || !scratch_ || !mem_) return failure(CV_MEM_FAIL, "CVODE setup", T);
  nls_.reset(SUNNonlinSol_FixedPoint(y_.get(), 0, ctx_.get()));
  if (!nls_) return failure(CV_MEM_FAIL, "CVODE setup", T);
  view(y_.get()) = y0;
  void* mem = mem_.get();
  int flag;
  if ((flag = CVodeInit(mem, rhsCallback, T, y_.get())) != CV_SUCCESS) return failure(flag, "CVodeInit", T);
  if ((flag = CVodeSetUserData(mem, &pr_)) != CV_SUCCESS) return failure(flag, "CVodeSetUserData", T);
  if ((flag = CVodeSetErrHandlerFn(mem, errorHandler, &pr_)) != CV_SUCCESS)
    return failure(flag, "CVodeSetErrHandlerFn", T);
  if ((flag = CVodeSStolerances(mem, o_.rtol, o_.atol)) != CV_SUCCESS) return failure(flag, "CVodeSStolerances", T);
  if ((flag = CVodeSetMaxNumSteps(mem, o_.max_steps)) != CV_SUCCESS) return failure(flag, "CVodeSetMaxNumSteps", T);
  if ((flag = CVodeSetNonlinearSolver(mem, nls_.get())) != CV_SUCCESS)
    return failure(flag, "CVodeSetNonlinearSolver", T);
  pr_.piece = pr_.lin.mode().state.numBreakpoints() - 2;
  sampler_.samples.push_back(sampler_.make(T, y0, pr_.piece));
  return std::nullopt;
}

std::optional<TvlqrSolution> ModeIntegrator::interval(Eigen::Index i, double t_lo, double t_hi) {
  void* mem = mem_.get();
  pr_.piece = i;
  int flag;
  long taken = 0;  // CV_ONE_STEP: CVODE's own mxstep never trips, so max_steps is counted here
  for (double stop : stopTimes(t_lo, t_hi, o_)) {
    if ((flag = CVodeSetStopTime(mem, stop)) != CV_SUCCESS) return failure(flag, "CVodeSetStopTime", t_hi);
    for (bool reached = false; !reached;) {
      double tret = t_hi;
      if (++taken > o_.max_steps) return failure(CV_TOO_MUCH_WORK, "CVode", sampler_.samples.back().t);
      flag = CVode(mem, stop, y_.get(), &tret, CV_ONE_STEP);
      if (flag < 0) return failure(flag, "CVode", tret);
      reached = flag == CV_TSTOP_RETURN;
      if (reached) tret = stop;  // exactly
      if ((flag = sampler_.cover(sampler_.make(tret, view(y_.get()), i), 0, mem, scratch_.get())) != 0)
        return failure(flag, "CVodeGetDky", tret);
    }
  }
  long steps = 0, rhs = 0;
  CVodeGetNumSteps(mem, &steps);
  CVodeGetNumRhsEvals(mem, &rhs);
  steps_ += steps;
  rhs_ += rhs;
  if (i == 0) return std::nullopt;
  // Restart past the breakpoint; re-orthonormalise P on drift.
  Eigen::Map<VectorXd> yv = view(y_.get());
  sampler_.slopesBefore(i - 1, yv);
  if (sampler_.samples.back().drift > o_.orthonormality_tolerance) {
    pr_.reorthonormalize(t_lo, yv);
    ++reorthonormalizations_;
  }
  if ((flag = CVodeReInit(mem, t_lo, y_.get())) != CV_SUCCESS) return failure(flag, "CVodeReInit", t_lo);
  return std::nullopt;
}

TvlqrSolution ModeIntegrator::result() const {
  TvlqrSolution sol;
  const std::vector<Sample>& all = sampler_.samples;
  const Eigen::Index M = static_cast<Eigen::Index>(all.size());
  sol.times.resize(M);
  sol.orthonormality_error.resize(M);
  sol.nullspace_error.resize(M);
  for (Eigen::Index k = 0; k < M; ++k) {
    const Sample& s = all[M - 1 - k];
    sol.times(k) = s.t;
    sol.orthonormality_error(k) = s.ortho;
    sol.nullspace_error(k) = s.null;
    sol.S.push_back(s.S);
    sol.Sdot.push_back(s.Sd);
    sol.K.push_back(s.K);
    sol.Kdot.push_back(s.Kd);
    sol.P.push_back(s.P);
    if (!s.breakpoint) continue;
    sol.breakpoint_samples.push_back(k);
    sol.Sdot_before.push_back(s.Sd_before);
    sol.Kdot_before.push_back(s.Kd_before);
  }
  sol.reorthonormalizations = reorthonormalizations_;
  sol.steps = steps_;
  sol.rhs_evaluations = rhs_;
  sol.max_sample_error = sampler_.max_error;
  sol.status = LqrStatus::kSuccess;
  return sol;
}

/// y(T): P(T) from the QR factor of F(T)ᵀ, S_y(T) = P S_T Pᵀ.
VectorXd terminalState(RiccatiOde& pr, double T, const MatrixXd& S_T) {
  MatrixXd F;
  pr.lin.manifold(T, F);
  MatrixXd PT;
  if (F.rows() == 0) {
    PT = MatrixXd::Identity(pr.N2, pr.N2);
  } else {
    const Eigen::HouseholderQR<MatrixXd> qr(F.transpose());
    const MatrixXd Qfull = qr.householderQ();
    PT = Qfull.rightCols(pr.p).transpose();
  }
  const MatrixXd SyT = symmetric(PT * symmetric(S_T) * PT.transpose());
  VectorXd y0(pr.size());
  y0.head(pr.p * pr.N2) = Eigen::Map<const VectorXd>(PT.data(), PT.size());
  y0.tail(pr.p * pr.p) = Eigen::Map<const VectorXd>(SyT.data(), SyT.size());
  return y0;
}

TvlqrSolution solveMode(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                        const TvlqrOptions& options, const MatrixXd* S_end) {
  checkOptions(options);
  RiccatiOde pr(model, plan, mode, options);
  const LqrWeights w = options.weights.q_diag.size() == 0 && options.weights.r_diag.size() == 0
                           ? LqrWeights::paperPlanar(model.nq(), model.nu())
                           : options.weights;
  w.check("solveConstrainedTvlqr", model.nx(), model.nu());
  pr.Q = w.q_diag.asDiagonal();
  pr.Qf = w.qf_diag.asDiagonal();
  pr.r_inv = w.r_diag.cwiseInverse();
  const VectorXd& breaks = pr.lin.mode().state.times();
  const Eigen::Index N = breaks.size() - 1;
  const double T = breaks(N);
  ModeIntegrator run(pr, options);
  try {
    const VectorXd y0 = terminalState(pr, T, S_end ? *S_end : pr.Qf);
    if (auto failed = run.start(T, y0)) return *failed;
    for (Eigen::Index i = N - 1; i >= 0; --i)
      if (auto failed = run.interval(i, breaks(i), breaks(i + 1))) return *failed;
  } catch (const std::exception& e) {  // from the linearisation outside CVODE's calls (e.g. a rank change)
    TvlqrSolution sol;
    sol.status = LqrStatus::kRhsFailure;
    sol.message = std::string("right-hand side: ") + e.what();
    return sol;
  }
  return run.result();
}

}  // namespace

}  // namespace dircon::lqr
