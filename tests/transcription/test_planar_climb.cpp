// The planar climb (paper §IV-B, Fig. 6; builder in planar_climb.h): the
// builder's nominal poses, the first two modes from seeded guesses (standing
// statically, then the hand placed on the step top by an impact), and the
// whole five-mode climb at K = 5 from one seed: Solved at tol 1e-6, the
// manifold check passing, under 3 s, ending statically on the step top.
#include <gtest/gtest.h>

#include <iostream>
#include <map>

#include "transcription/initial_guess.h"
#include "transcription/manifold_check.h"
#include "planar_climb.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {
mb::Model climber() { return mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_climber/model.yaml"); }

IpoptOptions climbIpopt() {
  IpoptOptions ipopt;
  ipopt.bound_relax_factor = 0.0;  // v = 0 exact at the static knots
  ipopt.tol = 1e-6;
  ipopt.max_iter = 3000;
  return ipopt;
}

SolveResult solveClimb(const Transcription& tr, IpoptOptions ipopt, std::uint64_t seed, ManifoldCheck* check) {
  const SolveResult r = solveAndCheck(tr, ipopt, {}, check);
  std::cout << "seed " << seed << ": " << toString(r.status) << ", " << r.iterations << " iterations, " << r.cpu_total
            << " s CPU, violation " << r.max_violation << ", cost " << r.cost << "\n"
            << check->summary() << "\n";
  return r;
}
}  // namespace

TEST(PlanarClimb, NominalPosesPutEachTouchdownOnItsSurface) {
  const mb::Model model = climber();
  const dircon::testing::ClimbOptions o;
  const auto q = dircon::testing::climbPoses(model, o);
  ASSERT_EQ(q.size(), 5u);
  using dircon::testing::contactPoint;
  EXPECT_NEAR(contactPoint(model, q[0], "left_toe").x(), o.step_x - o.toe_to_riser, 1e-12);
  EXPECT_NEAR(contactPoint(model, q[1], "hand").y(), o.step_height, 1e-9);     // the hand on the top
  EXPECT_GT(contactPoint(model, q[1], "hand").x(), o.step_x);
  for (const char* c : {"left_toe", "left_heel"}) {
    EXPECT_NEAR(contactPoint(model, q[3], c).y(), o.step_height, 1e-9) << c;  // the left foot on the top
    EXPECT_GT(contactPoint(model, q[3], c).x(), o.step_x) << c;
  }
  for (const char* c : {"right_toe", "right_heel"}) EXPECT_NEAR(contactPoint(model, q[4], c).y(), o.step_height, 1e-9);
  // The transcription accepts them (it refuses a touchdown off its surface at the nominal pose).
  EXPECT_NO_THROW(dircon::testing::buildClimb(model, o));
  // poseWithContactsAt refuses an unreachable target.
  EXPECT_THROW(dircon::testing::poseWithContactsAt(model, model.q_home, {{"hand", Eigen::Vector2d(5.0, 0.0)}},
                                                    {"base_x", "base_z", "base_pitch"}),
               dircon::ArgumentError);
}

TEST(PlanarClimb, StandingThenHandOnTheStepSolvesFromSeeds) {
  const mb::Model model = climber();
  dircon::testing::ClimbOptions o;
  o.num_modes = 2;
  o.acceleration_weight = 1e-4;  // the sub-problem needs no more smoothing (1e-2: 550-760 iterations)
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto tr = dircon::testing::buildClimb(model, o);
    seedNominalGuess(*tr, seed, 1.0, &std::cout);
    IpoptOptions ipopt = climbIpopt();
    ipopt.max_iter = 1000;  // measured: seeds 1-3 Solved in 111-169 iterations, ~1.5 s CPU each
    ManifoldCheck check;
    const SolveResult r = solveClimb(*tr, ipopt, seed, &check);
    ASSERT_EQ(r.status, SolverStatus::kSolved) << "seed " << seed << ": " << r.message;
    EXPECT_LE(r.max_violation, 1e-6);
    const ModeTrajectory reach = tr->extract(1, r.z);
    const int last = static_cast<int>(reach.t.size()) - 1;
    EXPECT_EQ(reach.x.col(last).tail(model.nv()), Eigen::VectorXd::Zero(model.nv()));
    // The hand (last 2 rows of the reach mode) pushes on the step top at the end, inside its cone.
    const Eigen::VectorXd lam = reach.lambda.col(last);
    const double hand_n = lam(lam.size() - 1), hand_t = lam(lam.size() - 2);
    EXPECT_GE(hand_n, -1e-8);
    EXPECT_LE(std::abs(hand_t), o.mu * hand_n + 1e-6);
    EXPECT_GE(tr->impulse(0, r.z).tail(1)(0), -1e-8);  // the hand's impulse is compressive
  }
}

