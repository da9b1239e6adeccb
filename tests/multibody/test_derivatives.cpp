// Exact derivatives of the dynamics against central finite differences of the
// double-valued functions, on every robot under DIRCON_ROBOTS_DIR at seeded
// random states, for several active sets per robot (including rank-deficient
// ones). Tolerance: |A − F| ≤ 1e-6 · max(1, max|F|) entrywise, with steps
// h_j = 1e-6 · max(1, |z_j|) (see derivative_check.h).
#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <type_traits>

#include "derivative_check.h"
#include "multibody/derivatives.h"
#include "robot_cases.h"

using namespace dircon::multibody;
using namespace dircon::multibody::testing;


TEST(Derivatives, ForwardDynamicsMatchesFiniteDifferences) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    DerivativeWorkspace ws(model);
    ForwardDynamicsDerivatives out;
    forwardDynamicsDerivatives(model, ws, ns.set, s.q, s.v, s.u, s.lambda, out);
    Data<double> d(model);
    const Eigen::VectorXd vdot = forwardDynamics(model, d, ns.set, s.q, s.v, s.u, s.lambda);
    EXPECT_TRUE(matricesAgree("vdot value", out.vdot, vdot, 1e-12));
    auto fdOf = [&](auto&& fbar, const Eigen::VectorXd& z) { return centralDifference(fbar, z); };
    EXPECT_TRUE(matricesAgree("dvdot/dq", out.dvdot_dq, fdOf([&](const Eigen::VectorXd& q) {
      return Eigen::VectorXd(forwardDynamics(model, d, ns.set, q, s.v, s.u, s.lambda));
    }, s.q)));
    EXPECT_TRUE(matricesAgree("dvdot/dv", out.dvdot_dv, fdOf([&](const Eigen::VectorXd& v) {
      return Eigen::VectorXd(forwardDynamics(model, d, ns.set, s.q, v, s.u, s.lambda));
    }, s.v)));
    EXPECT_TRUE(matricesAgree("dvdot/du", out.dvdot_du, fdOf([&](const Eigen::VectorXd& u) {
      return Eigen::VectorXd(forwardDynamics(model, d, ns.set, s.q, s.v, u, s.lambda));
    }, s.u)));
    EXPECT_TRUE(matricesAgree("dvdot/dlambda", out.dvdot_dlambda, fdOf([&](const Eigen::VectorXd& lam) {
      return Eigen::VectorXd(forwardDynamics(model, d, ns.set, s.q, s.v, s.u, lam));
    }, s.lambda)));
  });
}

TEST(Derivatives, ConstrainedDynamicsMatchesFiniteDifferences) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    const int n = model.nv(), m = model.nu();
    DerivativeWorkspace ws(model);
    ConstrainedDynamicsDerivatives out;
    constrainedForwardDynamicsDerivatives(model, ws, ns.set, s.q, s.v, s.u, out);
    Data<double> d(model);
    const auto ref = constrainedForwardDynamics(model, d, ns.set, s.q, s.v, s.u);
    EXPECT_EQ(out.rank, ref.rank);
    EXPECT_TRUE(matricesAgree("vdot value", out.vdot, ref.vdot, 1e-10));
    EXPECT_TRUE(matricesAgree("lambda value", out.lambda, ref.lambda, 1e-10));
    // g(z) = [v̇; λ](q, v, u); every perturbed state must keep the rank, or the
    // least-norm λ is not differentiable there and the comparison is void.
    bool rank_changed = false;
    auto g = [&](const Eigen::VectorXd& z) {
      const auto r = constrainedForwardDynamics(model, d, ns.set, z.head(n), z.segment(n, n), z.tail(m));
      rank_changed |= r.rank != ref.rank;
      Eigen::VectorXd y(r.vdot.size() + r.lambda.size());
      y << r.vdot, r.lambda;
      return y;
    };
    Eigen::VectorXd z(2 * n + m);
    z << s.q, s.v, s.u;
    const Eigen::MatrixXd D = centralDifference(g, z);
    ASSERT_FALSE(rank_changed) << "rank of J changes within the finite-difference stencil";
    const int dl = static_cast<int>(ref.lambda.size());
    EXPECT_TRUE(matricesAgree("dvdot/dq", out.dvdot_dq, D.block(0, 0, n, n)));
    EXPECT_TRUE(matricesAgree("dvdot/dv", out.dvdot_dv, D.block(0, n, n, n)));
    EXPECT_TRUE(matricesAgree("dvdot/du", out.dvdot_du, D.block(0, 2 * n, n, m)));
    EXPECT_TRUE(matricesAgree("dlambda/dq", out.dlambda_dq, D.block(n, 0, dl, n)));
    EXPECT_TRUE(matricesAgree("dlambda/dv", out.dlambda_dv, D.block(n, n, dl, n)));
    EXPECT_TRUE(matricesAgree("dlambda/du", out.dlambda_du, D.block(n, 2 * n, dl, m)));
  });
}

