// Known answers for the equality-constrained TVLQR (lqr/tvlqr.h, paper
// §III-B): in maximal coordinates it equals the ordinary TVLQR of the same
// system in minimal coordinates mapped through the coordinate change
// (S_min = Gᵀ S G, G = ∂x/∂(θ, θ̇)); the HJB residual vanishes on null F;
// a time-invariant plan gives the algebraic Riccati solution at long
// horizons; P stays orthonormal and in null F; bad input and failed
// integrations are errors, never gains.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "../transcription/test_systems.h"
#include "common/error.h"
#include "lqr/tvlqr.h"
#include "trajectory/cubic_hermite.h"
#include "trajectory/first_order_hold.h"
#include "lqr_test_plans.h"
#include "multibody/derivatives.h"
#include "multibody/linearization.h"

using namespace dircon;
using namespace dircon::lqr;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Pinned body (maximal coordinates x, z, θ) and its map from (θ, θ̇).
MatrixXd pinnedBodyTangent(double th, double thd) {
  const double l = dircon::testing::kPendulumArm, s = std::sin(th), c = std::cos(th);
  MatrixXd G(6, 2);
  G.col(0) << -l * c, l * s, 1, l * s * thd, l * c * thd, 0;
  G.col(1) << 0, 0, 0, -l * c, l * s, 1;
  return G;
}

double relativeGap(const MatrixXd& a, const MatrixXd& b) { return (a - b).norm() / b.norm(); }

}  // namespace

