// A DIRCON solution as a plan (dircon::transcription::planTrajectory) and its
// open-loop replay by the IDA reference (reference::replayMode) and the
// constrained TVLQR along it (lqr::solveConstrainedTvlqr): the spline
// passes through the knots and collocation points, its slope at the
// collocation point is eq. (8)'s projected slope, and the reference
// integrated under the plan's first-order hold stays close to the plan.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <Eigen/Eigenvalues>

#include "../transcription/test_systems.h"
#include "common/error.h"
#include "nlp/ipopt_solver.h"
#include "transcription/plan_trajectory.h"
#include "lqr/tvlqr.h"
#include "multibody/dynamics.h"
#include "reference/ida_reference.h"

using namespace dircon;
using namespace dircon::nlp;
using namespace dircon::transcription;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

struct Solved {
  multibody::Model model = dircon::testing::pendulumMaximal();
  std::unique_ptr<Transcription> tr;
  SolveResult solve;
};

/// Forward prediction of the pinned body (maximal coordinates) from θ = 0.3
/// at rest under u_k = 0.5 sin(k / 3), N = 20 segments over 1 s.
Solved solvePendulum(Method method) {
  Solved s;
  ModeSpec mode;
  mode.num_knots = 21;
  mode.h = 0.05;
  mode.unilateral = false;
  TranscriptionOptions opt;
  opt.method = method;
  opt.joint_limits = opt.torque_limits = false;
  s.tr = std::make_unique<Transcription>(s.model, std::vector<ModeSpec>{mode}, opt);
  s.tr->addForceRegularization(1e-8);
  const VectorXd x0 = dircon::testing::pendulumMaximalState(0.3, 0.0);
  const auto set = multibody::makeConstraintSet(s.model, {});
  multibody::Data<double> data(s.model);
  for (int k = 0; k < mode.num_knots; ++k) {
    const VectorXd u = VectorXd::Constant(1, 0.5 * std::sin(k / 3.0));
    s.tr->fixInput(0, k, u);
    s.tr->setStateGuess(0, k, x0);
    s.tr->setForceGuess(0, k, multibody::constrainedForwardDynamics(s.model, data, set, x0.head(3), x0.tail(3), u).lambda);
  }
  s.tr->fixState(0, 0, x0);
  IpoptOptions io;
  io.tol = 1e-11;
  io.constr_viol_tol = 1e-12;
  io.bound_relax_factor = 0.0;
  s.solve = solveWithIpopt(s.tr->problem(), io);
  return s;
}

}  // namespace

TEST(PlanTrajectory, DirconSplineThroughKnotsAndCollocationPoints) {
  const Solved s = solvePendulum(Method::kDircon);
  ASSERT_TRUE(isSuccess(s.solve.status)) << s.solve.message;
  const ModeTrajectory T = s.tr->extract(0, s.solve.z);
  const trajectory::Trajectory plan = planTrajectory(*s.tr, s.solve.z);
  ASSERT_EQ(plan.numModes(), 1);
  const trajectory::Mode& M = plan.mode(0);
  EXPECT_EQ(M.state.numBreakpoints(), 41);  // knots and collocation points
  EXPECT_EQ(plan.robot(), s.model.name);
  const auto set = multibody::makeConstraintSet(s.model, {});
  multibody::Data<double> data(s.model);
  double worst_q = 0.0, worst_v = 0.0;
  for (int k = 0; k < 21; ++k) {
    EXPECT_LT((plan.state(T.t(k)) - T.x.col(k)).norm(), 1e-14) << k;
    EXPECT_LT((plan.input(T.t(k)) - T.u.col(k)).norm(), 1e-14) << k;
    EXPECT_LT((M.force.value(T.t(k)) - T.lambda.col(k)).norm(), 1e-14) << k;
    if (k == 20) break;
    const double tc = T.t(k) + 0.5 * T.h;
    EXPECT_LT((plan.state(tc) - T.x_c.col(k)).norm(), 1e-12) << k;
    // Eq. (8): ẋ_s(t_c) = (v_c + J(q_c)ᵀγ̄, f̄(x_c, u_c, λ̄)) at the solution.
    const VectorXd xc = T.x_c.col(k), xdot = plan.mode(0).state.derivative(tc);
    multibody::forwardKinematics(s.model, data, xc.head(3));
    MatrixXd J;
    multibody::constraintKinematics<double>(s.model, data, set, nullptr, &J, nullptr);
    worst_q = std::max(worst_q, (xdot.head(3) - xc.tail(3) - J.transpose() * T.gamma_c.col(k)).norm());
    const VectorXd a = multibody::forwardDynamics(s.model, data, set, xc.head(3), xc.tail(3), plan.input(tc),
                                                  T.lambda_c.col(k));
    worst_v = std::max(worst_v, (xdot.tail(3) - a).norm());
  }
  EXPECT_LT(worst_q, 1e-8);
  EXPECT_LT(worst_v, 1e-8);
}

