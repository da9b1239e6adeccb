// FirstOrderHold (src/trajectory): interpolation and argument validation.
#include <gtest/gtest.h>

#include <limits>

#include "common/error.h"
#include "expect_argument_error.h"
#include "trajectory/first_order_hold.h"

using dircon::ArgumentError;
using dircon::trajectory::FirstOrderHold;

namespace {
/// Expects ArgumentError whose message names `argument`.
template <class F>
void expectArgumentError(F&& f, const std::string& argument) {
  dircon::trajectory_testing::expectArgumentError(f, "'" + argument + "'");
}
}  // namespace

TEST(FirstOrderHold, InterpolatesLinearlyBetweenKnots) {
  Eigen::VectorXd t(3);
  t << 0.0, 1.0, 3.0;
  Eigen::MatrixXd u(2, 3);
  u << 0.0, 2.0, -2.0,  //
      1.0, 1.0, 5.0;
  const FirstOrderHold hold(t, u);
  EXPECT_EQ(hold.nu(), 2);
  EXPECT_EQ(hold.numKnots(), 3);
  EXPECT_NEAR(hold.value(0.0)(0), 0.0, 1e-15);
  EXPECT_NEAR(hold.value(0.25)(0), 0.5, 1e-15);
  EXPECT_NEAR(hold.value(1.0)(0), 2.0, 1e-15);
  EXPECT_NEAR(hold.value(2.0)(0), 0.0, 1e-15);
  EXPECT_NEAR(hold.value(2.0)(1), 3.0, 1e-15);
  EXPECT_NEAR(hold.value(3.0)(0), -2.0, 1e-15);
  EXPECT_NEAR(hold.value(3.0)(1), 5.0, 1e-15);
  const FirstOrderHold c = FirstOrderHold::constant(Eigen::Vector2d(0.5, -1.0), 1.0, 2.0);
  EXPECT_NEAR(c.value(1.7)(1), -1.0, 1e-15);
}

TEST(FirstOrderHold, RejectsBadArguments) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Eigen::VectorXd t(3);
  t << 0.0, 1.0, 2.0;
  const Eigen::MatrixXd u = Eigen::MatrixXd::Zero(1, 3);
  expectArgumentError([&] { FirstOrderHold(Eigen::VectorXd::Zero(1), Eigen::MatrixXd::Zero(1, 1)); }, "times");
  Eigen::VectorXd t_bad = t;
  t_bad(2) = 1.0;
  expectArgumentError([&] { FirstOrderHold(t_bad, u); }, "times");
  t_bad(2) = nan;
  expectArgumentError([&] { FirstOrderHold(t_bad, u); }, "times");
  expectArgumentError([&] { FirstOrderHold(t, Eigen::MatrixXd::Zero(1, 2)); }, "values");
  Eigen::MatrixXd u_bad = u;
  u_bad(0, 1) = std::numeric_limits<double>::infinity();
  expectArgumentError([&] { FirstOrderHold(t, u_bad); }, "values");
  const FirstOrderHold hold(t, u);
  expectArgumentError([&] { hold.value(2.5); }, "t");
  expectArgumentError([&] { hold.value(nan); }, "t");
}
