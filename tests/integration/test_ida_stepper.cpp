// IdaStepper on its own: a root function's zero found at the known time,
// restarts after an input jump, a sliding-contact mode against its closed
// form, and failures reported as statuses.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "integration/ida_stepper.h"
#include "multibody/dynamics.h"
#include "test_systems.h"

using namespace dircon;
using namespace dircon::integration;

namespace {

IdaStepper::Input constantInput(const Eigen::VectorXd& u) {
  return [u](double) { return u; };
}

}  // namespace

// Pendulum released at rest from q0: θ̈ = -ω² sin θ, ω² = m g l / (m l² + I),
// first crosses zero at the quarter period K(k)/ω, k = sin(q0/2), with
// K(k) = π / (2 AGM(1, √(1 - k²))). Root g = q, decreasing only.
TEST(IdaStepper, RootOfPendulumAngleAtQuarterPeriod) {
  const multibody::Model m = test::robot("pendulum");
  IdaStepperOptions opt;
  opt.rtol = 1e-11;
  IdaStepper stepper(m, opt);
  Eigen::VectorXd x0(2);
  const double q0 = 0.5;
  x0 << q0, 0.0;
  ASSERT_EQ(stepper.start(0.0, x0, StepperMode{}, constantInput(Eigen::VectorXd::Zero(1)), 1,
                          [](double, const Eigen::VectorXd& x, Eigen::Ref<Eigen::VectorXd> g) { g(0) = x(0); },
                          {-1}),
            IntegratorStatus::kSuccess)
      << stepper.message();
  const double k = std::sin(q0 / 2);
  double a = 1.0, b = std::sqrt(1.0 - k * k);
  for (int i = 0; i < 10; ++i) {
    const double an = 0.5 * (a + b);
    b = std::sqrt(a * b);
    a = an;
  }
  const double w = std::sqrt(9.81 / 1.001), t_quarter = M_PI / (2 * a) / w;
  StepOutcome out;
  do {
    out = stepper.step(2.0);
    ASSERT_TRUE(out.ok()) << stepper.message();
  } while (out.roots.empty() && !out.reached_stop);
  ASSERT_EQ(out.roots, std::vector<int>{0});
  EXPECT_NEAR(out.t, t_quarter, 1e-9);
  EXPECT_NEAR(stepper.state()(0), 0.0, 1e-12);
  EXPECT_LT(stepper.state()(1), 0.0);  // crossing downwards
  // Continue past the root after a restart: the next (upward) crossing is
  // not reported (direction -1), the run reaches the stop time.
  ASSERT_EQ(stepper.restart(), IntegratorStatus::kSuccess) << stepper.message();
  do {
    out = stepper.step(3.0 * t_quarter);
    ASSERT_TRUE(out.ok()) << stepper.message();
    EXPECT_TRUE(out.roots.empty()) << "t = " << out.t;
  } while (!out.reached_stop);
  EXPECT_DOUBLE_EQ(out.t, 3.0 * t_quarter);
  EXPECT_NEAR(stepper.state()(0), 0.0, 1e-8);  // the third quarter ends at zero again
  EXPECT_EQ(stepper.counters().restarts, 1);
  EXPECT_GT(stepper.counters().steps, 10);
}

