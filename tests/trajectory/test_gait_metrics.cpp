// Gait metrics (trajectory/gait_metrics.h) on a hand-built two-step-event
// plan of robots/planar_biped whose answers are known by construction:
//   double        [0, 0.2]   both feet; the left ankle turns at w = 0.5 rad/s
//                            (its spring and damper do known work)
//   left_stance   [0.2, 1.2] the right foot swings: base_z rises 0.1 m by
//                            t = 0.5 (knot, zero slopes) and falls back;
//                            pre-impact velocity a pure base translation
//                            (0.5, −0.3) m/s
//   double_again  [1.2, 1.4] the right foot lands (impulse), v⁺ = (0.5, 0)
// and on robots/biped3d for the step width.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "expect_argument_error.h"
#include "multibody/data.h"
#include "multibody/kinematics.h"
#include "multibody/model.h"
#include "trajectory/gait_metrics.h"

using namespace dircon;
using namespace dircon::trajectory;
using dircon::trajectory_testing::expectArgumentError;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

multibody::Model robot(const std::string& name) {
  return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
}

/// A mode through knot states xs at times ts with slopes xds, zero input
/// (or `u` held), zero forces.
Mode mode(const multibody::Model& model, const std::string& name, std::vector<std::string> contacts,
          const std::vector<double>& ts, const std::vector<VectorXd>& xs, const std::vector<VectorXd>& xds,
          const VectorXd& u = VectorXd()) {
  const int K = static_cast<int>(ts.size());
  VectorXd t(K);
  MatrixXd X(xs[0].size(), K), XD(xs[0].size(), K), U(model.nu(), K);
  for (int k = 0; k < K; ++k) {
    t(k) = ts[k];
    X.col(k) = xs[k];
    XD.col(k) = xds[k];
    U.col(k) = u.size() ? u : VectorXd::Zero(model.nu());
  }
  const int d = model.pointDim() * static_cast<int>(contacts.size());
  return Mode{name, std::move(contacts), CubicHermiteSpline(t, X, XD), FirstOrderHold(t, U),
              FirstOrderHold(t, MatrixXd::Zero(d, K)), t};
}

struct PlanarWalk {
  multibody::Model model = robot("planar_biped");
  int n = model.nq();
  int bx = model.jointIndex("base_x"), bz = model.jointIndex("base_z");
  int ankle = model.jointIndex("left_ankle"), knee = model.jointIndex("left_knee");
  double w = 0.5, u_knee = 20.0, w_knee = 0.3;
  VectorXd home = VectorXd::Zero(2 * n);

  /// The left foot behind the right (left hip +0.3 rad): the trailing foot of `double`.
  PlanarWalk() {
    home.head(n) = model.q_home;
    home(model.jointIndex("left_hip")) += 0.3;
  }

  VectorXd state(double dz, double vx, double vz) const {
    VectorXd x = home;
    x(bz) += dz;
    x(n + bx) = vx;
    x(n + bz) = vz;
    return x;
  }

  Trajectory plan() const {
    const VectorXd zero = VectorXd::Zero(2 * n);
    // double: both ankles from q_home at w rad/s (q linear, v constant:
    // Hermite slopes w and 0), the left knee at w_knee under u_knee.
    VectorXd a0 = home, a1 = home, slope = zero;
    const int right_ankle = model.jointIndex("right_ankle");  // turns as the left one
    a1(ankle) += w * 0.2;
    a1(right_ankle) += w * 0.2;
    a1(knee) += w_knee * 0.2;
    a0(n + ankle) = a1(n + ankle) = a0(n + right_ankle) = a1(n + right_ankle) = w;
    a0(n + knee) = a1(n + knee) = w_knee;
    slope(ankle) = slope(right_ankle) = w;
    slope(knee) = w_knee;
    VectorXd u = VectorXd::Zero(model.nu());
    u(2) = u_knee;  // actuated: back, left_hip, left_knee, right_hip, right_knee
    Mode dbl = mode(model, "double", {"left_toe", "left_heel", "right_toe", "right_heel"}, {0.0, 0.2}, {a0, a1},
                    {slope, slope}, u);
    // left_stance: from a1's pose with the right foot tilted (toe and heel
    // at different heights), base_z up 0.1 m at the knot t = 0.5 with slopes
    // 2 m/s at t = 0.2 and 0 at t = 0.5: on [0.2, 0.5] the Hermite rise
    // 0.6 (s³ − 2s² + s) + 0.1 (3s² − 2s³) peaks at s = ½ (t = 0.35, between
    // the knots) at 0.125 m; then back to 0 at t = 1.2 with zero slopes.
    VectorXd shift = a1 - home;
    shift(model.jointIndex("right_ankle")) += 0.2;
    VectorXd s0 = home + shift, s1 = state(0.1, 0.0, 0.0) + shift, s2 = state(0.0, 0.5, -0.3) + shift;
    s0.tail(n).setZero();
    s1.tail(n) = VectorXd::Zero(n);
    s2.tail(n).setZero();
    s2(n + bx) = 0.5;
    s2(n + bz) = -0.3;
    VectorXd rise = zero;
    rise(bz) = 2.0;
    Mode swing = mode(model, "left_stance", {"left_toe", "left_heel"}, {0.2, 0.5, 1.2}, {s0, s1, s2}, {rise, zero, zero});
    VectorXd p0 = s2, p1 = s2;
    p0(n + bz) = p1(n + bz) = 0.0;
    p1(bx) += 0.28;  // the plan advances 0.28 m
    Mode land = mode(model, "double_again", {"left_toe", "left_heel", "right_toe", "right_heel"}, {1.2, 1.4},
                     {p0, p1}, {zero, zero});
    land.impulse = VectorXd::Ones(8);
    return Trajectory(model.name, n, model.nu(), {dbl, swing, land});
  }

