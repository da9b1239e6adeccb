// Known-answer tests for the transcription (issue: "ẋ = −x must give
// x₀e^(−T) to collocation accuracy; the minimum-time double integrator must
// come out bang-bang").
#include <gtest/gtest.h>

#include <cmath>

#include "transcription/costs.h"
#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "test_systems.h"

using namespace dircon::nlp;
using namespace dircon::transcription;

namespace {

/// Forward prediction of the damped slider v̇ = -v over T = 1 with N segments.
/// Returns the final-velocity error against v₀e^(−T).
double decayError(int N, Method method) {
  const auto model = dircon::testing::slider(1.0, false);
  ModeSpec mode;
  mode.num_knots = N + 1;
  mode.h = 1.0 / N;
  TranscriptionOptions opt;
  opt.method = method;
  Transcription tr(model, {mode}, opt);
  Eigen::VectorXd x0(2);
  x0 << 0.0, 1.0;
  tr.fixState(0, 0, x0);
  IpoptOptions io;
  io.tol = 1e-12;
  io.constr_viol_tol = 1e-13;
  const SolveResult r = solveWithIpopt(tr.problem(), io);
  EXPECT_TRUE(isSuccess(r.status)) << r.message;
  const ModeTrajectory T = tr.extract(0, r.z);
  return std::abs(T.x(1, N) - std::exp(-1.0));
}

}  // namespace

TEST(KnownAnswers, ExponentialDecayToCollocationAccuracy) {
  const double e10 = decayError(10, Method::kDircon);
  const double e20 = decayError(20, Method::kDircon);
  // Hermite–Simpson is fourth order at the knots on a linear ODE:
  // its one-step error is h⁵/2880 · |x⁽⁵⁾|, so |e| ~ T h⁴ / 2880 · e^(−T).
  EXPECT_LT(e10, 2e-7);
  EXPECT_GT(e10, 1e-12);  // a collocation error exists: the test is not vacuous
  EXPECT_GT(std::log2(e10 / e20), 3.5);
  // Backward Euler: first order.
  const double b10 = decayError(10, Method::kBackwardEuler);
  const double b20 = decayError(20, Method::kBackwardEuler);
  EXPECT_NEAR(std::log2(b10 / b20), 1.0, 0.15);
}

TEST(KnownAnswers, MinimumTimeDoubleIntegratorIsBangBang) {
  // q̈ = u, |u| <= 1, from (0, 0) to (1, 0) in minimum time: T* = 2, u = +1 then −1.
  const auto model = dircon::testing::slider(0.0, true);
  ModeSpec mode;
  mode.num_knots = 21;
  mode.h = 0.08;
  mode.free_time_step = true;
  mode.h_min = 0.01;
  mode.h_max = 0.5;
  Transcription tr(model, {mode}, {});
  Eigen::VectorXd x0(2), xf(2);
  x0 << 0.0, 0.0;
  xf << 1.0, 0.0;
  tr.fixState(0, 0, x0);
  tr.fixState(0, mode.num_knots - 1, xf);
  const int K = mode.num_knots;
  Eigen::MatrixXd A(1, 1);
  A << K - 1.0;  // total time = (K − 1) h
  tr.problem().addCost(std::make_shared<LinearTerm>(A, "duration"), {tr.layout(0).h}, "duration");
  IpoptOptions io;
  io.tol = 1e-9;
  const SolveResult r = solveWithIpopt(tr.problem(), io);
  ASSERT_TRUE(isSuccess(r.status)) << r.message;
  const ModeTrajectory T = tr.extract(0, r.z);
  // The first-order-hold input cannot switch inside a segment, so the
  // switch is smeared over one segment and the time exceeds T* = 2 by O(h²)
  // (measured: 3.3e-3 at h = 0.1, about h²/3).
  EXPECT_GT(T.h * (K - 1), 2.0 - 1e-6);
  EXPECT_LT(T.h * (K - 1), 2.0 + 0.5 * T.h * T.h);
  int switches = 0;
  for (int k = 0; k < K; ++k) {
    const double u = T.u(0, k);
    const double t = T.t(k);
    if (std::abs(t - 1.0) > 0.15) {
      EXPECT_NEAR(std::abs(u), 1.0, 1e-3) << "knot " << k << " t=" << t;
    }
    if (t < 0.85) {
      EXPECT_GT(u, 0.0);
    }
    if (t > 1.15) {
      EXPECT_LT(u, 0.0);
    }
    if (k > 0 && (u > 0) != (T.u(0, k - 1) > 0)) ++switches;
  }
  EXPECT_EQ(switches, 1);
}

TEST(KnownAnswers, RunningCostQuadrature) {
  // Effort ∫ u² dt of a fixed input u_k = t_k² on [0, 1] (N = 4): Simpson
  // under the first-order hold is the exact integral of the piecewise-linear
  // input, Σ h/3 (u_k² + u_k u_{k+1} + u_{k+1}²); backward Euler's trapezoid
  // is h Σ' u_k² with half weight on the end knots. Neither weighs both ends fully.
  const auto model = dircon::testing::slider(0.0, true);
  const int N = 4;
  const double h = 1.0 / N;
  ModeSpec mode;
  mode.num_knots = N + 1;
  mode.h = h;
  double simpson = 0.0, trapezoid = 0.0;
  for (int k = 0; k < N; ++k) {
    const double a = std::pow(k * h, 2), b = std::pow((k + 1) * h, 2);
    simpson += h / 3.0 * (a * a + a * b + b * b);
    trapezoid += h / 2.0 * (a * a + b * b);
  }
  for (Method method : {Method::kDircon, Method::kBackwardEuler}) {
    TranscriptionOptions opt;
    opt.method = method;
    Transcription tr(model, {mode}, opt);
    tr.addEffortCost(Eigen::VectorXd::Constant(1, 2.0), 0.5);  // R = 2, weight ½: ∫u² dt
    for (int k = 0; k <= N; ++k) tr.setInputGuess(0, k, Eigen::VectorXd::Constant(1, std::pow(k * h, 2)));
    const double expected = method == Method::kDircon ? simpson : trapezoid;
    EXPECT_NEAR(tr.problem().cost(tr.problem().initialGuess()), expected, 1e-14) << toString(method);
  }
}
