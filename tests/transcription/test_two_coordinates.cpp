// Known answers from coordinate invariance (issue: DIRCON correctness): a
// minimum-effort pendulum swing-up (hanging at rest to upright at rest in
// T = 2 s, cost ∫u² dt) posed in minimal coordinates and in maximal
// coordinates (a free planar body pinned by a loop). The two NLPs discretise
// one continuous problem, so their optimal costs converge to one value; and
// the plans the post-solve manifold check must reject are rejected.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "common/error.h"
#include "transcription/manifold_check.h"
#include "transcription/transcription.h"
#include "multibody/dynamics.h"
#include "swing_up.h"
#include "test_systems.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;
using Eigen::VectorXd;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kPendulumArm() { return dircon::testing::kPendulumArm; }

using dircon::testing::SwingUp;
using dircon::testing::swingUp;

}  // namespace

TEST(TwoCoordinates, SwingUpCostsConvergeToOneValue) {
  const mb::Model minimal = dircon::testing::pendulumMinimal();
  const mb::Model maximal = dircon::testing::pendulumMaximal();
  const std::vector<int> Ns = {10, 20, 40};
  std::vector<double> c_min, c_max, gap;
  for (int N : Ns) {
    const SwingUp a = swingUp(minimal, false, N, Method::kDircon);
    const SwingUp b = swingUp(maximal, true, N, Method::kDircon);
    ASSERT_TRUE(isSuccess(a.solve.status)) << "minimal N=" << N << ": " << a.solve.message;
    ASSERT_TRUE(isSuccess(b.solve.status)) << "maximal N=" << N << ": " << b.solve.message;
    c_min.push_back(a.solve.cost);
    c_max.push_back(b.solve.cost);
    gap.push_back(std::abs(a.solve.cost - b.solve.cost));
    std::cout << "N=" << N << " cost minimal " << a.solve.cost << " (" << a.solve.iterations << " it), maximal "
              << b.solve.cost << " (" << b.solve.iterations << " it, " << toString(b.solve.status) << "), gap " << gap.back() << "\n  maximal check: "
              << b.check.summary() << "\n";
    // The torques of the two plans agree (to the discretisation error).
    const double u_scale = a.traj.u.cwiseAbs().maxCoeff();
    EXPECT_LT((a.traj.u - b.traj.u).cwiseAbs().maxCoeff(), 0.05 * u_scale) << "N=" << N;
  }
  for (size_t i = 0; i + 1 < Ns.size(); ++i) {
    const double order = std::log2(gap[i] / gap[i + 1]);
    std::cout << "gap order " << Ns[i] << "->" << Ns[i + 1] << ": " << order << "\n";
    EXPECT_GE(order, 3.5);
  }
  // Simpson quadrature of the effort under first-order hold: the cost itself
  // converges at fourth order (Richardson ratio of successive differences).
  for (const auto* c : {&c_min, &c_max}) {
    const double order = std::log2(((*c)[0] - (*c)[1]) / ((*c)[1] - (*c)[2]));
    std::cout << "cost order: " << order << "\n";
    EXPECT_GE(order, 3.5);
  }
}

TEST(TwoCoordinates, ExactHessianSolvesTheMaximalSwingUp) {
  // Ipopt on the exact Hessian of the Lagrangian (nlp/hessian.h) reaches
  // Solve_Succeeded (not only the acceptable level) at the optimum L-BFGS
  // finds, in fewer iterations (README: 15 against 57 at N = 10).
  const mb::Model maximal = dircon::testing::pendulumMaximal();
  IpoptOptions exact = dircon::testing::swingUpIpoptOptions();
  exact.hessian_approximation = "exact";
  const SwingUp e = swingUp(maximal, true, 10, Method::kDircon, -1, exact);
  const SwingUp l = swingUp(maximal, true, 10, Method::kDircon);
  std::cout << "exact: " << e.solve.iterations << " it, cost " << e.solve.cost << "; L-BFGS: " << l.solve.iterations
            << " it, cost " << l.solve.cost << "\n";
  ASSERT_EQ(e.solve.status, SolverStatus::kSolved) << e.solve.message;
  ASSERT_TRUE(isSuccess(l.solve.status)) << l.solve.message;
  EXPECT_NEAR(e.solve.cost, l.solve.cost, 1e-7 * l.solve.cost);
  EXPECT_LT((e.traj.u - l.traj.u).cwiseAbs().maxCoeff(), 1e-4 * l.traj.u.cwiseAbs().maxCoeff());
}