TEST(ConstrainedTvlqr, PinnedBodyEqualsMinimalCoordinateTvlqr) {
  // Nominal: the minimal pendulum from θ = 0.3 under u = 0.5 sin 2t (RK4,
  // 100 substeps per interval), N = 200 intervals over T = 2 s; the maximal
  // plan is its image under the coordinate change.
  const multibody::Model minimal = dircon::testing::pendulumMinimal(), maximal = dircon::testing::pendulumMaximal();
  const double T = 2.0;
  const int N = 200;
  const VectorXd t = VectorXd::LinSpaced(N + 1, 0.0, T);
  auto u = [](double tt) { return VectorXd::Constant(1, 0.5 * std::sin(2 * tt)); };
  const auto none = multibody::makeConstraintSet(minimal, {});
  multibody::Data<double> data(minimal);
  auto f = [&](const VectorXd& y, double tt) {
    // First-order hold of u between the breakpoints.
    const int k = std::min(N - 1, static_cast<int>(tt / (T / N)));
    const double s = (tt - t(k)) / (t(k + 1) - t(k));
    const VectorXd uu = (1 - s) * u(t(k)) + s * u(t(k + 1));
    const VectorXd a = multibody::forwardDynamics(minimal, data, none, y.head(1), y.tail(1), uu, VectorXd());
    return (VectorXd(2) << y(1), a(0)).finished();
  };
  MatrixXd Ymin(2, N + 1), Yd(2, N + 1), Xmax(6, N + 1), Xd(6, N + 1), U(1, N + 1);
  VectorXd y(2);
  y << 0.3, 0.0;
  for (int i = 0; i <= N; ++i) {
    Ymin.col(i) = y;
    U.col(i) = u(t(i));
    const VectorXd a = multibody::forwardDynamics(minimal, data, none, y.head(1), y.tail(1), U.col(i), VectorXd());
    Yd.col(i) << y(1), a(0);
    Xmax.col(i) = dircon::testing::pendulumMaximalState(y(0), y(1));
    Xd.col(i) = pinnedBodyTangent(y(0), y(1)) * Yd.col(i);
    if (i == N) break;
    const int S = 100;
    const double h = (t(i + 1) - t(i)) / S;
    for (int j = 0; j < S; ++j) {
      const double tt = t(i) + j * h;
      const VectorXd k1 = f(y, tt), k2 = f(y + 0.5 * h * k1, tt + 0.5 * h), k3 = f(y + 0.5 * h * k2, tt + 0.5 * h),
                     k4 = f(y + h * k3, tt + h);
      y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    }
  }
  const trajectory::FirstOrderHold input(t, U);
  const trajectory::Trajectory plan(maximal.name, 3, 1,
                                    {trajectory::Mode{"pinned", {}, trajectory::CubicHermiteSpline(t, Xmax, Xd), input,
                                                      trajectory::FirstOrderHold(t, MatrixXd::Zero(2, N + 1)), t}});
  const trajectory::CubicHermiteSpline ymin(t, Ymin, Yd);

  TvlqrOptions opt;
  opt.weights = LqrWeights::paperPlanar(3, 1);
  const TvlqrSolution sol = solveConstrainedTvlqr(maximal, plan, 0, opt);
  ASSERT_TRUE(sol.ok()) << sol.message;
  std::cout << "CVODE steps " << sol.steps << ", rhs " << sol.rhs_evaluations << ", re-orthonormalisations "
            << sol.reorthonormalizations << ", max |PP^T - I| " << sol.orthonormality_error.maxCoeff()
            << ", max |PF^T| " << sol.nullspace_error.maxCoeff() << "\n";
  EXPECT_LT(sol.orthonormality_error.maxCoeff(), 1e-8);
  EXPECT_LT(sol.nullspace_error.maxCoeff(), 1e-8);

  // Ordinary TVLQR in (θ, θ̇) with Q_min = GᵀQG, Q_f,min = G(T)ᵀQ_fG(T).
  const MatrixXd Q = opt.weights.q_diag.asDiagonal(), R = opt.weights.r_diag.asDiagonal();
  multibody::DerivativeWorkspace ws(minimal);
  auto ABQ = [&](double tt, MatrixXd& A, MatrixXd& B, MatrixXd& Qm) {
    const VectorXd yy = ymin.value(tt);
    multibody::ConstrainedDynamicsDerivatives D;
    multibody::constrainedForwardDynamicsDerivatives(minimal, ws, none, yy.head(1), yy.tail(1), input.value(tt), D);
    A.resize(2, 2);
    A << 0, 1, D.dvdot_dq(0, 0), D.dvdot_dv(0, 0);
    B.resize(2, 1);
    B << 0, D.dvdot_du(0, 0);
    const MatrixXd G = pinnedBodyTangent(yy(0), yy(1));
    Qm = G.transpose() * Q * G;
  };
  const VectorXd yT = ymin.value(T);
  const MatrixXd GT = pinnedBodyTangent(yT(0), yT(1));
  const std::vector<double> at{0.0, 0.5, 1.0, 1.5};
  const auto Smin = lqr_testing::ordinaryTvlqr(ABQ, R, GT.transpose() * opt.weights.qf_diag.asDiagonal() * GT, T,
                                               8000, at);
  for (size_t j = 0; j < at.size(); ++j) {
    const VectorXd yy = ymin.value(at[j]);
    const MatrixXd G = pinnedBodyTangent(yy(0), yy(1));
    const MatrixXd Smapped = G.transpose() * sol.costToGoMatrix(at[j]) * G;
    std::cout << "t = " << at[j] << ": S_min(0,0) = " << Smin[j](0, 0) << ", relative gap " << relativeGap(Smapped, Smin[j])
              << "\n";
    EXPECT_LT(relativeGap(Smapped, Smin[j]), 1e-7) << "t = " << at[j];
    // Gains: K G = K_min = R⁻¹ B_minᵀ S_min (B lies in null F, B = G B_min).
    MatrixXd A_min, B_min, Q_min;
    ABQ(at[j], A_min, B_min, Q_min);
    const MatrixXd Kmin = R.inverse() * B_min.transpose() * Smin[j];
    EXPECT_LT(relativeGap(sol.gain(at[j]) * G, Kmin), 1e-5) << "t = " << at[j];
  }
  // The cost-to-go of a state error on the manifold.
  const VectorXd dy = (VectorXd(2) << 0.01, -0.02).finished();
  const VectorXd yy0 = ymin.value(0.0);
  const VectorXd dx = pinnedBodyTangent(yy0(0), yy0(1)) * dy;
  EXPECT_NEAR(sol.costToGo(0.0, dx), dy.dot(Smin[0] * dy), 1e-6 * dy.dot(Smin[0] * dy));
}

