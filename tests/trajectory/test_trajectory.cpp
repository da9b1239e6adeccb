// CubicHermiteSpline and Trajectory (src/trajectory): exactness on cubics,
// derivatives against central differences, C¹ continuity, mode lookup and
// argument validation.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/error.h"
#include "multibody/model.h"
#include "expect_argument_error.h"
#include "trajectory/trajectory.h"

using dircon::ArgumentError;
using namespace dircon::trajectory;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using dircon::trajectory_testing::expectArgumentError;

namespace {

/// p(t) = (1 − 2t + 0.5t² + 0.3t³, −t³) and its derivatives.
VectorXd cubic(double t) { return (VectorXd(2) << 1 - 2 * t + 0.5 * t * t + 0.3 * t * t * t, -t * t * t).finished(); }
VectorXd cubicDot(double t) { return (VectorXd(2) << -2 + t + 0.9 * t * t, -3 * t * t).finished(); }
VectorXd cubicDdot(double t) { return (VectorXd(2) << 1 + 1.8 * t, -6 * t).finished(); }

CubicHermiteSpline sampled(const VectorXd& t, VectorXd (*f)(double), VectorXd (*fd)(double)) {
  MatrixXd X(2, t.size()), Xd(2, t.size());
  for (Eigen::Index i = 0; i < t.size(); ++i) {
    X.col(i) = f(t(i));
    Xd.col(i) = fd(t(i));
  }
  return CubicHermiteSpline(t, X, Xd);
}

VectorXd sinVec(double t) { return (VectorXd(2) << std::sin(3 * t), std::cos(t)).finished(); }
VectorXd sinVecDot(double t) { return (VectorXd(2) << 3 * std::cos(3 * t), -std::sin(t)).finished(); }


Mode constantMode(const std::string& name, double t0, double t1, int nq, int nu, int d) {
  VectorXd t(2);
  t << t0, t1;
  return Mode{name, {}, CubicHermiteSpline(t, MatrixXd::Zero(2 * nq, 2), MatrixXd::Zero(2 * nq, 2)),
              FirstOrderHold(t, MatrixXd::Zero(nu, 2)), FirstOrderHold(t, MatrixXd::Zero(d, 2)), t};
}

}  // namespace

TEST(CubicHermiteSpline, ReproducesACubicExactly) {
  VectorXd t(4);
  t << -0.5, 0.1, 0.4, 1.5;
  const CubicHermiteSpline s = sampled(t, cubic, cubicDot);
  for (double tau : {-0.5, -0.2, 0.1, 0.25, 0.4, 0.9, 1.5}) {
    EXPECT_LT((s.value(tau) - cubic(tau)).norm(), 1e-13) << tau;
    EXPECT_LT((s.derivative(tau) - cubicDot(tau)).norm(), 1e-12) << tau;
    EXPECT_LT((s.secondDerivative(tau) - cubicDdot(tau)).norm(), 1e-11) << tau;
  }
}

TEST(CubicHermiteSpline, DerivativesMatchCentralDifferencesAndAreContinuous) {
  const VectorXd t = VectorXd::LinSpaced(6, 0.0, 1.0);
  const CubicHermiteSpline s = sampled(t, sinVec, sinVecDot);
  const double e = 1e-6;
  for (double tau : {0.05, 0.33, 0.5, 0.71, 0.95}) {
    const VectorXd fd = (s.value(tau + e) - s.value(tau - e)) / (2 * e);
    EXPECT_LT((s.derivative(tau) - fd).norm(), 1e-8) << tau;
    const VectorXd fdd = (s.derivative(tau + e) - s.derivative(tau - e)) / (2 * e);
    EXPECT_LT((s.secondDerivative(tau) - fdd).norm(), 1e-6) << tau;
  }
  // C¹ at an interior breakpoint; the interpolation error is O(h⁴).
  const double tb = t(2);
  EXPECT_LT((s.value(tb - 1e-12) - s.value(tb + 1e-12)).norm(), 1e-10);
  EXPECT_LT((s.derivative(tb - 1e-10) - s.derivative(tb + 1e-10)).norm(), 1e-7);
  EXPECT_LT((s.value(0.3) - sinVec(0.3)).norm(), 81 * std::pow(0.2, 4) / 384 * 2);
  EXPECT_GT((s.value(0.3) - sinVec(0.3)).norm(), 1e-8);  // it is an interpolant, not the function
}

TEST(CubicHermiteSpline, RejectsBadArguments) {
  VectorXd t(3);
  t << 0.0, 1.0, 2.0;
  const MatrixXd X = MatrixXd::Zero(2, 3);
  expectArgumentError([&] { CubicHermiteSpline(t, X, MatrixXd::Zero(1, 3)); }, "'slopes'");
  expectArgumentError([&] { CubicHermiteSpline(t, X, MatrixXd::Zero(2, 2)); }, "'slopes'");
  MatrixXd bad = X;
  bad(1, 2) = std::numeric_limits<double>::quiet_NaN();
  expectArgumentError([&] { CubicHermiteSpline(t, bad, X); }, "'values'");
  VectorXd t_bad = t;
  t_bad(1) = 0.0;
  expectArgumentError([&] { CubicHermiteSpline(t_bad, X, X); }, "'times'");
  const CubicHermiteSpline s(t, X, X);
  expectArgumentError([&] { s.value(2.5); }, "'t'");
  expectArgumentError([&] { s.derivative(std::numeric_limits<double>::quiet_NaN()); }, "'t'");
}

TEST(Trajectory, ModeLookupAndConsecutiveModes) {
  const Trajectory plan("r", 1, 1, {constantMode("a", 0.0, 1.0, 1, 1, 0), constantMode("b", 1.0, 1.5, 1, 1, 2)});
  EXPECT_EQ(plan.numModes(), 2);
  EXPECT_EQ(plan.modeAt(0.0), 0);
  EXPECT_EQ(plan.modeAt(0.99), 0);
  EXPECT_EQ(plan.modeAt(1.0), 1);  // the post-impact mode at the boundary
  EXPECT_EQ(plan.modeAt(1.5), 1);
  EXPECT_DOUBLE_EQ(plan.endTime(), 1.5);
  expectArgumentError([&] { plan.modeAt(1.6); }, "'t'");
  expectArgumentError([&] { plan.mode(2); }, "'j'");
  expectArgumentError([&] { Trajectory("r", 1, 1, {}); }, "'modes'");
  expectArgumentError([&] { Trajectory("r", 1, 1, {constantMode("a", 0.0, 1.0, 1, 1, 0), constantMode("b", 1.1, 2.0, 1, 1, 0)}); },
                      "consecutive");
  expectArgumentError([&] { Trajectory("r", 2, 1, {constantMode("a", 0.0, 1.0, 1, 1, 0)}); }, "'state'");
  expectArgumentError([&] { Trajectory("r", 1, 2, {constantMode("a", 0.0, 1.0, 1, 1, 0)}); }, "'input'");
  Mode m = constantMode("a", 0.0, 1.0, 1, 1, 0);
  m.knot_times = (VectorXd(2) << 0.0, 0.5).finished();
  expectArgumentError([&] { Trajectory("r", 1, 1, {m}); }, "'knot_times'");
  m.knot_times = (VectorXd(2) << 1.0, 0.0).finished();  // both breakpoints, out of order (issue 23)
  expectArgumentError([&] { Trajectory("r", 1, 1, {m}); }, "'knot_times' is not strictly increasing");
}