namespace {

/// A plan that jumps from hanging to upright within one segment, every knot
/// at rest on the manifold with the constrained-dynamics force, so that every
/// knot row holds: the path between knots 1 and 2 passes through the pivot
/// (the collocation point of DIRCON, the chord midpoint of backward Euler).
Eigen::VectorXd jumpPlan(Transcription& t, const mb::Model& model, int K, int jump) {
  const auto set = mb::makeConstraintSet(model, {});
  mb::Data<double> data(model);
  for (int k = 0; k < K; ++k) {
    const VectorXd x = dircon::testing::pendulumMaximalState(k <= jump ? 0.0 : kPi, 0.0);
    t.setStateGuess(0, k, x);
    t.setInputGuess(0, k, VectorXd::Zero(1));
    t.setForceGuess(0, k,
                    mb::constrainedForwardDynamics(model, data, set, x.head(3), x.tail(3), VectorXd::Zero(1)).lambda);
  }
  return t.problem().initialGuess();
}

ModeSpec restMode(int K) {
  ModeSpec m;
  m.num_knots = K;
  m.h = 0.1;
  return m;
}

}  // namespace

TEST(ManifoldCheck, ZeroIndependentRowsIsRefused) {
  // The robots' pendulum_maximal at q = 0 has its bob on the pivot: J = 0.
  const mb::Model model = mb::loadModel(std::string(DIRCON_SOURCE_DIR) + "/robots/pendulum_maximal/model.yaml");
  ModeSpec m = restMode(5);
  m.name = "hang";
  m.q_nominal = VectorXd::Zero(model.nq());
  try {
    Transcription tr(model, {m}, {});
    FAIL() << "a mode whose rows are chosen where J has rank 0 was accepted";
  } catch (const dircon::ArgumentError& e) {
    const std::string msg = e.what();
    std::cout << msg << "\n";
    EXPECT_NE(msg.find("mode 'hang'"), std::string::npos);
    EXPECT_NE(msg.find("rod"), std::string::npos);  // names the loop
    EXPECT_NE(msg.find("rank 0"), std::string::npos);
  }
  // The default (the home pose) has the full rank and builds.
  m.q_nominal.resize(0);
  EXPECT_NO_THROW(Transcription(model, {m}, {}));
}

TEST(ManifoldCheck, KnotRowsOffTheManifoldAreCaught) {
  const mb::Model model = dircon::testing::pendulumMaximal();
  Transcription tr(model, {restMode(5)}, {});
  VectorXd z = jumpPlan(tr, model, 5, 4);  // at rest, hanging: every row holds
  ManifoldCheck c = checkManifold(tr, z);
  EXPECT_LT(c.knot_residual, 1e-12) << c.summary();
  EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kSolved);
  // Knot 3 moved 1 mm along x: the pin's x row is violated by 1e-3.
  z(tr.layout(0).x[3]) += 1e-3;
  c = checkManifold(tr, z);
  EXPECT_NEAR(c.knot_residual, 1e-3, 1e-9) << c.summary();
  EXPECT_NE(c.knot_worst.find("knot 3"), std::string::npos) << c.knot_worst;
  EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kConstraintViolated);
  EXPECT_EQ(applyCheck(SolverStatus::kSolvedToAcceptableLevel, c), SolverStatus::kConstraintViolated);
  EXPECT_EQ(applyCheck(SolverStatus::kMaxIterations, c), SolverStatus::kMaxIterations);  // failures stay failures
}

TEST(ManifoldCheck, PlansThroughThePivotAreRejected) {
  const mb::Model model = dircon::testing::pendulumMaximal();
  for (Method method : {Method::kDircon, Method::kBackwardEuler}) {
    TranscriptionOptions opt;
    opt.method = method;
    Transcription tr(model, {restMode(5)}, opt);
    const ManifoldCheck c = checkManifold(tr, jumpPlan(tr, model, 5, 1));
    std::cout << toString(method) << ": " << c.summary() << "\n";
    EXPECT_LT(c.knot_residual, 1e-12);                        // every knot row holds ...
    EXPECT_NEAR(c.colloc_residual, kPendulumArm(), 1e-9);     // ... but the path crosses the pivot
    EXPECT_NE(c.colloc_worst.find("segment 1"), std::string::npos) << c.colloc_worst;
    EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kOffManifoldBetweenKnots);
  }
}

