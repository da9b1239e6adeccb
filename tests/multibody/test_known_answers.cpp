// Known closed-form answers for the multibody algorithms.
#include <gtest/gtest.h>

#include "multibody/derivatives.h"

using namespace dircon::multibody;

namespace {
Model pendulum() { return loadModel(std::string(DIRCON_ROBOTS_DIR) + "/pendulum/model.yaml"); }
}  // namespace

TEST(KnownAnswers, PendulumMassMatrixAndGravity) {
  const Model m = pendulum();
  ASSERT_EQ(m.nq(), 1);
  Data<double> d(m);
  Eigen::VectorXd q(1), v(1);
  q << 0.3;
  v << 0.7;
  forwardKinematics(m, d, q, v);
  massMatrix(m, d);
  EXPECT_NEAR(d.H(0, 0), 1.0 + 0.001, 1e-12);
  const Eigen::VectorXd C = biasForces(m, d, q, v);
  // Bob at (-sin q... ) : rotation about +y takes -z to (-sin q, 0, -cos q).
  EXPECT_NEAR(C(0), 9.81 * std::sin(0.3), 1e-12);
  const Eigen::Vector3d p = pointPosition(d, m.contacts[0]);
  EXPECT_NEAR(p.x(), -std::sin(0.3), 1e-12);
  EXPECT_NEAR(p.z(), -std::cos(0.3), 1e-12);
  // Kinetic energy ½ H v².
  EXPECT_NEAR(kineticEnergy(m, d), 0.5 * 1.001 * 0.49, 1e-12);
  // Centripetal acceleration of the bob: |J̇v| = l v² toward the pivot.
  const Eigen::Vector3d a = pointBiasAcceleration(d, m.contacts[0]);
  EXPECT_NEAR(a.norm(), 0.49, 1e-12);
  EXPECT_NEAR(a.dot(p), -0.49, 1e-12);
}

TEST(KnownAnswers, PendulumForwardDynamicsDerivative) {
  const Model m = pendulum();
  DerivativeWorkspace ws(m);
  Eigen::VectorXd q(1), v(1), u(1), lam(0);
  q << 0.3;
  v << 0.7;
  u << 0.5;
  ForwardDynamicsDerivatives out;
  forwardDynamicsDerivatives(m, ws, ConstraintSet{}, q, v, u, lam, out);
  EXPECT_NEAR(out.vdot(0), (0.5 - 9.81 * std::sin(0.3)) / 1.001, 1e-12);
  EXPECT_NEAR(out.dvdot_dq(0, 0), -9.81 * std::cos(0.3) / 1.001, 1e-12);
  EXPECT_NEAR(out.dvdot_du(0, 0), 1.0 / 1.001, 1e-12);
}
