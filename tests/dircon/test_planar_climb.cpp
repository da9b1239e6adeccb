// The planar climb (paper §IV-B, Fig. 6; builder in planar_climb.h). The
// whole five-mode climb does not converge yet (README, "The planar climb");
// this checks the builder's nominal poses and that the first two modes
// (standing statically, then the hand placed on the step top by an impact,
// ending statically with hand and feet) solve from seeded guesses.
#include <gtest/gtest.h>

#include <iostream>

#include "dircon/initial_guess.h"
#include "dircon/manifold_check.h"
#include "planar_climb.h"

using namespace dircon::transcription;
namespace mb = dircon::multibody;

namespace {
mb::Model climber() { return mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/planar_climber/model.yaml"); }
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
  o.force_regularization = 1e-5;
  o.heel_tangential_zero = true;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    auto tr = dircon::testing::buildClimb(model, o);
    seedNominalGuess(*tr, seed, 1.0, &std::cout);
    IpoptOptions ipopt;
    ipopt.bound_relax_factor = 0.0;  // v = 0 exact at the static knots
    ipopt.max_iter = 1000;
    ipopt.tol = 1e-6;  // measured: seeds 1-4 Solved in 137-161 iterations, ~1.6 s CPU each
    ManifoldCheck check;
    const SolveResult r = solveAndCheck(*tr, ipopt, {}, &check);
    std::cout << "seed " << seed << ": " << toString(r.status) << ", " << r.iterations << " iterations, "
              << r.cpu_total << " s CPU, violation " << r.max_violation << "\n";
    ASSERT_EQ(r.status, SolverStatus::kSolved) << "seed " << seed << ": " << r.message << " " << check.summary();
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
