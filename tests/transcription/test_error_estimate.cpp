// The a-posteriori segment error estimate (transcription/error_estimate.h) on plans
// with known answers: an exact solution that is not a polynomial (the
// box_with_leg tumbling in free flight at a constant rate, u = 0: estimate 0
// to RK4's accuracy), the local error of Hermite–Simpson steps of a pendulum
// (O(h^5) as the mesh is refined), a torque pulse inside one segment (that
// segment ranked worst), and the option checks.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.h"
#include "transcription/error_estimate.h"
#include "multibody/constraints.h"
#include "multibody/dynamics.h"
#include "multibody/kinematics.h"

namespace dircon::transcription {
namespace {

namespace tj = trajectory;
namespace mb = multibody;

mb::Model robot(const std::string& name) {
  return mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
}

/// ẋ = (v, v̇) of the model's free dynamics (no contacts) at x under u.
Eigen::VectorXd freeDynamics(const mb::Model& m, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  mb::Data<double> data(m);
  const int n = m.nq();
  Eigen::VectorXd xdot(2 * n);
  xdot << x.tail(n), mb::constrainedForwardDynamics<double>(m, data, mb::ConstraintSet{}, x.head(n), x.tail(n), u).vdot;
  return xdot;
}

/// A one-mode flight plan through the knot states X (2n x K) with slopes
/// from the dynamics, under the first-order hold through (input_times, U).
tj::Trajectory flightPlan(const mb::Model& m, const Eigen::VectorXd& t, const Eigen::MatrixXd& X,
                          const Eigen::VectorXd& input_times, const Eigen::MatrixXd& U) {
  const tj::FirstOrderHold u(input_times, U);
  Eigen::MatrixXd Xdot(X.rows(), X.cols());
  for (Eigen::Index k = 0; k < X.cols(); ++k) Xdot.col(k) = freeDynamics(m, X.col(k), u.value(t(k)));
  tj::Mode mode{"flight", {}, tj::CubicHermiteSpline(t, X, Xdot), u,
                tj::FirstOrderHold(t, Eigen::MatrixXd(0, t.size())), t};
  return tj::Trajectory(m.name, m.nq(), m.nu(), {mode});
}

tj::Trajectory flightPlan(const mb::Model& m, const Eigen::VectorXd& t, const Eigen::MatrixXd& X,
                          const Eigen::MatrixXd& U) {
  return flightPlan(m, t, X, t, U);
}

/// box_with_leg tumbling at ω about its centre of mass in free flight, the
/// hip at 0 and u = 0: the leg's centripetal force points along it (the
/// hip, the leg's COM and the total COM lie on the box's z axis) and gravity
/// is uniform, so this is an exact solution. With c the COM offset in the
/// base frame, p_base = p_com − R_y(θ) c, θ = ω t, p_com a parabola.
Eigen::VectorXd tumblingState(const mb::Model& m, const Eigen::Vector3d& c, double omega, double t) {
  const double th = omega * t, s = std::sin(th), co = std::cos(th);
  const Eigen::Vector2d Rc(co * c.x() + s * c.z(), -s * c.x() + co * c.z());        // (x, z) of R_y(θ) c
  const Eigen::Vector2d dRc(omega * (-s * c.x() + co * c.z()), omega * (-co * c.x() - s * c.z()));
  const Eigen::Vector2d p_com(0.4 * t, 2.0 + 1.5 * t - 0.5 * 9.81 * t * t), v_com(0.4, 1.5 - 9.81 * t);
  Eigen::VectorXd x = Eigen::VectorXd::Zero(2 * m.nq());
  x(m.jointIndex("base_x")) = p_com.x() - Rc.x();
  x(m.jointIndex("base_z")) = p_com.y() - Rc.y();
  x(m.jointIndex("base_pitch")) = th;
  x(m.nq() + m.jointIndex("base_x")) = v_com.x() - dRc.x();
  x(m.nq() + m.jointIndex("base_z")) = v_com.y() - dRc.y();
  x(m.nq() + m.jointIndex("base_pitch")) = omega;
  return x;
}

TEST(ErrorEstimate, ExactTumblingFlightHasNoError) {
  const mb::Model m = robot("box_with_leg");
  mb::Data<double> data(m);
  mb::forwardKinematics(m, data, Eigen::VectorXd::Zero(m.nq()).eval());
  const Eigen::Vector3d c = mb::centerOfMass(m, data);  // base at the origin, unrotated
  constexpr double kOmega = 3.0;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(6, 0.0, 1.0);
  Eigen::MatrixXd X(2 * m.nq(), t.size());
  for (Eigen::Index k = 0; k < t.size(); ++k) X.col(k) = tumblingState(m, c, kOmega, t(k));
  const tj::Trajectory plan = flightPlan(m, t, X, Eigen::MatrixXd::Zero(m.nu(), t.size()));
  // Precondition: the knots satisfy the dynamics (finite-difference the exact velocity).
  for (Eigen::Index k = 0; k < t.size(); ++k) {
    const double e = 1e-5;
    const Eigen::VectorXd fd = (tumblingState(m, c, kOmega, t(k) + e) - tumblingState(m, c, kOmega, t(k) - e)) / (2 * e);
    ASSERT_LT((freeDynamics(m, X.col(k), Eigen::VectorXd::Zero(m.nu())) - fd).cwiseAbs().maxCoeff(), 1e-8) << k;
  }
  const tj::PlanSegmentErrors est = estimateSegmentErrors(m, plan);
  ASSERT_EQ(est.size(), 1u);
  EXPECT_EQ(est[0].mode, "flight");
  ASSERT_EQ(est[0].segments.size(), 5u);
  const tj::SegmentError most = maxSegmentError(est);
  EXPECT_LT(most.position, 1e-10);
  EXPECT_LT(most.velocity, 1e-10);
  // One RK4 step per 0.2 s segment sees the same exact plan with RK4's own
  // O(h^5) error: larger, but still small (the check that the estimate
  // above is small because it integrates accurately, not because it
  // compares the wrong states).
  const tj::SegmentError coarse = maxSegmentError(estimateSegmentErrors(m, plan, {1, 1.0}));
  EXPECT_GT(coarse.position, 100 * most.position);
  EXPECT_LT(coarse.position, 1e-4);
}

/// Knot states of K − 1 Hermite–Simpson steps (eqs. 8–9 without
/// constraints: the DIRCON defect of a free system) of the pendulum over
/// [0, T] under the first-order hold through U, from x0; each implicit step
/// solved by fixed-point iteration to round-off.
Eigen::MatrixXd hermiteSimpsonKnots(const mb::Model& m, const Eigen::VectorXd& t, const Eigen::MatrixXd& U,
                                    const Eigen::VectorXd& x0) {
  Eigen::MatrixXd X(x0.size(), t.size());
  X.col(0) = x0;
  for (Eigen::Index k = 0; k + 1 < t.size(); ++k) {
    const double h = t(k + 1) - t(k);
    const Eigen::VectorXd fk = freeDynamics(m, X.col(k), U.col(k)), uc = 0.5 * (U.col(k) + U.col(k + 1));
    Eigen::VectorXd x1 = X.col(k) + h * fk;
    for (int it = 0; it < 200; ++it) {
      const Eigen::VectorXd f1 = freeDynamics(m, x1, U.col(k + 1));
      const Eigen::VectorXd xc = 0.5 * (X.col(k) + x1) + h / 8.0 * (fk - f1);
      const Eigen::VectorXd next = X.col(k) + h / 6.0 * (fk + 4.0 * freeDynamics(m, xc, uc) + f1);
      const double change = (next - x1).cwiseAbs().maxCoeff();
      x1 = next;
      if (change < 1e-15) break;
    }
    X.col(k + 1) = x1;
  }
  return X;
}

tj::Trajectory pendulumPlan(const mb::Model& m, int segments) {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(segments + 1, 0.0, 1.0);
  Eigen::MatrixXd U(1, t.size());
  for (Eigen::Index k = 0; k < t.size(); ++k) U(0, k) = 1.0 + 2.0 * t(k);
  return flightPlan(m, t, hermiteSimpsonKnots(m, t, U, Eigen::Vector2d(1.0, 0.0)), U);
}

TEST(ErrorEstimate, HermiteSimpsonLocalErrorScalesLikeHToTheFifth) {
  // Hermite–Simpson is 4th order: its one-step error is O(h^5), so halving
  // h divides the largest segment error by ~32 (measured 2^4.97 and 2^4.99
  // from 8 to 16 to 32 segments, 2^4.63 from 4 to 8, before the asymptote).
  const mb::Model m = robot("pendulum");
  std::vector<double> pos, vel;
  for (int segments : {8, 16, 32, 64}) {
    const tj::SegmentError e = maxSegmentError(estimateSegmentErrors(m, pendulumPlan(m, segments)));
    pos.push_back(e.position), vel.push_back(e.velocity);
  }
  for (size_t i = 0; i + 1 < pos.size(); ++i) {
    EXPECT_NEAR(std::log2(pos[i] / pos[i + 1]), 5.0, 0.4) << i << ": " << pos[i] << " -> " << pos[i + 1];
    EXPECT_NEAR(std::log2(vel[i] / vel[i + 1]), 5.0, 0.4) << i << ": " << vel[i] << " -> " << vel[i + 1];
  }
  EXPECT_GT(pos.back(), 1e-13);  // above round-off: the fit measures the plan, not noise
}

TEST(ErrorEstimate, RanksASegmentWithATorquePulseWorst) {
  // The plan's knots are Hermite–Simpson steps without the pulse; the input
  // has an extra breakpoint in the middle of segment 5 with a 2 N·m spike
  // there, which only that segment's dynamics sees.
  const mb::Model m = robot("pendulum");
  const tj::Trajectory clean = pendulumPlan(m, 8);
  const tj::Mode& M = clean.mode(0);
  constexpr int kBad = 5;
  const double t_mid = 0.5 * (M.knot_times(kBad) + M.knot_times(kBad + 1));
  Eigen::VectorXd ti(M.knot_times.size() + 1);
  Eigen::MatrixXd U(1, ti.size());
  for (Eigen::Index i = 0, k = 0; i < ti.size(); ++i) {
    ti(i) = i == kBad + 1 ? t_mid : M.knot_times(k++);
    U(0, i) = M.input.value(ti(i))(0) + (i == kBad + 1 ? 2.0 : 0.0);
  }
  const tj::Trajectory plan = flightPlan(m, M.knot_times, M.state.values(), ti, U);
  const tj::ModeSegmentErrors est = estimateSegmentErrors(m, plan)[0];
  const tj::ModeSegmentErrors base = estimateSegmentErrors(m, clean)[0];
  ASSERT_EQ(est.segments.size(), 8u);
  for (size_t k = 0; k < est.segments.size(); ++k) {
    if (static_cast<int>(k) == kBad) continue;
    EXPECT_NEAR(est.segments[k].position, base.segments[k].position, 1e-15) << k;
    EXPECT_LT(est.segments[k].position, 1e-2 * est.segments[kBad].position) << k;
    EXPECT_LT(est.segments[k].velocity, 1e-2 * est.segments[kBad].velocity) << k;
  }
  // Size: v̇ gains u/H over the triangle (area 2 · h / 2 = 0.125), so the
  // velocity error is ≈ 0.125 / H (to the step's nonlinearity).
  mb::Data<double> data(m);
  mb::forwardKinematics(m, data, Eigen::VectorXd::Zero(1).eval());
  const double H = mb::massMatrix(m, data)(0, 0);
  EXPECT_NEAR(est.segments[kBad].velocity, 0.125 / H, 0.05 * 0.125 / H);
  // Even with one RK4 step per piece: the steps stop at the input's
  // breakpoint (one step over the whole segment would weigh the spike by
  // 4/6 of h, 0.167 / H).
  const tj::SegmentError one_step = estimateSegmentErrors(m, plan, {1, 1.0})[0].segments[kBad];
  EXPECT_NEAR(one_step.velocity, 0.125 / H, 0.05 * 0.125 / H);
}

TEST(ErrorEstimate, ABlowUpIsAnUnboundedErrorNotAnException) {
  // A torque of 1e308 N·m at the last knot overflows the RK4 stages of the
  // last segment: +∞ in both parts there, the others untouched.
  const mb::Model m = robot("pendulum");
  const tj::Trajectory clean = pendulumPlan(m, 4);
  const tj::Mode& M = clean.mode(0);
  Eigen::MatrixXd U = M.input.values();
  U(0, U.cols() - 1) = 1e308;
  const tj::Trajectory plan = flightPlan(m, M.knot_times, M.state.values(), M.knot_times, U);
  tj::ModeSegmentErrors est;
  ASSERT_NO_THROW(est = estimateSegmentErrors(m, plan)[0]);
  ASSERT_EQ(est.segments.size(), 4u);
  EXPECT_TRUE(std::isinf(est.segments[3].position) && est.segments[3].position > 0);
  EXPECT_TRUE(std::isinf(est.segments[3].velocity) && est.segments[3].velocity > 0);
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(std::isfinite(est.segments[k].velocity)) << k;
  EXPECT_EQ(worstSegment(est), 3);
}

TEST(ErrorEstimate, WorstSegmentAndMaxima) {
  const tj::ModeSegmentErrors e{"m", {{1e-3, 2e-3}, {5e-3, 1e-4}, {1e-4, 5e-3}, {2e-3, 1e-3}}};
  EXPECT_EQ(worstSegment(e), 1);  // max(position, velocity) 5e-3, the first of the tie with segment 2
  const tj::SegmentError most = maxSegmentError(e);
  EXPECT_EQ(most.position, 5e-3);
  EXPECT_EQ(most.velocity, 5e-3);
  EXPECT_EQ(worstSegment(tj::ModeSegmentErrors{"empty", {}}), -1);
  const tj::SegmentError plan_most = maxSegmentError(tj::PlanSegmentErrors{e, {"n", {{7e-3, 0.0}}}});
  EXPECT_EQ(plan_most.position, 7e-3);
  EXPECT_EQ(plan_most.velocity, 5e-3);
}

TEST(ErrorEstimate, RefusesBadOptionsAndAnotherRobotsPlan) {
  const mb::Model m = robot("pendulum");
  const tj::Trajectory plan = pendulumPlan(m, 4);
  EXPECT_THROW(estimateSegmentErrors(m, plan, {0, 0.01}), ArgumentError);
  EXPECT_THROW(estimateSegmentErrors(m, plan, {4, 0.0}), ArgumentError);
  EXPECT_THROW(estimateSegmentErrors(m, plan, {4, NAN}), ArgumentError);
  EXPECT_THROW(estimateSegmentErrors(robot("acrobot"), plan), ArgumentError);
}

}  // namespace
}  // namespace dircon::transcription
