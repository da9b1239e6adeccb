// The open-loop check of a plan (reference/open_loop_check.h) on hand-made
// plans of robots/box_with_leg with known answers: a free fall (a parabola,
// which the plan's cubic Hermite state holds exactly), the landing on the
// foot (the impact stops the upright robot: v⁺ = 0) and standing at rest in
// balance (u = 0 is an equilibrium).
#include <gtest/gtest.h>

#include "common/error.h"
#include "transcription/error_estimate.h"
#include "multibody/constraints.h"
#include "multibody/impact_map.h"
#include "reference/open_loop_check.h"

namespace dircon::reference {
namespace {

namespace tj = trajectory;

multibody::Model boxWithLeg() { return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml"); }

constexpr double kT0 = 0.3, kT1 = 0.2;

/// Flight over [0, T0] falling at g_plan from rest, the foot at z = 0 at T0,
/// then standing on the foot at rest over [T0, T0 + T1]; the plan's post-jump
/// vertical velocity is `v_plus_z`.
tj::Trajectory dropPlan(const multibody::Model& m, double g_plan, double v_plus_z) {
  const int nq = m.nq(), iz = m.jointIndex("base_z");
  const double z0 = m.q_home(iz) + 0.5 * g_plan * kT0 * kT0;
  const Eigen::VectorXd t0 = Eigen::VectorXd::LinSpaced(5, 0.0, kT0), t1 = Eigen::VectorXd::LinSpaced(5, kT0, kT0 + kT1);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(2 * nq, 5), xdot = x;
  for (int k = 0; k < 5; ++k) {
    x.col(k).head(nq) = m.q_home;
    x(iz, k) = z0 - 0.5 * g_plan * t0(k) * t0(k);
    x(nq + iz, k) = xdot(iz, k) = -g_plan * t0(k);
    xdot(nq + iz, k) = -g_plan;
  }
  Eigen::MatrixXd xs = Eigen::MatrixXd::Zero(2 * nq, 5);
  for (int k = 0; k < 5; ++k) xs.col(k).head(nq) = x.col(4).head(nq);
  xs.row(nq + iz).setConstant(v_plus_z);
  Eigen::MatrixXd xs_dot = Eigen::MatrixXd::Zero(2 * nq, 5);
  xs_dot.row(iz).setConstant(v_plus_z);
  tj::Mode flight{"flight", {}, tj::CubicHermiteSpline(t0, x, xdot), tj::FirstOrderHold(t0, Eigen::MatrixXd::Zero(1, 5)),
                  tj::FirstOrderHold(t0, Eigen::MatrixXd(0, 5)), t0};
  Eigen::MatrixXd lambda = Eigen::MatrixXd::Zero(2, 5);
  lambda.row(1).setConstant(m.totalMass() * 9.81);
  tj::Mode stand{"stand", {"foot"}, tj::CubicHermiteSpline(t1, xs, xs_dot),
                 tj::FirstOrderHold(t1, Eigen::MatrixXd::Zero(1, 5)), tj::FirstOrderHold(t1, lambda), t1};
  return tj::Trajectory(m.name, nq, m.nu(), {flight, stand});
}

IdaOptions tight() {
  IdaOptions o;
  o.rtol = o.atol = 1e-10;
  return o;
}

TEST(OpenLoopCheck, ExactPlanHasNoDeviation) {
  const multibody::Model m = boxWithLeg();
  const OpenLoopCheck c = checkOpenLoop(m, dropPlan(m, 9.81, 0.0), tight());
  ASSERT_TRUE(c.ok());
  ASSERT_EQ(c.modes.size(), 2u);
  ASSERT_EQ(c.jumps.size(), 1u);
  EXPECT_TRUE(c.jumps[0].impact);
  EXPECT_LT(c.modes[0].max_deviation, 1e-8);
  EXPECT_LT(c.modes[1].max_deviation, 1e-8);
  EXPECT_LT(c.jumps[0].deviation, 1e-12);
  EXPECT_LT(c.max_deviation, 1e-8);
  for (const ModeDeviation& d : c.modes) {
    ASSERT_EQ(d.segment_deviation.size(), d.knot_times.size() - 1) << d.mode;
    EXPECT_LT(d.max_segment_deviation, 1e-8) << d.mode;
  }
  EXPECT_LT(c.max_segment_deviation, 1e-8);
}

TEST(OpenLoopCheck, WrongGravityDeviatesByTheVelocityError) {
  // The plan falls at 9.0 instead of 9.81 m/s²: at knot t_k the reference is
  // faster by 0.81 t_k (velocity) and lower by 0.405 t_k² (position); the
  // larger, the velocity, is the deviation. The jump (v⁺ = 0 both) and the
  // stance (restarted from the plan's state) are still exact.
  const multibody::Model m = boxWithLeg();
  const OpenLoopCheck c = checkOpenLoop(m, dropPlan(m, 9.0, 0.0), tight());
  ASSERT_TRUE(c.ok());
  const ModeDeviation& f = c.modes[0];
  for (int k = 0; k < f.knot_times.size(); ++k) EXPECT_NEAR(f.deviation(k), 0.81 * f.knot_times(k), 1e-7) << k;
  EXPECT_NEAR(f.end_deviation, 0.81 * kT0, 1e-7);
  EXPECT_LT(c.jumps[0].deviation, 1e-12);
  EXPECT_LT(c.modes[1].max_deviation, 1e-8);
  EXPECT_NEAR(c.max_deviation, 0.81 * kT0, 1e-7);
  // Replayed per segment from each knot, the error is one step's: 0.81 Δt
  // at every next knot (Δt = T0 / 4), not the 0.81 t_k accumulated since the
  // mode's start.
  ASSERT_EQ(f.segment_deviation.size(), 4);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(f.segment_deviation(k), 0.81 * kT0 / 4.0, 1e-7) << k;
  // Split by unit: velocity 0.81 Δt, position 0.405 Δt².
  ASSERT_EQ(f.segment_errors.segments.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(f.segment_errors.segments[k].velocity, 0.81 * kT0 / 4.0, 1e-7) << k;
    EXPECT_NEAR(f.segment_errors.segments[k].position, 0.405 * (kT0 / 4.0) * (kT0 / 4.0), 1e-8) << k;
  }
  EXPECT_NEAR(f.max_segment_deviation, 0.81 * kT0 / 4.0, 1e-7);
  EXPECT_LT(c.modes[1].max_segment_deviation, 1e-8);
  EXPECT_NEAR(c.max_segment_deviation, 0.81 * kT0 / 4.0, 1e-7);
}

TEST(OpenLoopCheck, SegmentErrorsSplitPositionFromVelocity) {
  // The exact drop with only the flight's last knot velocity off by δ (its
  // position exact): the last flight segment's replay deviates by δ in v and
  // not at all in q; every other segment is exact. The estimate, which needs
  // no IDA, agrees segment by segment.
  const multibody::Model m = boxWithLeg();
  const tj::Trajectory exact = dropPlan(m, 9.81, 0.0);
  std::vector<tj::Mode> modes = exact.modes();
  constexpr double kDelta = 0.05;
  Eigen::MatrixXd x = modes[0].state.values();
  x(m.nq() + m.jointIndex("base_z"), x.cols() - 1) += kDelta;
  modes[0].state = tj::CubicHermiteSpline(modes[0].state.times(), x, modes[0].state.slopes());
  const tj::Trajectory plan(exact.robot(), exact.nq(), exact.nu(), modes);
  const OpenLoopCheck c = checkOpenLoop(m, plan, tight());
  ASSERT_TRUE(c.ok());
  const tj::PlanSegmentErrors replay = c.segmentErrors();
  ASSERT_EQ(replay.size(), 2u);
  EXPECT_EQ(replay[0].mode, "flight");
  ASSERT_EQ(replay[0].segments.size(), 4u);
  const tj::SegmentError& last = replay[0].segments[3];
  EXPECT_LT(last.position, 1e-9);
  EXPECT_NEAR(last.velocity, kDelta, 1e-8);
  EXPECT_NEAR(c.modes[0].segment_deviation(3), kDelta, 1e-8);  // the mixed deviation is the larger part
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT(replay[0].segments[k].position, 1e-9) << k;
    EXPECT_LT(replay[0].segments[k].velocity, 1e-9) << k;
  }
  const tj::PlanSegmentErrors estimate = transcription::estimateSegmentErrors(m, plan);
  for (size_t j = 0; j < replay.size(); ++j) {
    ASSERT_EQ(estimate[j].segments.size(), replay[j].segments.size()) << j;
    for (size_t k = 0; k < replay[j].segments.size(); ++k) {
      EXPECT_NEAR(estimate[j].segments[k].position, replay[j].segments[k].position, 1e-9) << j << " " << k;
      EXPECT_NEAR(estimate[j].segments[k].velocity, replay[j].segments[k].velocity, 1e-8) << j << " " << k;
    }
  }
}

TEST(OpenLoopCheck, MissingImpactIsTheJumpDeviation) {
  // The plan keeps falling through the touchdown (no impact): the reference's
  // impact map stops the robot, so the jump deviates by g T0.
  const multibody::Model m = boxWithLeg();
  const OpenLoopCheck c = checkOpenLoop(m, dropPlan(m, 9.81, -9.81 * kT0), tight());
  ASSERT_EQ(c.jumps.size(), 1u);
  EXPECT_NEAR(c.jumps[0].deviation, 9.81 * kT0, 1e-9);
  // Its stance starts off the manifold (the held foot moves): a recorded failure, not a result.
  EXPECT_FALSE(c.ok());
  EXPECT_NE(c.modes[1].failure.find("off the constraint manifold"), std::string::npos) << c.modes[1].failure;
  // The impact map itself: Λ_z = M sqrt(2 g drop) with drop = g T0² / 2.
  Eigen::VectorXd x_minus = dropPlan(m, 9.81, 0.0).mode(0).state.value(kT0);
  multibody::Data<double> data(m);
  const multibody::ImpactMapResult<double> r = multibody::impactMap(
      m, data, multibody::makeConstraintSet(m, {"foot"}), x_minus.head(m.nq()), x_minus.tail(m.nv()));
  EXPECT_LT(r.v_plus.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(r.impulse(1), m.totalMass() * 9.81 * kT0, 1e-9);
}

TEST(OpenLoopCheck, RefusesAPlanOfAnotherRobot) {
  const multibody::Model m = boxWithLeg();
  const multibody::Model other = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/acrobot/model.yaml");
  EXPECT_THROW(checkOpenLoop(other, dropPlan(m, 9.81, 0.0), tight()), ArgumentError);
}

}  // namespace
}  // namespace dircon::reference