TEST(PlanTrajectory, IdaReplayFollowsThePlan) {
  const Solved s = solvePendulum(Method::kDircon);
  ASSERT_TRUE(isSuccess(s.solve.status)) << s.solve.message;
  const trajectory::Trajectory plan = planTrajectory(*s.tr, s.solve.z);
  const VectorXd times = VectorXd::LinSpaced(41, 0.0, 1.0);  // knots and collocation points
  const reference::IdaResult r = reference::replayMode(s.model, plan, 0, times);
  ASSERT_TRUE(r.ok()) << r.message;
  double worst = 0.0;
  for (Eigen::Index i = 0; i < times.size(); ++i)
    worst = std::max(worst, (r.x.col(i) - plan.state(times(i))).lpNorm<Eigen::Infinity>());
  std::cout << "max |x_IDA - x_plan| at knots and collocation points: " << worst << "\n";
  EXPECT_LT(worst, 1e-5);  // fourth order, h = 0.05
  EXPECT_GT(worst, 1e-12);  // the plan is a discretisation, not the reference
}

TEST(PlanTrajectory, BackwardEulerHasKnotsOnlyAndAnotherRobotIsRefused) {
  const Solved s = solvePendulum(Method::kBackwardEuler);
  ASSERT_TRUE(isSuccess(s.solve.status)) << s.solve.message;
  const trajectory::Trajectory plan = planTrajectory(*s.tr, s.solve.z);
  EXPECT_EQ(plan.mode(0).state.numBreakpoints(), 21);
  const multibody::Model other = dircon::testing::pendulumMinimal();
  try {
    reference::replayMode(other, plan, 0, VectorXd::Zero(1));
    ADD_FAILURE() << "no ArgumentError";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find("does not belong to model"), std::string::npos) << e.what();
  }
}

TEST(PlanTrajectory, ConstrainedTvlqrRunsAlongADirconPlan) {
  const Solved s = solvePendulum(Method::kDircon);
  ASSERT_TRUE(isSuccess(s.solve.status)) << s.solve.message;
  const trajectory::Trajectory plan = planTrajectory(*s.tr, s.solve.z);
  const lqr::TvlqrSolution sol = lqr::solveConstrainedTvlqr(s.model, plan, 0);
  ASSERT_TRUE(sol.ok()) << sol.message;
  EXPECT_LT(sol.orthonormality_error.maxCoeff(), 1e-7);
  EXPECT_LT(sol.nullspace_error.maxCoeff(), 1e-7);
  // S(0) is positive definite on the 2-dimensional null space of F and
  // annihilates nothing else it should not: S Fᵀ = 0 (S = PᵀS_yP).
  lqr::ModeLinearization lin(s.model, plan, 0);
  Eigen::MatrixXd F;
  lin.manifold(0.0, F);
  const Eigen::MatrixXd S = sol.costToGoMatrix(0.0);
  EXPECT_LT((S * F.transpose()).norm(), 1e-7 * S.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
  EXPECT_GT(eig.eigenvalues()(4), 1e-3 * eig.eigenvalues()(5));  // two positive eigenvalues
  EXPECT_LT(std::abs(eig.eigenvalues()(3)), 1e-7 * eig.eigenvalues()(5));
}