// Autodiff straight through the templated dynamics (as the dircon terms'
// eval<AD>, the IDA stepper's autodiff Jacobian and the jump linearisation
// use it) at rest, where values are exactly 0 but derivatives are not:
// before multibody::solveVector, Eigen's vector triangular solve skipped
// such entries and dropped their derivatives (acrobot at rest: dv̇/dq off
// by the mass matrix).
TEST(Derivatives, AutodiffThroughTheDynamicsAtRestMatchesFiniteDifferences) {
  forEveryRestCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    const int n = model.nv(), m = model.nu(), d = static_cast<int>(s.lambda.size());
    Eigen::VectorXd z(2 * n + m + d);
    z << s.q, s.v, s.u, s.lambda;
    const auto fd = [&](const auto& zz) {  // [v̇ (eq. 2, given λ); v̇, λ (eq. 5 solved)]
      using S = typename std::decay_t<decltype(zz)>::Scalar;
      Data<S> data(model);
      const VecX<S> q = zz.head(n), v = zz.segment(n, n), u = zz.segment(2 * n, m), lam = zz.tail(d);
      const VecX<S> a = forwardDynamics(model, data, ns.set, q, v, u, lam);
      const auto c = constrainedForwardDynamics(model, data, ns.set, q, v, u);
      VecX<S> y(2 * n + c.lambda.size());
      y << a, c.vdot, c.lambda;
      return y;
    };
    const Eigen::MatrixXd A = autodiffJacobian(fd, z);
    const Eigen::MatrixXd D = centralDifference([&](const Eigen::VectorXd& zz) { return Eigen::VectorXd(fd(zz)); }, z);
    EXPECT_TRUE(matricesAgree("d[vdot, vdot_c, lambda_c]/d[q, v, u, lambda] by autodiff", A, D));
  });
}

// The rank-deficient sets named in contactSets() really are rank-deficient,
// so the least-norm λ path is what the comparison above exercised.
TEST(Derivatives, RankDeficientSetsAreExercised) {
  const std::map<std::string, std::pair<int, int>> expected = {  // robot -> (rows, rank) with all contacts
      {"planar_biped", {8, 6}}, {"biped3d", {24, 12}}};
  for (const auto& file : robotModelFiles()) {
    const auto it = expected.find(robotName(file));
    if (it == expected.end()) continue;
    const Model model = loadModel(file);
    const NamedSet all = contactSets(model).back();
    std::mt19937 rng(caseSeed(it->first + "/rank"));
    const SampleState s = sampleState(model, all.set, rng);
    Data<double> d(model);
    const auto r = constrainedForwardDynamics(model, d, all.set, s.q, s.v, s.u);
    EXPECT_EQ(r.lambda.size(), it->second.first) << it->first;
    EXPECT_EQ(r.rank, it->second.second) << it->first;
  }
}

// The comparison must be able to fail: a derivative with one perturbed
// column, or of the wrong shape, is reported, naming the entry.
TEST(Derivatives, ComparisonReportsPerturbedColumn) {
  const Model model = loadModel(std::string(DIRCON_ROBOTS_DIR) + "/pendulum/model.yaml");
  std::mt19937 rng(kBaseSeed);
  RecordProperty("seed", std::to_string(kBaseSeed));
  const ConstraintSet none{};
  const SampleState s = sampleState(model, none, rng);
  DerivativeWorkspace ws(model);
  ForwardDynamicsDerivatives out;
  forwardDynamicsDerivatives(model, ws, none, s.q, s.v, s.u, s.lambda, out);
  Data<double> d(model);
  const Eigen::MatrixXd fd = centralDifference([&](const Eigen::VectorXd& q) {
    return Eigen::VectorXd(forwardDynamics(model, d, none, q, s.v, s.u, s.lambda));
  }, s.q);
  ASSERT_TRUE(matricesAgree("dvdot/dq", out.dvdot_dq, fd));

  Eigen::MatrixXd wrong = out.dvdot_dq;
  const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
  wrong.col(0).array() += 1e-4 * scale;  // 100x the tolerance
  const auto r = matricesAgree("dvdot/dq", wrong, fd);
  EXPECT_FALSE(r);
  EXPECT_NE(std::string(r.message()).find("entry (0, 0)"), std::string::npos) << r.message();
  EXPECT_FALSE(matricesAgree("dvdot/dq", Eigen::MatrixXd(out.dvdot_dq.rows(), 2), fd));
}

// The finite-difference helper itself, on a function with a known Jacobian.
TEST(Derivatives, CentralDifferenceOfKnownFunction) {
  Eigen::VectorXd z(2);
  z << 0.4, -2.5;
  const Eigen::MatrixXd D = centralDifference([](const Eigen::VectorXd& x) {
    Eigen::VectorXd y(2);
    y << std::sin(x(0)) * x(1), x(1) * x(1);
    return y;
  }, z);
  Eigen::MatrixXd exact(2, 2);
  exact << std::cos(0.4) * -2.5, std::sin(0.4), 0.0, -5.0;
  EXPECT_TRUE(matricesAgree("known", D, exact, 1e-9));
}
