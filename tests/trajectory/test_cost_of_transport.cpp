// The mechanical cost of transport (trajectory/cost_of_transport.h) on
// hand-made plans of robots/box_with_leg (1 actuated joint, the hip) whose
// integral is known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "trajectory/cost_of_transport.h"

namespace dircon::trajectory {
namespace {

multibody::Model boxWithLeg() { return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml"); }

/// One flight mode over [0, T] on `knots` knots: base_x = s t, hip angle
/// hip(t) with rate hip_rate(t) (both polynomials of degree <= 3, which the
/// cubic Hermite state reproduces exactly), constant hip torque c.
template <class Hip, class HipRate>
Trajectory plan(const multibody::Model& m, double T, double s, double c, Hip hip, HipRate hip_rate, int knots = 5) {
  const int nq = m.nq(), ix = m.jointIndex("base_x"), ih = m.jointIndex("hip");
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(knots, 0.0, T);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(2 * nq, knots), xdot = x;
  for (int k = 0; k < knots; ++k) {
    x(ix, k) = s * t(k);
    x(ih, k) = hip(t(k));
    x(nq + ix, k) = xdot(ix, k) = s;
    x(nq + ih, k) = xdot(ih, k) = hip_rate(t(k));
    xdot(nq + ih, k) = (hip_rate(t(k) + 1e-6) - hip_rate(t(k) - 1e-6)) / 2e-6;  // exact for a linear rate
  }
  Mode mode{"flight", {}, CubicHermiteSpline(t, x, xdot), FirstOrderHold(t, Eigen::MatrixXd::Constant(1, knots, c)),
            FirstOrderHold(t, Eigen::MatrixXd(0, knots)), t};
  return Trajectory(m.name, nq, m.nu(), {mode});
}

TEST(CostOfTransport, ConstantPowerIsPowerTimesDurationOverWeightTimesDistance) {
  const multibody::Model m = boxWithLeg();
  const double T = 0.8, s = 0.5, c = -3.0, w = 2.0;  // hip power |c w| = 6 W throughout
  const Trajectory p = plan(m, T, s, c, [&](double t) { return w * t; }, [&](double) { return w; });
  EXPECT_NEAR(absoluteActuatorWork(p, m), 6.0 * T, 1e-12);
  EXPECT_NEAR(distanceTravelled(p, m.jointIndex("base_x")), s * T, 1e-14);
  const double M = m.totalMass(), g = 9.81;
  EXPECT_NEAR(costOfTransport(p, m, m.jointIndex("base_x")), 6.0 * T / (M * g * s * T), 1e-12);
}

TEST(CostOfTransport, NegativeWorkCountsAsPositive) {
  // hip rate -w .. +w linearly: ∫ |c (−w + 2 w t / T)| dt = |c| w T / 2, with
  // a kink at T / 2 (a knot here, so Simpson is exact on each piece).
  const multibody::Model m = boxWithLeg();
  const double T = 1.0, c = 4.0, w = 3.0;
  const auto rate = [&](double t) { return -w + 2.0 * w * t / T; };
  const Trajectory p = plan(m, T, 1.0, c, [&](double t) { return -w * t + w * t * t / T; }, rate);
  EXPECT_NEAR(absoluteActuatorWork(p, m), c * w * T / 2.0, 1e-10);
  // Rate -w + 3 w t (T = 1): the kink at t = 1/3 lies inside an interval
  // (knots 0, 1/4, ...), so the rule is only O(h²) there; exact 5/6 |c| w.
  const Trajectory q = plan(m, T, 1.0, c, [&](double t) { return -w * t + 1.5 * w * t * t; },
                            [&](double t) { return -w + 3.0 * w * t; });
  EXPECT_NEAR(absoluteActuatorWork(q, m), 5.0 / 6.0 * c * w, 1e-3);
}

TEST(CostOfTransport, RefusesNoDistanceAndBadArguments) {
  const multibody::Model m = boxWithLeg();
  const Trajectory p = plan(m, 1.0, 0.0, 1.0, [](double t) { return t; }, [](double) { return 1.0; });
  EXPECT_THROW(costOfTransport(p, m, m.jointIndex("base_x")), ArgumentError);
  EXPECT_THROW(distanceTravelled(p, m.nq()), ArgumentError);
  EXPECT_THROW(absoluteActuatorWork(p, m, 3), ArgumentError);
}

}  // namespace
}  // namespace dircon::trajectory
