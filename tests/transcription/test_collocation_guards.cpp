// Guards at the collocation points (transcription/collocation_guards.h): the
// terrain gap of swing contacts, joint position and speed limits on the
// Hermite state at t_k + h/2, which the knot constraints alone let through.
#include <gtest/gtest.h>

#include <iostream>

#include "transcription/collocation_guards.h"
#include "nlp/ipopt_solver.h"
#include "transcription/plan_trajectory.h"
#include "transcription/transcription.h"
#include "hybrid_systems.h"
#include "multibody/kinematics.h"
#include "test_systems.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {

const Binding* findBinding(const Problem& p, const std::string& label) {
  for (const Binding& b : p.constraints())
    if (b.label == label) return &b;
  return nullptr;
}

Eigen::VectorXd valueOf(const Problem& p, const Binding& b, const Eigen::VectorXd& z) {
  Eigen::VectorXd value;
  b.term->evaluate(p.gather(b, z), value, nullptr);
  return value;
}

bool anyMidpointGuard(const Problem& p) {
  for (const Binding& b : p.constraints())
    if (b.label.find("midpoint_") != std::string::npos) return true;
  return false;
}

}  // namespace

// The box with a leg in flight, 0.1 m higher than its nominal pose at both
// knots of segment 0 (corners 0.1 m, foot 0.265 m up), falling at 40 m/s and
// rising at 40 m/s: the Hermite spline dips h/8 · 80 = 0.5 m between the
// knots (h = 0.05 s), the foot 0.235 m into the ground, which only the
// collocation-point guard sees. Its value is the plan's own spline
// (planTrajectory) at t_c.
TEST(CollocationGuards, TerrainGapOfTheSwingFootSeesADipBetweenClearKnots) {
  const mb::Model model = dircon::testing::boxWithLeg();
  const int n = model.nq(), bz = model.jointIndex("base_z");
  Transcription tr(model, dircon::testing::boxDropModes(3), {});
  const Problem& p = tr.problem();
  Eigen::VectorXd z = p.initialGuess();
  const ModeLayout& L = tr.layout(0);
  for (int k : {0, 1}) z(L.x[k] + bz) += 0.1;
  z(L.x[0] + n + bz) = -40.0;
  z(L.x[1] + n + bz) = 40.0;
  for (int k : {0, 1}) {
    const Binding* knot = findBinding(p, "flight.terrain_gap[" + std::to_string(k) + "]");
    ASSERT_NE(knot, nullptr);
    EXPECT_GT(valueOf(p, *knot, z).minCoeff(), 0.09) << "knot " << k;
  }
  const Binding* mid = findBinding(p, "flight.midpoint_terrain_gap[0]");
  ASSERT_NE(mid, nullptr);
  const Eigen::VectorXd gap = valueOf(p, *mid, z);
  ASSERT_EQ(gap.size(), 3);  // foot and both corners are inactive in flight
  const double h = z(L.h);
  const auto plan = planTrajectory(tr, z);
  mb::Data<double> data(model);
  const Eigen::VectorXd q_c = plan.mode(0).state.value(0.5 * h).head(n);
  mb::forwardKinematics(model, data, q_c);
  const double foot_z = mb::pointPosition(data, model.contacts[model.contactIndex("foot")]).z();
  EXPECT_NEAR(gap(0), foot_z, 1e-12);
  EXPECT_NEAR(gap(0), 0.265 - h / 8.0 * 80.0, 2e-3);
  EXPECT_LT(gap(0), -0.2);
  // Off: no midpoint rows at all.
  TranscriptionOptions off;
  off.collocation_guards = false;
  EXPECT_FALSE(anyMidpointGuard(Transcription(model, dircon::testing::boxDropModes(3), off).problem()));
  // Backward Euler has no collocation point.
  TranscriptionOptions be;
  be.method = Method::kBackwardEuler;
  EXPECT_FALSE(anyMidpointGuard(Transcription(model, dircon::testing::boxDropModes(3), be).problem()));
}

// MidpointVelocity's chain-rule Jacobian (cached knot f̄ and ∂f̄) against AD
// of its eval<S>, in a mode with contacts and a free time step.
TEST(CollocationGuards, MidpointVelocityJacobianMatchesAutodiff) {
  const mb::Model model = dircon::testing::boxWithLeg();
  const ModeSpec spec = dircon::testing::boxWithLegMode();
  const mb::ConstraintSet set = mb::makeConstraintSet(model, spec.contacts);
  const MidpointVelocity term(model, set, {0, 1, 2, 3}, true, 0.1);
  Eigen::VectorXd z = Eigen::VectorXd::Random(term.vars()) * 0.3;
  z(z.size() - 1) = 0.07;
  Eigen::VectorXd v_fast, v_ad;
  Eigen::MatrixXd J_fast, J_ad;
  term.evaluate(z, v_fast, &J_fast);
  term.evaluateAutodiff(z, v_ad, &J_ad);
  EXPECT_LT((v_fast - v_ad).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((J_fast - J_ad).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + J_ad.cwiseAbs().maxCoeff()));
}

namespace {

struct Swing {
  SolveResult solve;
  double knot_speed = 0.0, midpoint_speed = 0.0;  ///< max |v| over the knots, over the collocation points
};

/// The pendulum swung rest to rest from 0 to 1 rad in 1 s (K = 3 knots,
/// h = 0.5 s, minimum effort), its speed limited to `limit` rad/s.
Swing swing(double limit, bool guards) {
  mb::Model model = dircon::testing::pendulumMinimal();
  model.velocity_limit(0) = limit;
  ModeSpec mode;
  mode.num_knots = 3;
  mode.h = 0.5;
  TranscriptionOptions options;
  options.collocation_guards = guards;
  Transcription tr(model, {mode}, options);
  tr.fixState(0, 0, Eigen::Vector2d(0.0, 0.0));
  tr.fixState(0, 2, Eigen::Vector2d(1.0, 0.0));
  tr.addEffortCost(Eigen::VectorXd::Ones(1));
  Swing s;
  s.solve = solveWithIpopt(tr.problem(), IpoptOptions{});
  const ModeTrajectory T = tr.extract(0, s.solve.z);
  s.knot_speed = T.x.row(1).cwiseAbs().maxCoeff();
  s.midpoint_speed = T.x_c.row(1).cwiseAbs().maxCoeff();
  return s;
}

}  // namespace

// Minimum effort peaks at 2.19 rad/s between the knots (1.66 at them): a
// limit of 2 rad/s on the knots alone is inactive (the same optimum); with the
// collocation-point guard the speed there is held at 2 and the cost rises.
TEST(CollocationGuards, SpeedLimitAtTheCollocationPointsChangesTheOptimum) {
  const Swing free = swing(2.0, false), guarded = swing(2.0, true);
  ASSERT_EQ(free.solve.status, SolverStatus::kSolved) << free.solve.message;
  ASSERT_EQ(guarded.solve.status, SolverStatus::kSolved) << guarded.solve.message;
  EXPECT_LT(free.knot_speed, 1.9);
  EXPECT_GT(free.midpoint_speed, 2.1);
  EXPECT_LE(guarded.midpoint_speed, 2.0 + 1e-6);
  EXPECT_LE(guarded.knot_speed, 2.0 + 1e-6);
  EXPECT_GT(guarded.solve.cost, free.solve.cost + 0.01);
}