TEST(ConstrainedTvlqr, FourBarAndPendulumMaximalEqualMinimalCoordinateTvlqr) {
  struct Case {
    std::string robot;
    int c;  // the minimal coordinate
    double amplitude;
  };
  for (const Case& cs : {Case{"four_bar", 0, 0.2}, Case{"pendulum_maximal", 0, 0.0}}) {
    SCOPED_TRACE(cs.robot);
    const multibody::Model model = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + cs.robot + "/model.yaml");
    const int n = model.nq(), m = model.nu();
    const lqr_testing::Elimination el{model, cs.c};
    const VectorXd x0 = el.map(model.q_home(cs.c), 0.0, model.q_home);
    const double T = 1.0;
    const double amp = cs.amplitude;
    const trajectory::Trajectory plan = lqr_testing::idaPlan(model, x0, T, 200, [&](double tt) {
      return VectorXd::Constant(m, amp * std::sin(3 * tt));
    });
    TvlqrOptions opt;
    opt.weights = LqrWeights::paperPlanar(n, m);
    // Q_f small: the four-bar's light crank (B_min ≈ 20) with Q_f = Q makes the
    // Riccati equation start with a transient of ~1e-7 s that the fixed-step
    // RK4 oracle cannot follow (CVODE can).
    opt.weights.qf_diag.setConstant(0.01);
    const TvlqrSolution sol = solveConstrainedTvlqr(model, plan, 0, opt);
    ASSERT_TRUE(sol.ok()) << sol.message;
    std::cout << cs.robot << ": max |PP^T - I| " << sol.orthonormality_error.maxCoeff() << ", max |PF^T| "
              << sol.nullspace_error.maxCoeff() << ", re-orthonormalisations " << sol.reorthonormalizations << "\n";
    EXPECT_LT(sol.orthonormality_error.maxCoeff(), 1e-7);
    EXPECT_LT(sol.nullspace_error.maxCoeff(), 1e-7);
    const trajectory::Mode& M = plan.mode(0);
    const MatrixXd Q = opt.weights.q_diag.asDiagonal();
    const MatrixXd R = opt.weights.r_diag.asDiagonal();
    auto ABQ = [&](double tt, MatrixXd& A, MatrixXd& B, MatrixXd& Qm) {
      const VectorXd x = M.state.value(tt);
      const VectorXd yy = (VectorXd(2) << x(cs.c), x(n + cs.c)).finished();
      el.linearize(yy, M.input.value(tt), x.head(n), A, B);
      const MatrixXd G = el.tangent(yy(0), yy(1), x.head(n));
      Qm = G.transpose() * Q * G;
    };
    const VectorXd xT = M.state.value(T);
    const MatrixXd GT = el.tangent(xT(cs.c), xT(n + cs.c), xT.head(n));
    const std::vector<double> at{0.0, 0.5};
    const auto Smin = lqr_testing::ordinaryTvlqr(ABQ, R, GT.transpose() * opt.weights.qf_diag.asDiagonal() * GT, T,
                                                 4000, at);
    for (size_t j = 0; j < at.size(); ++j) {
      const VectorXd x = M.state.value(at[j]);
      const MatrixXd G = el.tangent(x(cs.c), x(n + cs.c), x.head(n));
      const double gap = relativeGap(G.transpose() * sol.costToGoMatrix(at[j]) * G, Smin[j]);
      std::cout << cs.robot << " t = " << at[j] << ": relative gap " << gap << "\n";
      EXPECT_LT(gap, 1e-7) << "t = " << at[j];
    }
  }
}