  /// Lowest terrain gap of the right foot's contacts at configuration q.
  double rightFootHeight(const VectorXd& q) const {
    multibody::Data<double> data(model);
    multibody::forwardKinematics(model, data, q);
    const double toe = multibody::pointPosition(data, model.contacts[model.contactIndex("right_toe")]).z();
    const double heel = multibody::pointPosition(data, model.contacts[model.contactIndex("right_heel")]).z();
    EXPECT_GT(std::abs(toe - heel), 0.01);  // tilted: the lowest point is the height
    return std::min(toe, heel);
  }
};

}  // namespace

TEST(GaitMetrics, StepsSwingsTouchdownsAndImpactOfAHandBuiltPlanarPlan) {
  const PlanarWalk w;
  const Trajectory plan = w.plan();
  GaitOptions o;
  o.forward_coordinate = w.bx;
  const GaitMetrics g = gaitMetrics(w.model, plan, o);
  // One step (the right foot into double_again); lift-off is no step.
  ASSERT_EQ(g.steps.size(), 1u);
  EXPECT_EQ(g.steps[0].foot, "right_foot");
  EXPECT_EQ(g.steps[0].mode, "double_again");
  EXPECT_NEAR(g.cadence, 60.0 / 1.4, 1e-12);
  EXPECT_NEAR(g.advance_per_step, 0.28, 1e-12);
  EXPECT_TRUE(std::isnan(g.step_width));  // planar: no lateral motion
  // Step length: right foot origin ahead of the left's at the jump.
  const VectorXd q = plan.mode(1).state.value(1.2).head(w.n);
  multibody::Data<double> data(w.model);
  multibody::forwardKinematics(w.model, data, q);
  const double ahead = data.p_WB[w.model.bodyIndex("right_foot")].x() - data.p_WB[w.model.bodyIndex("left_foot")].x();
  EXPECT_NEAR(g.step_length, ahead, 1e-12);
  EXPECT_GT(std::abs(ahead), 1e-3);  // the left ankle turned: the feet are not side by side
  // Swing: the right foot over left_stance; apex 0.125 m up at t = 0.35
  // (between knots), mid-swing t = 0.7 on the Hermite blend 0.1 (2s³ − 3s² + 1), s = 2/7.
  ASSERT_EQ(g.swings.size(), 1u);
  EXPECT_EQ(g.swings[0].foot, "right_foot");
  EXPECT_DOUBLE_EQ(g.swings[0].t_start, 0.2);
  EXPECT_DOUBLE_EQ(g.swings[0].t_end, 1.2);
  const double h0 = w.rightFootHeight(plan.mode(1).state.value(0.2).head(w.n));
  const double s = 2.0 / 7.0;
  EXPECT_NEAR(g.swing_apex_clearance, h0 + 0.125, 1e-12);
  EXPECT_NEAR(g.midswing_clearance, h0 + 0.1 * (2 * s * s * s - 3 * s * s + 1), 1e-12);
  // Touchdowns: both right contacts at the pre-impact velocity (0.5, −0.3).
  ASSERT_EQ(g.touchdowns.size(), 2u);
  for (const GaitTouchdown& d : g.touchdowns) {
    EXPECT_NEAR(d.normal_speed, 0.3, 1e-12) << d.contact;
    EXPECT_NEAR(d.tangential_speed, 0.5, 1e-12) << d.contact;
    EXPECT_DOUBLE_EQ(d.t, 1.2);
  }
  EXPECT_NEAR(g.touchdown_normal_speed, 0.3, 1e-12);
  // Impact: T⁻ = ½ M (0.5² + 0.3²), T⁺ = ½ M 0.5² (pure base translation).
  ASSERT_EQ(g.impacts.size(), 1u);
  const double M = w.model.totalMass();
  EXPECT_NEAR(g.impacts[0].kinetic_before, 0.5 * M * 0.34, 1e-9);
  EXPECT_NEAR(g.impact_energy_loss, 0.5 * M * 0.09, 1e-9);
  EXPECT_NEAR(g.impact_energy_fraction, 0.09 / 0.34, 1e-12);
  // Ankle work in double support: per ankle ∫ (−k q − c w) w dt, q = q0 + w t,
  // over [0, 0.2] (double_again holds still), k = 10, c = 2; no ankle actuator.
  const double q0 = w.model.q_home(w.ankle), T = 0.2;
  const double one = -10.0 * w.w * (q0 * T + w.w * T * T / 2) - 2.0 * w.w * w.w * T;
  EXPECT_NEAR(g.ankle_work_double_support, 2 * one, 1e-12);
  EXPECT_EQ(g.ankle_actuator_work_double_support, 0.0);
  EXPECT_NEAR(g.push_off_work, one, 1e-12);  // the trailing (left) foot's ankle only
  EXPECT_NEAR(g.double_support_time, 0.4, 1e-12);
  // Configured ankles: the left knee's actuator, u w_knee T (no spring there).
  o.ankle_joints = {"left_knee"};
  const GaitMetrics knee = gaitMetrics(w.model, plan, o);
  EXPECT_NEAR(knee.ankle_actuator_work_double_support, w.u_knee * w.w_knee * T, 1e-12);
  EXPECT_NEAR(knee.ankle_work_double_support, w.u_knee * w.w_knee * T, 1e-12);
  // The right ankle is not on the trailing (left) foot's chain: no push-off work.
  o.ankle_joints = {"right_ankle"};
  EXPECT_EQ(gaitMetrics(w.model, plan, o).push_off_work, 0.0);
  EXPECT_NEAR(gaitMetrics(w.model, plan, o).ankle_work_double_support, one, 1e-12);
  // The summary lists what is defined, without the NaN width.
  bool width = false, cadence = false;
  for (const auto& [name, value] : gaitSummary(g)) width |= name == "step_width", cadence |= name == "cadence";
  EXPECT_FALSE(width);
  EXPECT_TRUE(cadence);
}

