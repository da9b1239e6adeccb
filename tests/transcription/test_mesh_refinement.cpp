// Mesh refinement with continuation (transcription/mesh_refinement.h) on a problem
// that solves in a fraction of a second: the minimum-effort pendulum swing-up
// of swing_up.h (hanging at rest to upright at rest in 2 s) as mode "swing",
// followed by mode "hold" (0.5 s upright, at rest at both ends, where u = 0
// holds it exactly, so that its segments have no error). The estimator is
// the test's own: each segment integrated by RK4 (400 steps) from the plan's
// knot state under its first-order-hold input, compared at the next knot.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "transcription/initial_guess.h"
#include "transcription/manifold_check.h"
#include "transcription/mesh_refinement.h"
#include "transcription/plan_trajectory.h"
#include "multibody/dynamics.h"
#include "swing_up.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;
namespace tj = dircon::trajectory;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kHold = 0.5;  // [s]

/// ẋ = (v, v̇) of the unconstrained pendulum.
Eigen::VectorXd pendulumRate(const mb::Model& model, const Eigen::VectorXd& x, const Eigen::VectorXd& u) {
  mb::Data<double> data(model);
  const auto acc = mb::constrainedForwardDynamics(model, data, mb::makeConstraintSet(model, {}), x.head(1), x.tail(1), u);
  Eigen::VectorXd xdot(2);
  xdot << x(1), acc.vdot(0);
  return xdot;
}

/// The test's estimator: RK4 over each knot segment from the plan's x(t_k).
tj::PlanSegmentErrors rk4Estimate(const mb::Model& model, const tj::Trajectory& plan) {
  tj::PlanSegmentErrors out;
  for (const tj::Mode& m : plan.modes()) {
    tj::ModeSegmentErrors e{m.name, {}};
    for (Eigen::Index k = 0; k + 1 < m.knot_times.size(); ++k) {
      const int steps = 400;
      const double t0 = m.knot_times(k), dt = (m.knot_times(k + 1) - t0) / steps;
      Eigen::VectorXd x = m.state.value(t0);
      for (int s = 0; s < steps; ++s) {
        const double t = t0 + s * dt;
        const auto u = [&](double tau) { return m.input.value(std::min(tau, m.endTime())); };
        const Eigen::VectorXd k1 = pendulumRate(model, x, u(t)), k2 = pendulumRate(model, x + dt / 2 * k1, u(t + dt / 2));
        const Eigen::VectorXd k3 = pendulumRate(model, x + dt / 2 * k2, u(t + dt / 2));
        const Eigen::VectorXd k4 = pendulumRate(model, x + dt * k3, u(t + dt));
        x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      }
      const Eigen::VectorXd d = x - m.state.value(m.knot_times(k + 1));
      e.segments.push_back({std::abs(d(0)), std::abs(d(1))});
    }
    out.push_back(e);
  }
  return out;
}

Eigen::VectorXd state(double theta, double theta_dot) { return dircon::testing::swingUpState(false, theta, theta_dot); }

/// The swing (2 s) and the hold (kHold) at K = knots[j], fixed time steps.
std::unique_ptr<Transcription> swingAndHold(const mb::Model& model, const std::vector<int>& knots) {
  ModeSpec swing, hold;
  swing.name = "swing";
  swing.num_knots = knots[0];
  swing.h = dircon::testing::kSwingUpT / (knots[0] - 1);
  hold.name = "hold";
  hold.num_knots = knots[1];
  hold.h = kHold / (knots[1] - 1);
  auto tr = std::make_unique<Transcription>(model, std::vector<ModeSpec>{swing, hold}, TranscriptionOptions{});
  tr->addEffortCost(Eigen::VectorXd::Ones(1));
  tr->fixState(0, 0, state(0.0, 0.0));
  tr->fixState(0, knots[0] - 1, state(kPi, 0.0));
  tr->fixState(1, knots[1] - 1, state(kPi, 0.0));
  return tr;
}

RoundSolve solveWith(const Transcription& tr, const IpoptOptions& io) {
  RoundSolve s;
  s.result = solveAndCheck(tr, io);
  s.success = isSuccess(s.result.status);
  s.status = s.success ? "ok" : toString(s.result.status);
  return s;
}