// A sliding contact: the pinned floating pendulum's pivot contact sliding
// along x with tangential force t λ_n. modeDynamics satisfies the dynamics
// with the Coulomb force and holds the normal row only.
TEST(IdaStepper, SlidingModeDynamicsHoldOnlyTheNormalRow) {
  const multibody::Model m = test::pendulumPinnedFloating();
  multibody::Data<double> data(m);
  StepperMode mode;
  mode.set = multibody::makeConstraintSet(m, {"pivot_contact"}, /*loops=*/false);
  mode.sliding = {{0, Eigen::Vector3d(-0.3, 0.0, 0.0)}};
  Eigen::VectorXd q(3), v(3), u(1);
  q << 0.0, 0.0, 0.7;
  v << 0.4, 0.0, -0.5;
  u << 0.2;
  const ModeAccel acc = modeDynamics(m, data, mode, q, v, u);
  ASSERT_EQ(acc.lambda.size(), 2);
  EXPECT_NEAR(acc.lambda(0), -0.3 * acc.lambda(1), 1e-12);  // λ_t = t λ_n
  // H v̇ + C = B u + Jᵀ λ and the normal row's acceleration vanishes.
  multibody::forwardKinematics(m, data, q, v);
  const Eigen::VectorXd C = multibody::biasForces(m, data, q, v);
  multibody::massMatrix(m, data);
  Eigen::MatrixXd J;
  Eigen::VectorXd Jdotv;
  multibody::constraintKinematics<double>(m, data, mode.set, nullptr, &J, &Jdotv);
  EXPECT_LT((data.H * acc.vdot + C - m.B * u - J.transpose() * acc.lambda).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(J.row(1).dot(acc.vdot) + Jdotv(1), 0.0, 1e-12);
  EXPECT_GT(std::abs(J.row(0).dot(acc.vdot) + Jdotv(0)), 1e-3);  // x is free
  // And the stepper integrates it keeping z on the terrain while x moves.
  IdaStepperOptions opt;
  opt.rtol = 1e-10;
  IdaStepper stepper(m, opt);
  Eigen::VectorXd x0(6);
  x0 << q, v;
  ASSERT_EQ(stepper.start(0.0, x0, mode, constantInput(u)), IntegratorStatus::kSuccess) << stepper.message();
  StepOutcome out;
  do {
    out = stepper.step(0.05);
    ASSERT_TRUE(out.ok()) << stepper.message();
  } while (!out.reached_stop);
  EXPECT_EQ(stepper.rank(), 1);
  EXPECT_NEAR(stepper.state()(1), 0.0, 1e-10);
  EXPECT_GT(std::abs(stepper.state()(0)), 1e-3);
}

TEST(IdaStepper, FailuresAreStatusesAndBadInputThrows) {
  const multibody::Model m = test::robot("pendulum");
  IdaStepperOptions opt;
  opt.max_steps = 2;
  IdaStepper stepper(m, opt);
  EXPECT_EQ(stepper.step(1.0).status, IntegratorStatus::kIllegalInput);  // before start
  Eigen::VectorXd x0(2);
  x0 << 0.5, 0.0;
  const auto u = constantInput(Eigen::VectorXd::Zero(1));
  EXPECT_THROW(stepper.start(0.0, Eigen::VectorXd::Zero(3), StepperMode{}, u), ArgumentError);
  EXPECT_THROW(stepper.start(0.0, Eigen::VectorXd::Constant(2, NAN), StepperMode{}, u), ArgumentError);
  EXPECT_THROW(stepper.start(0.0, x0, StepperMode{}, IdaStepper::Input{}), ArgumentError);
  IdaStepperOptions bad;
  bad.rtol = -1;
  EXPECT_THROW(IdaStepper(m, bad), ArgumentError);
  ASSERT_EQ(stepper.start(0.0, x0, StepperMode{}, u), IntegratorStatus::kSuccess);
  StepOutcome out;
  for (int i = 0; i < 5 && (out = stepper.step(1.0)).ok(); ++i) {
  }
  EXPECT_EQ(out.status, IntegratorStatus::kTooMuchWork);
  EXPECT_NE(stepper.message().find("max_steps"), std::string::npos) << stepper.message();
  // A root function that throws is a root-function failure.
  IdaStepper s2(m, IdaStepperOptions{});
  ASSERT_EQ(s2.start(0.0, x0, StepperMode{}, u, 1,
                     [](double t, const Eigen::VectorXd&, Eigen::Ref<Eigen::VectorXd> g) {
                       if (t > 0.01) throw std::runtime_error("boom");
                       g(0) = 1.0;
                     }),
            IntegratorStatus::kSuccess);
  do {
    out = s2.step(1.0);
  } while (out.ok() && !out.reached_stop);
  EXPECT_EQ(out.status, IntegratorStatus::kRootFunctionFailure);
  EXPECT_NE(s2.message().find("boom"), std::string::npos) << s2.message();
}