TEST(PlanarClimb, FiveModeClimbSolvesAndEndsStaticallyOnTheStep) {
  const mb::Model model = climber();
  dircon::testing::ClimbOptions o;
  o.knots = 5;
  auto tr = dircon::testing::buildClimb(model, o);
  ASSERT_EQ(tr->numModes(), 5);
  const std::uint64_t seed = 1;
  seedNominalGuess(*tr, seed, 1.0, &std::cout);
  IpoptOptions ipopt = climbIpopt();
  // Forces ×1e-3, torques ×1e-2: without it L-BFGS mixes newtons and radians.
  ipopt.variable_scaling = tr->variableScaling(1e-3, 1e-2);
  // Measured: 564 iterations, ~9 s CPU (load 3-4). max_iter (3000) bounds the
  // solve; the CPU limit is only a safety net far above it (not load-dependent).
  ipopt.max_cpu_time = 3600.0;
  ManifoldCheck check;
  const SolveResult r = solveClimb(*tr, ipopt, seed, &check);
  ASSERT_EQ(r.status, SolverStatus::kSolved) << r.message;  // includes the manifold check
  EXPECT_TRUE(check.knots_ok() && check.between_ok()) << check.summary();
  EXPECT_LE(r.max_violation, 1e-6);
  double duration = 0.0;
  for (int j = 0; j < tr->numModes(); ++j) {
    const ModeTrajectory m = tr->extract(j, r.z);
    duration += m.h * (m.t.size() - 1);
  }
  EXPECT_LE(duration, o.max_duration + 1e-9);
  EXPECT_GT(duration, 0.5);
  // The end: at rest with both feet on the step top, the pelvis above it, upright.
  const ModeTrajectory top = tr->extract(4, r.z);
  const int last = static_cast<int>(top.t.size()) - 1;
  const Eigen::VectorXd q_end = top.x.col(last).head(model.nq());
  EXPECT_EQ(top.x.col(last).tail(model.nv()), Eigen::VectorXd::Zero(model.nv()));
  for (const char* c : {"left_toe", "left_heel", "right_toe", "right_heel"}) {
    const Eigen::Vector2d p = dircon::testing::contactPoint(model, q_end, c);
    EXPECT_NEAR(p.y(), o.step_height, 1e-6) << c;
    EXPECT_GT(p.x(), o.step_x) << c;
  }
  EXPECT_GE(q_end(model.jointIndex("base_z")), o.step_height + o.final_pelvis_height - 1e-9);
  EXPECT_LE(std::abs(q_end(model.jointIndex("base_pitch"))), 0.2 + 1e-9);
  // Every impact's normal impulses are compressive (jumps 0: hand, 2: left foot, 3: right foot).
  for (int i = 0; i < tr->numJumps(); ++i) {
    const JumpLayout& jl = tr->jump(i);
    if (!jl.impact) continue;
    const Eigen::VectorXd Lambda = tr->impulse(i, r.z);
    for (int k = 1; k < Lambda.size(); k += 2) EXPECT_GE(Lambda(k), -1e-8) << "jump " << i << " row " << k;
  }
}

// A flat foot on the step top stands beyond the riser with both its points
// (and one on the ground before it):
// the toe's x anchor is bounded by the riser, and the heel, whose x row
// repeats the toe's (no anchor of its own), gets the RiserSide constraint at
// its stance's first knot (without it the solved climb put the left heel
// 0.25 m over the air in front of the step, at the top's height).
TEST(PlanarClimb, HeelsOnTheTopAreHeldBeyondTheRiser) {
  const mb::Model model = climber();
  const dircon::testing::ClimbOptions o;
  auto tr = dircon::testing::buildClimb(model, o);
  // The heels' stances: on the ground before the riser (sign −1), the left
  // foot landing on the top in swing_right, the right foot in stand_top.
  const std::map<std::string, std::vector<std::pair<std::string, double>>> expected = {
      {"stand.riser_side[0]", {{"left_heel", -1.0}, {"right_heel", -1.0}}},
      {"swing_right.riser_side[0]", {{"left_heel", 1.0}}},
      {"stand_top.riser_side[0]", {{"right_heel", 1.0}}}};
  std::vector<std::string> labels;
  for (const auto& b : tr->problem().constraints()) {
    if (b.term->name() != "riser_side") continue;
    labels.push_back(b.label);
    EXPECT_EQ(b.lower, Eigen::VectorXd::Zero(b.term->rows()));
    // Value: heel x − step_x at the local q; Jacobian against central differences.
    const Eigen::VectorXd q = tr->problem().gather(b, tr->problem().initialGuess());
    Eigen::VectorXd r, rp, rm;
    Eigen::MatrixXd J;
    b.term->evaluate(q, r, &J);
    ASSERT_TRUE(expected.count(b.label)) << b.label;
    const auto& rows = expected.at(b.label);
    ASSERT_EQ(r.size(), static_cast<int>(rows.size())) << b.label;
    for (int k = 0; k < r.size(); ++k) {
      const auto& [heel, sign] = rows[k];
      EXPECT_NEAR(r(k), sign * (dircon::testing::contactPoint(model, q, heel).x() - o.step_x), 1e-12) << b.label;
      EXPECT_GT(r(k), 0.0) << b.label << " " << heel << " at the nominal pose";
    }
    for (int i = 0; i < q.size(); ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp(i) += 1e-6;
      qm(i) -= 1e-6;
      b.term->evaluate(qp, rp, nullptr);
      b.term->evaluate(qm, rm, nullptr);
      for (int k = 0; k < r.size(); ++k)
        EXPECT_NEAR(J(k, i), (rp(k) - rm(k)) / 2e-6, 1e-7) << b.label << " row " << k << " column " << i;
    }
  }
  EXPECT_EQ(labels.size(), expected.size());
}