struct Fixture {
  mb::Model model = dircon::testing::pendulumMinimal();
  IpoptOptions io = dircon::testing::swingUpIpoptOptions();
  RefinementProblem problem;
  RefinementOptions options;
  Fixture() {
    problem.coarse_knots = {6, 4};
    problem.build = [this](const std::vector<int>& k) { return swingAndHold(model, k); };
    problem.seed = [](Transcription& tr) { seedNominalGuess(tr, 3, 1.0, nullptr); };
    problem.solve = [this](const Transcription& tr) { return solveWith(tr, io); };
    problem.estimate = [this](const tj::Trajectory& plan) { return rk4Estimate(model, plan); };
    options.position_tol = 1e-5;
    options.velocity_tol = 1e-4;
    options.max_rounds = 5;
    options.max_knots = 200;
  }
};

double largest(const tj::ModeSegmentErrors& m, bool velocity) {
  double out = 0.0;
  for (const auto& s : m.segments) out = std::max(out, velocity ? s.velocity : s.position);
  return out;
}

TEST(MeshRefinement, RefinesOnlyTheModesOverToleranceUntilTheyMeetIt) {
  Fixture f;
  std::ostringstream log;
  const RefinementResult r = refineMesh(f.problem, f.options, &log);
  ASSERT_EQ(r.status, RefinementStatus::kTolerancesMet) << r.message << "\n" << log.str();
  ASSERT_GE(r.rounds.size(), 2u) << log.str();
  // The coarse swing is over tolerance, the hold is not (u = 0 holds it exactly).
  EXPECT_EQ(r.rounds[0].over_tolerance, std::vector<int>{0}) << log.str();
  EXPECT_GT(r.rounds[0].max_position_estimate, f.options.position_tol);
  for (const RefinementRound& round : r.rounds) EXPECT_EQ(round.knots[1], 4) << log.str();
  EXPECT_GT(r.knots()[0], 6);
  for (size_t i = 1; i < r.rounds.size(); ++i) EXPECT_GT(r.rounds[i].knots[0], r.rounds[i - 1].knots[0]);
  // The refined plan meets both tolerances, checked again on the returned z.
  ASSERT_TRUE(r.success());
  EXPECT_TRUE(isSuccess(r.solve.status));
  const tj::PlanSegmentErrors e = rk4Estimate(f.model, planTrajectory(*r.transcription, r.solve.z));
  for (const auto& m : e) {
    EXPECT_LE(largest(m, false), f.options.position_tol) << m.mode;
    EXPECT_LE(largest(m, true), f.options.velocity_tol) << m.mode;
  }
  EXPECT_EQ(r.transcription->layout(0).K, r.knots()[0]);
  // The continuous problem stays the same: the swing still lasts 2 s, and the cost converges.
  const tj::Trajectory plan = planTrajectory(*r.transcription, r.solve.z);
  EXPECT_NEAR(plan.mode(0).endTime(), dircon::testing::kSwingUpT, 1e-12);
  EXPECT_LT(std::abs(r.rounds.back().cost - r.rounds[0].cost), 0.05 * r.rounds[0].cost);
}

TEST(MeshRefinement, TheSeedFromTheCoarsePlanConvergesInFewerIterationsThanRandomSeeds) {
  Fixture f;
  const RefinementResult r = refineMesh(f.problem, f.options, nullptr);
  ASSERT_TRUE(r.success()) << r.message;
  ASSERT_GE(r.rounds.size(), 2u);
  const int continued = r.rounds.back().iterations;
  for (std::uint64_t seed : {1, 2, 3, 4}) {
    auto tr = swingAndHold(f.model, r.knots());
    seedNominalGuess(*tr, seed, 1.0, nullptr);
    const SolveResult cold = solveAndCheck(*tr, f.io);
    ASSERT_TRUE(isSuccess(cold.status)) << "seed " << seed;
    EXPECT_LT(continued, cold.iterations) << "seed " << seed;
    EXPECT_NEAR(cold.cost, r.solve.cost, 1e-6 * r.solve.cost) << "seed " << seed;  // the same optimum
  }
}

