// Runs Ipopt's first-order derivative checker on every cost and constraint
// kind, at a seeded random point, and fails if it reports any error (Ipopt
// itself only prints and carries on); then its second-order checker on the
// exact Hessian of the Lagrangian (hessian.h) of the same problems.
#include <gtest/gtest.h>

#include "transcription/costs.h"
#include "nlp/ipopt_solver.h"
#include "transcription/transcription.h"
#include "hybrid_systems.h"
#include "nlp_checks.h"
#include "test_systems.h"

using namespace dircon::nlp;
using namespace dircon::transcription;
namespace mb = dircon::multibody;
using dircon::testing::checkDerivatives;
using dircon::testing::randomiseGuess;

namespace {

constexpr unsigned kSeed = 20261213;

class DerivativeChecker : public ::testing::TestWithParam<Method> {};

/// The box with a leg with its hip speed limit raised from 10 to 1000 rad/s:
/// the speed-limit rows (knot bounds, MidpointVelocity at the collocation
/// points) stay in the problem, but Ipopt's checker, which draws its point
/// within point_perturbation_radius (10) of the guess clipped to the bounds,
/// checks at the same point as without them (with ±10 rad/s bounds it moves,
/// and a one-sided difference of an exact 0 in the Baumgarte defect reads
/// 1.1e-4 there, central differences 3e-10).
mb::Model boxWithLegForTheChecker() {
  mb::Model model = dircon::testing::boxWithLeg();
  model.velocity_limit.setConstant(1e3);
  return model;
}

/// Every cost and constraint kind of `method` on the box with a leg (three
/// contacts, both friction models, a free time step, a linear term), at a
/// seeded random guess.
std::unique_ptr<Transcription> everyTermKind(const mb::Model& model, Method method) {
  const ModeSpec mode = dircon::testing::boxWithLegMode();
  TranscriptionOptions opt;
  opt.method = method;
  auto tr = std::make_unique<Transcription>(model, std::vector<ModeSpec>{mode}, opt);
  tr->addEffortCost(Eigen::VectorXd::Ones(model.nu()));
  tr->addAccelerationCost(1e-2);
  tr->addForceRegularization(1e-3);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2 * model.nv());
  A(1, 3) = 2.0;
  tr->problem().addConstraint(std::make_shared<LinearTerm>(A, "linear"), [&] {
    std::vector<int> v;
    for (int i = 0; i < 2 * model.nv(); ++i) v.push_back(tr->layout(0).x[2] + i);
    return v;
  }(), Eigen::VectorXd::Constant(2, -1.0), Eigen::VectorXd::Constant(2, 1.0), "linear");
  randomiseGuess(tr->problem(), kSeed);
  return tr;
}