TEST(ConstrainedTvlqr, HjbResidualVanishesOnTheNullSpaceOfF) {
  const multibody::Model model = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/four_bar/model.yaml");
  const lqr_testing::Elimination el{model, 0};
  const trajectory::Trajectory plan = lqr_testing::idaPlan(model, el.map(1.0, 0.5, model.q_home), 1.0, 50,
                                                           [](double t) { return VectorXd::Constant(1, std::cos(2 * t)); });
  TvlqrOptions opt;
  opt.samples_per_interval = 8;
  opt.weights = LqrWeights::paperPlanar(3, 1);
  opt.weights.qf_diag.setConstant(0.01);
  const TvlqrSolution sol = solveConstrainedTvlqr(model, plan, 0, opt);
  ASSERT_TRUE(sol.ok()) << sol.message;
  ModeLinearization lin(model, plan, 0);
  const MatrixXd Q = LqrWeights::paperPlanar(3, 1).q_diag.asDiagonal();
  const MatrixXd Rinv = MatrixXd::Identity(1, 1) / 0.01;
  double worst = 0.0, worst_full = 0.0;
  for (double t : {0.1013, 0.3507, 0.6251, 0.9049}) {
    PlanPoint pt;
    lin.evaluate(t, pt);
    const double h = 1e-5;
    const MatrixXd S = sol.costToGoMatrix(t);
    const MatrixXd Sdot = (sol.costToGoMatrix(t + h) - sol.costToGoMatrix(t - h)) / (2 * h);
    const MatrixXd Hjb = Sdot + pt.A.transpose() * S + S * pt.A - S * pt.B * Rinv * pt.B.transpose() * S + Q;
    // W: an orthonormal basis of null F(t), independent of the integrated P.
    const Eigen::JacobiSVD<MatrixXd> svd(pt.F, Eigen::ComputeFullV);
    const MatrixXd W = svd.matrixV().rightCols(6 - pt.F.rows());
    worst = std::max(worst, (W.transpose() * Hjb * W).norm() / (W.transpose() * Q * W).norm());
    worst_full = std::max(worst_full, Hjb.norm() / Q.norm());
  }
  std::cout << "HJB residual on null F (relative) " << worst << ", in the full space " << worst_full << "\n";
  EXPECT_LT(worst, 1e-5);
  EXPECT_GT(worst_full, 1e-2);  // off the manifold the residual is not zero: the projection is what holds
}

TEST(ConstrainedTvlqr, TimeInvariantPlanApproachesTheAlgebraicRiccatiSolution) {
  // The pinned body held upright at rest (an unstable equilibrium, u = 0) over 8 s.
  const multibody::Model model = dircon::testing::pendulumMaximal();
  const VectorXd xe = dircon::testing::pendulumMaximalState(kPi, 0.0);
  const VectorXd t = VectorXd::LinSpaced(9, 0.0, 8.0);
  const MatrixXd X = xe.replicate(1, 9), Xd = MatrixXd::Zero(6, 9);
  const trajectory::Trajectory plan(model.name, 3, 1,
                                    {trajectory::Mode{"upright", {}, trajectory::CubicHermiteSpline(t, X, Xd),
                                                      trajectory::FirstOrderHold(t, MatrixXd::Zero(1, 9)),
                                                      trajectory::FirstOrderHold(t, MatrixXd::Zero(2, 9)), t}});
  TvlqrOptions opt;
  opt.weights = LqrWeights::paperPlanar(3, 1);
  const TvlqrSolution sol = solveConstrainedTvlqr(model, plan, 0, opt);
  ASSERT_TRUE(sol.ok()) << sol.message;
  // CARE of the reduced system, from the stable invariant subspace of the Hamiltonian.
  ModeLinearization lin(model, plan, 0);
  PlanPoint pt;
  lin.evaluate(0.0, pt);
  const Eigen::JacobiSVD<MatrixXd> svd(pt.F, Eigen::ComputeFullV);
  const MatrixXd W = svd.matrixV().rightCols(2);  // 6 x 2, null F
  const MatrixXd Ar = W.transpose() * pt.A * W, Br = W.transpose() * pt.B;
  const MatrixXd Qr = W.transpose() * MatrixXd(opt.weights.q_diag.asDiagonal()) * W;
  const MatrixXd Rinv = MatrixXd::Identity(1, 1) / 0.01;
  MatrixXd H(4, 4);
  H << Ar, -Br * Rinv * Br.transpose(), -Qr, -Ar.transpose();
  const Eigen::EigenSolver<MatrixXd> es(H);
  Eigen::MatrixXcd V(4, 2);
  int k = 0;
  for (int i = 0; i < 4; ++i)
    if (es.eigenvalues()(i).real() < 0) V.col(k++) = es.eigenvectors().col(i);
  ASSERT_EQ(k, 2);
  const MatrixXd Xr = (V.bottomRows(2) * V.topRows(2).inverse()).real();
  const MatrixXd S_care = W * Xr * W.transpose();
  const double gap = relativeGap(sol.costToGoMatrix(0.0), S_care);
  std::cout << "S(0) vs CARE: relative gap " << gap << "\n";
  EXPECT_LT(gap, 1e-7);
  // Not yet converged near T: the test discriminates.
  EXPECT_GT(relativeGap(sol.costToGoMatrix(7.9), S_care), 1e-3);
  // The gain is R⁻¹BᵀS and stabilises the reduced system.
  const MatrixXd K = sol.gain(0.0);
  const Eigen::EigenSolver<MatrixXd> cl(Ar - Br * K * W);
  for (int i = 0; i < 2; ++i) EXPECT_LT(cl.eigenvalues()(i).real(), 0.0);
}