TEST(MeshRefinement, AFailedRoundIsTheResultsStatusAndNoEarlierPlanIsOffered) {
  Fixture f;
  IpoptOptions starved = f.io;
  starved.max_iter = 2;
  f.problem.solve = [&](const Transcription& tr) { return solveWith(tr, tr.layout(0).K == 6 ? f.io : starved); };
  std::ostringstream log;
  const RefinementResult r = refineMesh(f.problem, f.options, &log);
  EXPECT_EQ(r.status, RefinementStatus::kSolveFailed) << log.str();
  EXPECT_FALSE(r.success());
  ASSERT_EQ(r.rounds.size(), 2u) << log.str();
  EXPECT_TRUE(r.rounds[0].success);
  EXPECT_FALSE(r.rounds[1].success);
  EXPECT_EQ(r.rounds[1].status, "max_iterations");
  EXPECT_NE(r.message.find("round 1: max_iterations"), std::string::npos) << r.message;
  // What is left is the failed round's, not round 0's plan.
  EXPECT_EQ(r.solve.status, SolverStatus::kMaxIterations);
  EXPECT_EQ(r.transcription->layout(0).K, r.rounds[1].knots[0]);
  EXPECT_TRUE(std::isnan(r.rounds[1].max_position_estimate));
  // A failed coarse solve is one failed round.
  f.problem.solve = [&](const Transcription& tr) { return solveWith(tr, starved); };
  const RefinementResult coarse = refineMesh(f.problem, f.options, nullptr);
  EXPECT_EQ(coarse.status, RefinementStatus::kSolveFailed);
  EXPECT_EQ(coarse.rounds.size(), 1u);
}

// Continuation (the climb: its guarded coarse plans are Solved at the knots
// but off the manifold between them): such a round is refined from, and
// fails the result only where nothing is left to refine.
TEST(MeshRefinement, ARoundOffTheManifoldBetweenKnotsIsRefinedFrom) {
  Fixture f;
  const auto offManifoldWhenCoarse = [&](const Transcription& tr) {
    RoundSolve s = solveWith(tr, f.io);
    if (tr.layout(0).K == 6 && s.success) {
      s.result.status = SolverStatus::kOffManifoldBetweenKnots;
      s.success = false;
      s.status = toString(s.result.status);
    }
    return s;
  };
  f.problem.solve = offManifoldWhenCoarse;
  std::ostringstream log;
  const RefinementResult r = refineMesh(f.problem, f.options, &log);
  ASSERT_GE(r.rounds.size(), 2u) << log.str();
  EXPECT_FALSE(r.rounds[0].success);
  EXPECT_GT(r.rounds[1].knots[0], 6);
  EXPECT_TRUE(r.success()) << r.message << "\n" << log.str();
  EXPECT_EQ(r.status, RefinementStatus::kTolerancesMet);
  // At the knot cap the coarse mesh cannot be refined: the round's failure is the result's.
  f.options.max_knots = 6;
  const RefinementResult capped = refineMesh(f.problem, f.options, nullptr);
  EXPECT_EQ(capped.status, RefinementStatus::kSolveFailed);
  EXPECT_EQ(capped.rounds.size(), 1u);
  EXPECT_NE(capped.message.find("round 0: "), std::string::npos) << capped.message;
  // Any other failed solve still ends the refinement (the test above).
}

TEST(MeshRefinement, MaxRoundsAndTheKnotCapAreHonoured) {
  Fixture f;
  f.options.position_tol = f.options.velocity_tol = 1e-14;  // out of reach
  f.options.max_rounds = 1;
  const RefinementResult rounds = refineMesh(f.problem, f.options, nullptr);
  EXPECT_EQ(rounds.status, RefinementStatus::kMaxRounds) << rounds.message;
  EXPECT_TRUE(rounds.success());  // the last round solved: a plan, short of the tolerances
  EXPECT_EQ(rounds.rounds.size(), 2u);
  f.options.max_rounds = 10;
  f.options.max_knots = 13;
  std::ostringstream log;
  const RefinementResult cap = refineMesh(f.problem, f.options, &log);
  EXPECT_EQ(cap.status, RefinementStatus::kKnotCap) << cap.message;
  EXPECT_EQ(cap.knots()[0], 13) << log.str();
  for (const auto& round : cap.rounds) EXPECT_LE(round.knots[0], 13);
  EXPECT_LT(cap.rounds.size(), 10u);
}