TEST(GaitMetrics, StepWidthOfASpatialBipedIsTheLateralFootSeparation) {
  const multibody::Model model = robot("biped3d");
  const int n = model.nq();
  VectorXd x = VectorXd::Zero(2 * n);
  x.head(n) = model.q_home;
  const VectorXd zero = VectorXd::Zero(2 * n);
  const std::vector<std::string> left = {"left_toe_left", "left_toe_right", "left_heel_left", "left_heel_right"};
  std::vector<std::string> both = left;
  for (const char* c : {"right_toe_left", "right_toe_right", "right_heel_left", "right_heel_right"}) both.push_back(c);
  Mode stance = mode(model, "left_stance", left, {0.0, 0.3}, {x, x}, {zero, zero});
  Mode dbl = mode(model, "double", both, {0.3, 0.4}, {x, x}, {zero, zero});
  const Trajectory plan(model.name, n, model.nu(), {stance, dbl});
  const GaitMetrics g = gaitMetrics(model, plan, {});
  multibody::Data<double> data(model);
  multibody::forwardKinematics(model, data, model.q_home);
  const double dy = data.p_WB[model.bodyIndex("right_foot")].y() - data.p_WB[model.bodyIndex("left_foot")].y();
  ASSERT_EQ(g.steps.size(), 1u);
  EXPECT_GT(std::abs(dy), 0.1);
  EXPECT_NEAR(g.step_width, std::abs(dy), 1e-12);
  EXPECT_NEAR(g.cadence, 60.0 / 0.4, 1e-12);
  EXPECT_TRUE(g.impacts.empty());  // no impulse into `double`: no impact, touchdowns still
  EXPECT_EQ(g.touchdowns.size(), 4u);
  EXPECT_NEAR(g.touchdown_normal_speed, 0.0, 1e-12);
  EXPECT_TRUE(std::isnan(g.impact_energy_loss));
}

TEST(GaitMetrics, RefusesBadOptions) {
  const PlanarWalk w;
  const Trajectory plan = w.plan();
  GaitOptions o;
  o.samples_per_segment = 0;
  expectArgumentError([&] { gaitMetrics(w.model, plan, o); }, "samples_per_segment");
  o = {};
  o.subintervals = 3;
  expectArgumentError([&] { gaitMetrics(w.model, plan, o); }, "subintervals");
  o = {};
  o.feet = {"pelvis"};
  expectArgumentError([&] { gaitMetrics(w.model, plan, o); }, "pelvis");
  o = {};
  o.ankle_joints = {"no_such_joint"};
  EXPECT_THROW(gaitMetrics(w.model, plan, o), ArgumentError);
  o = {};
  o.forward_coordinate = w.n;
  expectArgumentError([&] { gaitMetrics(w.model, plan, o); }, "forward_coordinate");
}