TEST(ManifoldCheck, LargeVelocityCorrectionIsRejected) {
  const mb::Model model = dircon::testing::pendulumMaximal();
  Transcription tr(model, {restMode(5)}, {});
  VectorXd z = jumpPlan(tr, model, 5, 4);
  z(tr.layout(0).gamma_c[2]) = 4e5;  // γ̄ of segment 2
  const ManifoldCheck c = checkManifold(tr, z);
  EXPECT_GT(c.gamma_velocity_ratio, 1e5) << c.summary();
  EXPECT_EQ(applyCheck(SolverStatus::kSolved, c), SolverStatus::kOffManifoldBetweenKnots);
}

TEST(ManifoldCheck, SwingUpsFromALineAndFromAJumpPassTheCheck) {
  // Backward Euler on the maximal swing-up: whatever Ipopt returns, a plan
  // labelled solved keeps its chord midpoints near the manifold.
  const mb::Model model = dircon::testing::pendulumMaximal();
  const SwingUp be = swingUp(model, true, 20, Method::kBackwardEuler);
  std::cout << "backward Euler: " << toString(be.solve.status) << ", cost " << be.solve.cost << ", "
            << be.check.summary() << "\n";
  if (isSuccess(be.solve.status)) {
    EXPECT_LE(be.check.colloc_residual, be.check.colloc_bound);
  }
  // Seeded with the jump itself, both transcriptions leave it for a real swing-up.
  const SwingUp line = swingUp(model, true, 20, Method::kDircon);
  for (Method method : {Method::kBackwardEuler, Method::kDircon}) {
    const SwingUp jump = swingUp(model, true, 20, method, 10);
    std::cout << toString(method) << " from the jump guess: " << toString(jump.solve.status) << ", cost "
              << jump.solve.cost << " (" << jump.solve.iterations << " it), " << jump.check.summary() << "\n";
    if (isSuccess(jump.solve.status)) {
      EXPECT_LE(jump.check.colloc_residual, jump.check.colloc_bound);
    }
    if (method == Method::kDircon) {
      ASSERT_TRUE(isSuccess(jump.solve.status)) << jump.solve.message;
      EXPECT_NEAR(jump.solve.cost, line.solve.cost, 1e-6 * line.solve.cost);
    }
  }
}

TEST(TwoCoordinates, TorqueLimitedMaximalSwingUpsMeetTheirConstraintsWithTheDefaultOptions) {
  // Issue 23: with Ipopt's bound_relax_factor 1e-8 Ipopt solves the six
  // torque-limited maximal-coordinate swing-ups below (limits 0.8 and 0.9 of
  // the free plan's peak |u|, N = 10, 20, 40), but its final projection of u
  // onto |u| ≤ τ_max moves the active inputs by ~1e-8, and the θ̇ defect
  // row (∂/∂u ~ h/I) is left violated by 4.2e-7 … 8.5e-7 although
  // constr_viol_tol is 1e-10; with 0 (the project default since, see
  // src/transcription/README.md) the violation is 2e-14 … 1e-13 at the same costs.
  mb::Model model = dircon::testing::pendulumMaximal();
  const SwingUp free = swingUp(model, true, 20, Method::kDircon);
  ASSERT_TRUE(isSuccess(free.solve.status)) << free.solve.message;
  const double peak = free.traj.u.cwiseAbs().maxCoeff();
  std::cout << "free swing-up: cost " << free.solve.cost << ", peak |u| " << peak << "\n";
  for (double fraction : {0.8, 0.9}) {
    for (int N : {10, 20, 40}) {
      model.torque_limit(0) = fraction * peak;
      const SwingUp s = swingUp(model, true, N, Method::kDircon);
      std::cout << "limit " << fraction << " x peak, N = " << N << ": " << toString(s.solve.status) << ", cost "
                << s.solve.cost << " (" << s.solve.iterations << " it), max violation " << s.solve.max_violation
                << " at " << s.solve.worst_constraint << "; " << s.check.summary() << "\n";
      SCOPED_TRACE("limit " + std::to_string(fraction) + " x peak, N = " + std::to_string(N));
      ASSERT_TRUE(isSuccess(s.solve.status)) << s.solve.message;
      EXPECT_GE(s.traj.u.cwiseAbs().maxCoeff(), model.torque_limit(0) * (1 - 1e-9));  // the limit is active
      EXPECT_LE(s.traj.u.cwiseAbs().maxCoeff(), model.torque_limit(0));               // and held exactly
      EXPECT_LE(s.solve.max_violation, 1e-9);  // Ipopt was asked for 1e-10
      EXPECT_LE(s.check.knot_residual, 1e-9);
    }
  }
}