TEST(MeshRefinement, AFailedEstimateIsTheResultsStatus) {
  Fixture f;
  f.problem.estimate = [&](const tj::Trajectory& plan) {
    tj::PlanSegmentErrors e = rk4Estimate(f.model, plan);
    e[1].segments[0].velocity = NAN;
    return e;
  };
  const RefinementResult nan = refineMesh(f.problem, f.options, nullptr);
  EXPECT_EQ(nan.status, RefinementStatus::kEstimateFailed);
  EXPECT_FALSE(nan.success());
  EXPECT_NE(nan.message.find("mode 'hold' is NaN"), std::string::npos) << nan.message;
  f.problem.estimate = [](const tj::Trajectory&) -> tj::PlanSegmentErrors { throw std::runtime_error("IDA failed"); };
  const RefinementResult thrown = refineMesh(f.problem, f.options, nullptr);
  EXPECT_EQ(thrown.status, RefinementStatus::kEstimateFailed);
  EXPECT_NE(thrown.message.find("IDA failed"), std::string::npos) << thrown.message;
  // An estimate of another mesh is the estimator's bug.
  f.problem.estimate = [](const tj::Trajectory&) { return tj::PlanSegmentErrors{}; };
  EXPECT_THROW(refineMesh(f.problem, f.options, nullptr), dircon::ArgumentError);
}

TEST(MeshRefinement, TheKnotRuleAndTheMeshKeepTheModesDurations) {
  RefinementOptions o;
  o.order = 4.0;
  o.min_growth = 1.5;
  o.max_growth = 4.0;
  EXPECT_EQ(refinedKnots(11, 1.01, o), 16);    // the minimum growth: 10 -> 15 segments
  EXPECT_EQ(refinedKnots(11, 81.0, o), 31);    // 81^(1/4) = 3: 10 -> 30 segments
  EXPECT_EQ(refinedKnots(11, 1e12, o), 41);    // the maximum growth
  EXPECT_EQ(refinedKnots(11, INFINITY, o), 41);
  o.max_knots = 20;
  EXPECT_EQ(refinedKnots(11, 81.0, o), 20);
  EXPECT_EQ(refinedKnots(20, 81.0, o), 20);    // at the cap
  ModeSpec m;
  m.num_knots = 11;
  m.h = 0.05;
  m.h_min = 0.02;
  m.h_max = 0.1;
  const ModeSpec fine = withKnots({m}, {21})[0];
  EXPECT_EQ(fine.num_knots, 21);
  EXPECT_DOUBLE_EQ(fine.h * 20, 0.5);
  EXPECT_DOUBLE_EQ(fine.h_min * 20, 0.2);
  EXPECT_DOUBLE_EQ(fine.h_max * 20, 1.0);
  EXPECT_THROW(withKnots({m}, {21, 3}), dircon::ArgumentError);
  EXPECT_THROW(withKnots({m}, {1}), dircon::ArgumentError);
}

TEST(MeshRefinement, BadOptionsAreRefusedNamingTheField) {
  const auto refused = [](RefinementOptions o, const std::string& field) {
    try {
      checkRefinementOptions(o);
      ADD_FAILURE() << field << " accepted";
    } catch (const dircon::ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  RefinementOptions o;
  o.position_tol = 0.0;
  refused(o, "position_tol");
  o = {};
  o.velocity_tol = NAN;
  refused(o, "velocity_tol");
  o = {};
  o.max_rounds = 0;
  refused(o, "max_rounds");
  o = {};
  o.min_growth = 1.0;
  refused(o, "min_growth");
  Fixture f;
  f.options.max_knots = 5;  // below the swing's coarse 6
  EXPECT_THROW(refineMesh(f.problem, f.options, nullptr), dircon::ArgumentError);
}

}  // namespace