TEST(ConstrainedTvlqr, BadInputAndFailedIntegrationsAreErrors) {
  const multibody::Model model = dircon::testing::pendulumMaximal();
  const VectorXd xe = dircon::testing::pendulumMaximalState(0.0, 0.0);
  const VectorXd t = VectorXd::LinSpaced(3, 0.0, 1.0);
  const trajectory::Trajectory plan(model.name, 3, 1,
                                    {trajectory::Mode{"hang", {}, trajectory::CubicHermiteSpline(t, xe.replicate(1, 3), MatrixXd::Zero(6, 3)),
                                                      trajectory::FirstOrderHold(t, MatrixXd::Zero(1, 3)),
                                                      trajectory::FirstOrderHold(t, MatrixXd::Zero(2, 3)), t}});
  // Another robot's plan.
  const multibody::Model other = dircon::testing::pendulumMinimal();
  try {
    solveConstrainedTvlqr(other, plan, 0);
    ADD_FAILURE() << "no ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("does not belong"), std::string::npos) << e.what();
  }
  // NaN or wrong-sized weights.
  TvlqrOptions opt;
  opt.weights = LqrWeights::paperPlanar(3, 1);
  opt.weights.q_diag(2) = std::nan("");
  EXPECT_THROW(solveConstrainedTvlqr(model, plan, 0, opt), ArgumentError);
  opt.weights = LqrWeights::paperPlanar(2, 1);
  EXPECT_THROW(solveConstrainedTvlqr(model, plan, 0, opt), ArgumentError);
  opt.weights = LqrWeights::paperPlanar(3, 1);
  opt.weights.r_diag(0) = 0.0;
  EXPECT_THROW(solveConstrainedTvlqr(model, plan, 0, opt), ArgumentError);
  // A failed integration: a status, and no gain.
  TvlqrOptions tight;
  tight.max_steps = 1;
  tight.rtol = tight.atol = 1e-14;
  const TvlqrSolution sol = solveConstrainedTvlqr(model, plan, 0, tight);
  EXPECT_FALSE(sol.ok());
  EXPECT_EQ(sol.status, LqrStatus::kTooMuchWork) << toString(sol.status) << ": " << sol.message;
  EXPECT_TRUE(sol.S.empty());
  EXPECT_THROW(sol.gain(0.5), LqrFailure);
  EXPECT_THROW(sol.costToGo(0.5, VectorXd::Zero(6)), LqrFailure);
  // Bad sampling options, and a sample budget too small: a status, no gain.
  TvlqrOptions sampling;
  sampling.sample_tolerance = 0.0;
  EXPECT_THROW(solveConstrainedTvlqr(model, plan, 0, sampling), ArgumentError);
  sampling = TvlqrOptions();
  sampling.output_times = {0.5, std::nan("")};
  EXPECT_THROW(solveConstrainedTvlqr(model, plan, 0, sampling), ArgumentError);
  sampling = TvlqrOptions();
  sampling.max_samples = 3;
  const TvlqrSolution over = solveConstrainedTvlqr(model, plan, 0, sampling);
  EXPECT_EQ(over.status, LqrStatus::kTooMuchWork) << toString(over.status) << ": " << over.message;
  EXPECT_NE(over.message.find("max_samples"), std::string::npos) << over.message;
  EXPECT_THROW(over.gain(0.5), LqrFailure);
  // NaN state error.
  const TvlqrSolution good = solveConstrainedTvlqr(model, plan, 0);
  ASSERT_TRUE(good.ok()) << good.message;
  VectorXd bad = VectorXd::Zero(6);
  bad(4) = std::nan("");
  EXPECT_THROW(good.costToGo(0.5, bad), ArgumentError);
  EXPECT_EQ(statusFromCvodeFlag(-4), LqrStatus::kConvergenceFailure);
  EXPECT_EQ(statusFromCvodeFlag(-8), LqrStatus::kRhsFailure);
}

