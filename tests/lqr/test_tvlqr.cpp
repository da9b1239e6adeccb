// Known answers for the equality-constrained TVLQR (lqr/tvlqr.h, paper
// §III-B): in maximal coordinates it equals the ordinary TVLQR of the same
// system in minimal coordinates mapped through the coordinate change
// (S_min = Gᵀ S G, G = ∂x/∂(θ, θ̇)); the HJB residual vanishes on null F;
// a time-invariant plan gives the algebraic Riccati solution at long
// horizons; P stays orthonormal and in null F; bad input and failed
// integrations are errors, never gains.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

#include "../dircon/test_systems.h"
#include "common/error.h"
#include "lqr/tvlqr.h"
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
  // NaN state error.
  const TvlqrSolution good = solveConstrainedTvlqr(model, plan, 0);
  ASSERT_TRUE(good.ok()) << good.message;
  VectorXd bad = VectorXd::Zero(6);
  bad(4) = std::nan("");
  EXPECT_THROW(good.costToGo(0.5, bad), ArgumentError);
  EXPECT_EQ(statusFromCvodeFlag(-4), LqrStatus::kConvergenceFailure);
  EXPECT_EQ(statusFromCvodeFlag(-8), LqrStatus::kRhsFailure);
}