// Ipopt's checker uses one-sided differences with a fixed relative
// perturbation; on the Atlas-like robots (cond H ~ 1e4, forces ~ 1e3 N) its
// own round-off exceeds any useful tolerance, so it runs here on a small,
// well-conditioned robot that exercises the same term kinds. The Atlas-like
// robots are checked by central differences in test_problem_jacobian.cpp.
TEST_P(DerivativeChecker, EveryTermKind) {
  std::cout << "seed " << kSeed << "\n";
  const mb::Model model = boxWithLegForTheChecker();
  const auto tr = everyTermKind(model, GetParam());
  const SolveResult r = checkDerivatives(tr->problem());
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

// The second-order checker compares eval_h, with obj_factor 1 and each
// multiplier in turn, against one-sided differences of the gradient and of
// the constraint Jacobian rows.
TEST_P(DerivativeChecker, SecondOrderEveryTermKind) {
  std::cout << "seed " << kSeed << "\n";
  const mb::Model model = boxWithLegForTheChecker();
  const auto tr = everyTermKind(model, GetParam());
  const SolveResult r = checkDerivatives(tr->problem(), 1e-7, true);
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

// The hybrid terms: a jump with an impact (impulse map, post-impact ψ,
// friction on Λ), a jump that only releases contacts (flight after the
// landing), terrain guards on a step, clearance and the average-speed bound.
std::unique_ptr<Transcription> hybridTermKinds(const mb::Model& model, Method method) {
  auto modes = dircon::testing::boxDropModes(3);
  modes[1].q_nominal(1) -= 0.1;  // the corners touch down on the step's lower level (below)
  modes[0].clearance["foot"] = 0.05;
  auto hop = modes[0];
  hop.name = "hop";
  modes.push_back(hop);
  TranscriptionOptions opt;
  opt.method = method;
  opt.terrain = mb::Terrain::step(-0.45, -0.1);  // the box lands 0.1 m lower, right of its foot
  auto tr = std::make_unique<Transcription>(model, modes, opt);
  tr->addEffortCost(Eigen::VectorXd::Ones(model.nu()));
  tr->addForceRegularization(1e-3);
  tr->addAverageSpeedBound("base_x", 0.1);
  randomiseGuess(tr->problem(), kSeed + 3);
  return tr;
}

TEST_P(DerivativeChecker, HybridTermKinds) {
  std::cout << "seed " << kSeed + 3 << "\n";
  const mb::Model model = boxWithLegForTheChecker();
  const auto tr = hybridTermKinds(model, GetParam());
  const SolveResult r = checkDerivatives(tr->problem());
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

// The exact Hessian of the same hybrid problems (impact map, terrain gap and
// the impulse regularisation have second derivatives of their own). The
// checker's one-sided differences of the Jacobian need a perturbation of 1e-6
// here: at 1e-7 one backward-Euler entry (flight defect row vs the free h)
// reads 1.4e-4 against an exact 0, which central differences of the
// Jacobian at the same point confirm to 1e-6.
TEST_P(DerivativeChecker, SecondOrderHybridTermKinds) {
  std::cout << "seed " << kSeed + 3 << "\n";
  const mb::Model model = boxWithLegForTheChecker();
  const auto tr = hybridTermKinds(model, GetParam());
  const SolveResult r = checkDerivatives(tr->problem(), 1e-6, true);
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

INSTANTIATE_TEST_SUITE_P(AllMethods, DerivativeChecker,
                         ::testing::Values(Method::kDircon, Method::kNaiveHermiteSimpson, Method::kBackwardEuler,
                                           Method::kBaumgarteHermiteSimpson),
                         [](const auto& info) { return toString(info.param); });

TEST(DerivativeChecker, ThreeDimensionalFrictionCones) {
  // The 3D cone and an N_d = 6 polyhedron, on the force variables directly.
  Problem p;
  p.addVariables("lambda", 3, Eigen::VectorXd::Constant(3, -10), Eigen::VectorXd::Constant(3, 10),
                 Eigen::Vector3d(0.3, -0.2, 1.1));
  auto cone = std::make_shared<FrictionCone>(3, 0.7, FrictionModel::kCone, 4);
  auto poly = std::make_shared<FrictionCone>(3, 0.7, FrictionModel::kPolyhedral, 6);
  const double inf = std::numeric_limits<double>::infinity();
  p.addConstraint(cone, {0, 1, 2}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, inf), "cone");
  p.addConstraint(poly, {0, 1, 2}, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Constant(6, inf), "poly");
  const SolveResult r = checkDerivatives(p);
  EXPECT_EQ(r.derivative_errors, 0) << r.derivative_report;
}

// (and a URDF <mimic> coupling row: two pendulums, q_b = -0.5 q_a + 0.2)
TEST(DerivativeChecker, LoopConstraintsOnFourBarAndMaximalPendulum) {
  const std::string robots = DIRCON_ROBOTS_DIR, patterns = std::string(DIRCON_SOURCE_DIR) + "/tests/multibody/urdf_patterns";
  for (const std::string& file : {robots + "/four_bar/model.yaml", robots + "/pendulum_maximal/model.yaml",
                                  patterns + "/coupled_pendulums.yaml"}) {
    const mb::Model model = mb::loadModel(file);
    const std::string& robot = model.name;
    ModeSpec mode;
    mode.num_knots = 3;
    mode.h = 0.1;
    mode.q_nominal = model.q_home;
    for (Method method : {Method::kDircon, Method::kBaumgarteHermiteSimpson}) {
      TranscriptionOptions opt;
      opt.method = method;
      Transcription tr(model, {mode}, opt);
      if (model.nu() > 0) tr.addEffortCost(Eigen::VectorXd::Ones(model.nu()));
      tr.addAccelerationCost(1e-2);
      randomiseGuess(tr.problem(), kSeed + 2);
      // The four-bar's acceleration cost has large curvature near the random
      // point (f'' ~ 1e4): a smaller one-sided step keeps truncation below tol.
      const SolveResult r = checkDerivatives(tr.problem(), 1e-8);
      EXPECT_EQ(r.derivative_errors, 0) << robot << " " << toString(method) << "\n" << r.derivative_report;
    }
  }
}

/// A term whose Jacobian is deliberately wrong: the checker must catch it,
/// which shows the tests above can fail.
class WrongJacobian : public Term {
 public:
  std::string name() const override { return "wrong"; }
  int rows() const override { return 1; }
  int vars() const override { return 2; }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    value.resize(1);
    value(0) = z(0) * z(0) + std::sin(z(1));
    if (jac) {
      jac->resize(1, 2);
      (*jac)(0, 0) = 2.0 * z(0);
      (*jac)(0, 1) = 1.5 * std::cos(z(1));  // wrong: should be cos(z1)
    }
  }
};

/// A term whose Hessian is deliberately wrong (its Jacobian is right): the
/// second-order checker must catch it.
class WrongHessian : public Term {
 public:
  std::string name() const override { return "wrong_hessian"; }
  int rows() const override { return 1; }
  int vars() const override { return 2; }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    value.resize(1);
    value(0) = z(0) * z(0) * z(1);
    if (jac) {
      jac->resize(1, 2);
      (*jac)(0, 0) = 2.0 * z(0) * z(1);
      (*jac)(0, 1) = z(0) * z(0);
    }
  }
  void hessian(const Eigen::VectorXd& z, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override {
    H.resize(2, 2);
    H << 2.0 * z(1), 1.0 * z(0), 1.0 * z(0), 0.0;  // wrong: the mixed entry is 2 z0
    H *= w(0);
  }
};

TEST(DerivativeChecker, SecondOrderCatchesAWrongHessian) {
  Problem p;
  p.addVariables("z", 2, Eigen::VectorXd::Constant(2, -5), Eigen::VectorXd::Constant(2, 5),
                 Eigen::Vector2d(0.3, 0.4));
  p.addConstraint(std::make_shared<WrongHessian>(), {0, 1}, Eigen::VectorXd::Constant(1, -1),
                  Eigen::VectorXd::Constant(1, 1), "wrong");
  const SolveResult ok = checkDerivatives(p);  // first order only: the Jacobian is right
  EXPECT_EQ(ok.derivative_errors, 0) << ok.derivative_report;
  const SolveResult r = checkDerivatives(p, 1e-7, true);
  EXPECT_GT(r.derivative_errors, 0) << r.derivative_report;
}

TEST(DerivativeChecker, CatchesAWrongJacobian) {
  Problem p;
  p.addVariables("z", 2, Eigen::VectorXd::Constant(2, -5), Eigen::VectorXd::Constant(2, 5),
                 Eigen::Vector2d(0.3, 0.4));
  p.addConstraint(std::make_shared<WrongJacobian>(), {0, 1}, Eigen::VectorXd::Constant(1, -1),
                  Eigen::VectorXd::Constant(1, 1), "wrong");
  const SolveResult r = checkDerivatives(p);
  EXPECT_GT(r.derivative_errors, 0) << r.derivative_report;
}

}  // namespace