namespace {

/// Worst relative gaps of S(t) and K(t) of `sol` against the samples of `ref`
/// at `probes` (each a sample time of ref), and the smallest eigenvalue of
/// S(t) on null F(t) relative to its largest (an orthonormal basis W from
/// the SVD of F(t), independent of the integrated P).
struct BetweenSamples {
  double S_gap = 0.0, K_gap = 0.0, min_eig = 1.0;
  double S_gap_at = 0.0, K_gap_at = 0.0;
};

BetweenSamples compareBetweenSamples(const TvlqrSolution& sol, const TvlqrSolution& ref, ModeLinearization& lin,
                                     const std::vector<double>& probes) {
  BetweenSamples out;
  for (double t : probes) {
    const double* begin = ref.times.data();
    const double* at = std::lower_bound(begin, begin + ref.times.size(), t);
    EXPECT_TRUE(at != begin + ref.times.size() && *at == t) << "the reference has no sample at t = " << t;
    if (at == begin + ref.times.size() || *at != t) continue;
    const Eigen::Index k = at - begin;
    const MatrixXd S = sol.costToGoMatrix(t), K = sol.gain(t);
    const double gS = relativeGap(S, ref.S[k]), gK = relativeGap(K, ref.K[k]);
    if (gS > out.S_gap) out.S_gap = gS, out.S_gap_at = t;
    if (gK > out.K_gap) out.K_gap = gK, out.K_gap_at = t;
    MatrixXd F;
    lin.manifold(t, F);
    const Eigen::JacobiSVD<MatrixXd> svd(F, Eigen::ComputeFullV);
    const MatrixXd W = svd.matrixV().rightCols(F.cols() - F.rows());
    const Eigen::SelfAdjointEigenSolver<MatrixXd> eig(W.transpose() * S * W);
    out.min_eig = std::min(out.min_eig, eig.eigenvalues()(0) / eig.eigenvalues().maxCoeff());
  }
  return out;
}

}  // namespace

