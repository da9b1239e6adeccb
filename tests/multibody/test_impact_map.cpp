// The impact map of multibody/impact_map.h (paper eq. 16) on every robot
// and contact set of the derivative suites (robot_cases.h, seeds printed):
// its solution satisfies the equations it solves, Λ is the least-norm
// impulse, the map without an external impulse is a projection, its AD
// Jacobian Π_x matches central differences; plus known answers and bad input.
#include <gtest/gtest.h>

#include "common/error.h"
#include "derivative_check.h"
#include "multibody/impact_map.h"
#include "robot_cases.h"

namespace dircon::multibody::testing {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Matrices {
  MatrixXd H, J;
};

Matrices matricesAt(const Model& model, const ConstraintSet& set, const VectorXd& q) {
  Data<double> data(model);
  forwardKinematics(model, data, q);
  Matrices m{massMatrix(model, data), MatrixXd()};
  constraintKinematics<double>(model, data, set, nullptr, &m.J, nullptr);
  return m;
}

/// A pre-impact velocity off the manifold: the sampled states have J v = 0,
/// a touchdown has J v⁻ ≠ 0.
VectorXd approachVelocity(const SampleState& s) {
  return s.v + VectorXd::LinSpaced(s.v.size(), -1.0, 0.7);
}

double scaleOf(const VectorXd& a, const VectorXd& b) {
  return std::max({1.0, a.lpNorm<Eigen::Infinity>(), b.lpNorm<Eigen::Infinity>()});
}

TEST(ImpactMap, SolvesEq16WithTheLeastNormImpulse) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    Data<double> data(model);
    const VectorXd tau = model.B * s.u * 0.01;  // a push, N s
    const VectorXd v_minus = approachVelocity(s);
    const ImpactMapResult<double> r = impactMap(model, data, ns.set, s.q, v_minus, &tau);
    const Matrices m = matricesAt(model, ns.set, s.q);
    ASSERT_EQ(r.v_plus.size(), model.nv());
    ASSERT_EQ(r.impulse.size(), m.J.rows());
    const VectorXd momentum = m.H * (r.v_plus - v_minus) - tau;
    const double scale = scaleOf(m.H * v_minus, tau);
    if (m.J.rows() > 0) {
      EXPECT_LT((m.J * r.v_plus).lpNorm<Eigen::Infinity>(), 1e-10 * scaleOf(v_minus, r.v_plus));
    }
    EXPECT_LT((momentum - m.J.transpose() * r.impulse).lpNorm<Eigen::Infinity>(), 1e-10 * scale);
    // Least norm: Λ = (Jᵀ)⁺ (H Δv − τ), the one in range(J).
    EXPECT_TRUE(matricesAgree("impulse vs least-norm", r.impulse, leastNormSolution(m.J.transpose(), momentum),
                              1e-9));
  });
}

TEST(ImpactMap, WithoutAPushIsAProjection) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    Data<double> data(model);
    const VectorXd v_minus = approachVelocity(s);
    const VectorXd v_plus = impactMap(model, data, ns.set, s.q, v_minus).v_plus;
    const ImpactMapResult<double> again = impactMap(model, data, ns.set, s.q, v_plus);
    EXPECT_TRUE(matricesAgree("Π Π v vs Π v", again.v_plus, v_plus, 1e-10));
    EXPECT_LT(again.impulse.lpNorm<Eigen::Infinity>(), 1e-9 * scaleOf(v_minus, v_plus));
  });
}

TEST(ImpactMap, JacobianMatchesFiniteDifferences) {
  forEveryCase([](const Model& model, const NamedSet& ns, const SampleState& s) {
    const int nq = model.nq(), nv = model.nv();
    VectorXd x(nq + nv);
    x << s.q, approachVelocity(s);
    VectorXd x_plus;
    MatrixXd Pi_x;
    impactMapJacobian(model, ns.set, x, &x_plus, Pi_x);
    Data<double> data(model);
    const ImpactMapResult<double> ref = impactMap(model, data, ns.set, s.q, x.tail(nv));
    EXPECT_EQ((x_plus.head(nq) - s.q).norm(), 0.0);
    EXPECT_TRUE(matricesAgree("v_plus value", x_plus.tail(nv), ref.v_plus, 1e-12));
    bool rank_changed = false;
    const auto reset = [&](const VectorXd& z) {
      const ImpactMapResult<double> r = impactMap(model, data, ns.set, z.head(nq), z.tail(nv));
      rank_changed |= r.rank != ref.rank;
      VectorXd out(nq + nv);
      out << z.head(nq), r.v_plus;
      return out;
    };
    const MatrixXd D = centralDifference(reset, x);
    ASSERT_FALSE(rank_changed) << "rank of J changes within the finite-difference stencil";
    EXPECT_TRUE(matricesAgree("Pi_x", Pi_x, D));
  });
}

Model boxWithLeg() { return loadModel(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml"); }

TEST(ImpactMap, UprightLandingStopsTheBoxWithItsMomentum) {
  // Landing upright on the foot at speed w: v⁺ = 0, Λ_z = M w (the whole
  // vertical momentum), no tangential impulse.
  const Model m = boxWithLeg();
  Data<double> data(m);
  VectorXd q = m.q_home, v = VectorXd::Zero(m.nv());
  const double w = 2.4;
  v(m.jointIndex("base_z")) = -w;
  const ImpactMapResult<double> r = impactMap(m, data, makeConstraintSet(m, {"foot"}), q, v);
  EXPECT_LT(r.v_plus.cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(r.impulse.size(), 2);
  EXPECT_NEAR(r.impulse(1), m.totalMass() * w, 1e-10);
  EXPECT_NEAR(r.impulse(0), 0.0, 1e-10);
}

TEST(ImpactMap, AFreePushAddsTheInverseMassMatrixTimesTheImpulse) {
  const Model m = boxWithLeg();
  Data<double> data(m);
  const VectorXd q = m.q_home, v = VectorXd::LinSpaced(m.nv(), -1.0, 1.0);
  const VectorXd tau = VectorXd::LinSpaced(m.nv(), 2.0, -3.0);
  const ImpactMapResult<double> r = impactMap(m, data, ConstraintSet{}, q, v, &tau);
  const Matrices mm = matricesAt(m, ConstraintSet{}, q);
  EXPECT_TRUE(matricesAgree("v_plus", r.v_plus, VectorXd(v + mm.H.llt().solve(tau)), 1e-12));
  EXPECT_EQ(r.impulse.size(), 0);
}

TEST(ImpactMap, BadSizesAreArgumentErrorsNamingTheArgument) {
  const Model m = boxWithLeg();
  Data<double> data(m);
  const ConstraintSet set = makeConstraintSet(m, {"foot"});
  const VectorXd q = m.q_home, v = VectorXd::Zero(m.nv()), short_v = VectorXd::Zero(m.nv() - 1);
  const auto throwsNaming = [](const auto& call, const std::string& name) {
    try {
      call();
    } catch (const ArgumentError& e) {
      return std::string(e.what()).find(name) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(throwsNaming([&] { impactMap(m, data, set, short_v, v); }, "'q'"));
  EXPECT_TRUE(throwsNaming([&] { impactMap(m, data, set, q, short_v); }, "'v_minus'"));
  EXPECT_TRUE(throwsNaming([&] { impactMap(m, data, set, q, v, &short_v); }, "'tau_ext'"));
  MatrixXd Pi_x;
  EXPECT_TRUE(throwsNaming([&] { impactMapJacobian(m, set, v, nullptr, Pi_x); }, "'x_minus'"));
}

}  // namespace
}  // namespace dircon::multibody::testing