TEST(ConstrainedTvlqr, FourBarWithQfEqualToQIsAccurateAndPositiveBetweenSamples) {
  // Q_f = Q: the four-bar's S leaves Q_f in ~1e-7 s (the light crank,
  // B_min ≈ 20), so the last spline interval holds a fast transient. A
  // coarse plan (20 intervals over 1 s). The reference is a second CVODE run
  // whose steps end exactly at the probe times (output_times).
  const multibody::Model model = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/four_bar/model.yaml");
  const lqr_testing::Elimination el{model, 0};
  const double T = 1.0;
  const trajectory::Trajectory plan = lqr_testing::idaPlan(model, el.map(model.q_home(0), 0.0, model.q_home), T, 20,
                                                           [](double t) { return VectorXd::Constant(1, 0.2 * std::sin(3 * t)); });
  TvlqrOptions opt;
  opt.weights = LqrWeights::paperPlanar(model.nq(), model.nu());
  opt.weights.qf_diag = opt.weights.q_diag;
  // CVODE at 1e-12 (not the default 1e-10): the two runs then differ by less
  // than the interpolation tolerance, so the gaps measure the interpolant.
  opt.rtol = opt.atol = 1e-12;
  const TvlqrSolution sol = solveConstrainedTvlqr(model, plan, 0, opt);
  ASSERT_TRUE(sol.ok()) << sol.message;
  // Probes: the midpoint of every sample interval (where the cubic's error
  // peaks), the quarter points of every spline interval, and 1e-3 .. 1e-9 s
  // before the end (inside the transient).
  std::vector<double> probes;
  for (Eigen::Index k = 0; k + 1 < sol.times.size(); ++k) probes.push_back(0.5 * (sol.times(k) + sol.times(k + 1)));
  for (int i = 0; i < 20; ++i)
    for (double f : {0.25, 0.75}) probes.push_back((i + f) * T / 20);
  for (int e = 3; e <= 9; ++e) probes.push_back(T - std::pow(10.0, -e));
  std::sort(probes.begin(), probes.end());
  probes.erase(std::unique(probes.begin(), probes.end()), probes.end());
  TvlqrOptions ref_opt = opt;
  ref_opt.output_times = probes;
  const TvlqrSolution ref = solveConstrainedTvlqr(model, plan, 0, ref_opt);
  ASSERT_TRUE(ref.ok()) << ref.message;
  ModeLinearization lin(model, plan, 0);
  const BetweenSamples b = compareBetweenSamples(sol, ref, lin, probes);
  std::cout << sol.times.size() << " samples (" << sol.steps << " CVODE steps), max midpoint error "
            << sol.max_sample_error << "; at " << probes.size() << " probes: S gap " << b.S_gap << " (t = "
            << b.S_gap_at << "), K gap " << b.K_gap << " (t = " << b.K_gap_at
            << "), min eig of S on null F / max " << b.min_eig << "\n";
  // Measured 4.9e-9 and 1.1e-8 (sample_tolerance 1e-8; src/lqr/README.md).
  EXPECT_LT(b.S_gap, 1e-7);
  EXPECT_LT(b.K_gap, 1e-7);
  EXPECT_GT(b.min_eig, 0.0);
  EXPECT_LE(sol.max_sample_error, opt.sample_tolerance);

  // The test discriminates: the interpolation before (cubic Hermite of S
  // through 2 samples per spline interval with their Ṡ, K linear) fails it.
  std::vector<double> coarse_t;
  for (int i = 0; i <= 40; ++i) coarse_t.push_back(i * T / 40);
  const int nx = model.nx(), nu = model.nu();
  MatrixXd vs(nx * nx, 41), vsd(nx * nx, 41), vk(nu * nx, 41);
  for (int i = 0; i <= 40; ++i) {
    const double* begin = sol.times.data();
    const Eigen::Index k = std::lower_bound(begin, begin + sol.times.size(), coarse_t[i] - 1e-15) - begin;
    ASSERT_NEAR(sol.times(k), coarse_t[i], 1e-14);
    vs.col(i) = Eigen::Map<const VectorXd>(sol.S[k].data(), nx * nx);
    vsd.col(i) = Eigen::Map<const VectorXd>(sol.Sdot[k].data(), nx * nx);
    vk.col(i) = Eigen::Map<const VectorXd>(sol.K[k].data(), nu * nx);
  }
  const VectorXd ct = Eigen::Map<const VectorXd>(coarse_t.data(), 41);
  const trajectory::CubicHermiteSpline old_S(ct, vs, vsd);
  const trajectory::FirstOrderHold old_K(ct, vk);
  double old_S_gap = 0.0, old_K_gap = 0.0;
  for (double t : probes) {
    const Eigen::Index k = std::lower_bound(ref.times.data(), ref.times.data() + ref.times.size(), t) - ref.times.data();
    const VectorXd s = old_S.value(t), kk = old_K.value(t);
    old_S_gap = std::max(old_S_gap, relativeGap(Eigen::Map<const MatrixXd>(s.data(), nx, nx), ref.S[k]));
    old_K_gap = std::max(old_K_gap, relativeGap(Eigen::Map<const MatrixXd>(kk.data(), nu, nx), ref.K[k]));
  }
  std::cout << "the interpolation before: S gap " << old_S_gap << ", K gap " << old_K_gap << "\n";
  EXPECT_GT(old_S_gap, 1e-2);
  EXPECT_GT(old_K_gap, 1e-2);
}
