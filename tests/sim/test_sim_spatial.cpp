// Spatial contact in the simulator (issue 19), closed-form answers on a
// rigid box (sim_systems.h): a flat landing on four corners (v⁺ = 0 with
// sticking; the redundant corners' impulses are the least-norm ones and give
// the net wrench), a landing on one corner and on one edge (momentum about
// the contact), sliding impacts and sliding on a slope with the Coulomb cone.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include <Eigen/Dense>

#include "multibody/dynamics.h"
#include "sim/simulator.h"
#include "sim_systems.h"

using namespace dircon;
using namespace dircon::sim;
using multibody::Model;

namespace {

const double kG = 9.81;

void report(const std::string& key, double value) {
  std::cout << "[measured] " << key << " = " << value << std::endl;
  ::testing::Test::RecordProperty(key, std::to_string(value));
}

Eigen::Matrix3d skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return S;
}

/// The box at orientation (roll, pitch) resting with its lowest corner on z = 0.
Eigen::VectorXd boxTouching(const Model& m, double roll, double pitch) {
  multibody::Data<double> data(m);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  q(3) = roll;
  q(4) = pitch;
  multibody::forwardKinematics(m, data, q);
  double lowest = INFINITY;
  for (const auto& c : m.contacts) lowest = std::min(lowest, multibody::pointPosition(data, c).z());
  q(2) = -lowest;
  return q;
}

/// Body angular velocity ω_W and COM velocity of the box at (q, v).
std::pair<Eigen::Vector3d, Eigen::Vector3d> boxTwist(const Model& m, const Eigen::VectorXd& q,
                                                     const Eigen::VectorXd& v) {
  multibody::Data<double> data(m);
  multibody::forwardKinematics(m, data, q, v);
  const int b = m.bodyIndex("box");
  const Eigen::Vector3d w = data.V_W[b].head<3>();
  return {w, multibody::pointVelocity<double>(data.V_W[b], data.p_WB[b])};
}

ImpactResult impact(const Model& m, const Eigen::VectorXd& q, const Eigen::VectorXd& v, double mu) {
  multibody::Data<double> data(m);
  ContactOptions o;
  o.mu = mu;
  return solveImpact(m, data, o, q, v, Eigen::VectorXd::Zero(m.nv()));
}

/// Sticking impact at the single point P of a free rigid body: with r = p_P - p_G,
/// the impulse Π that stops P solves K Π = -v_P⁻, K = I/m - [r]× I_W⁻¹ [r]×
/// (linear momentum and angular momentum about P conserved).
Eigen::Vector3d pointStickImpulse(double mass, const Eigen::Matrix3d& I_W, const Eigen::Vector3d& r,
                                  const Eigen::Vector3d& vP_minus) {
  const Eigen::Matrix3d K = Eigen::Matrix3d::Identity() / mass - skew(r) * I_W.inverse() * skew(r);
  return -K.ldlt().solve(vP_minus);
}

}  // namespace

// Flat on four corners, falling with a horizontal drift and a small spin: the
// four bottom corners stick and the box stops dead (v⁺ = 0, six velocities
// against rank(G) = 6 of 12 rows). The corner impulses sum to the momentum
// change (-m v_G⁻) and their moment about the COM to -I ω⁻; among the
// distributions doing that (a 6-dimensional family) the simulator takes the
// least-norm one (src/sim/README.md): Π lies in the row space of W.
TEST(SpatialContact, BoxLandingFlatOnFourCornersStopsWithLeastNormImpulses) {
  const test::BoxSpec spec;
  const Model m = test::box(spec);
  const Eigen::VectorXd q = boxTouching(m, 0.0, 0.0);
  Eigen::VectorXd v(6);
  v << 0.3, -0.2, -1.5, 0.1, -0.2, 0.3;  // at zero angles the RPY rates are ω_W
  const ImpactResult r = impact(m, q, v, 1.0);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LT(r.v_plus.lpNorm<Eigen::Infinity>(), 1e-12);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(r.mode[c].state, ContactState::kStick) << m.contacts[c].name;
  for (int c = 4; c < 8; ++c) EXPECT_EQ(r.mode[c].state, ContactState::kOff) << m.contacts[c].name;
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  Eigen::VectorXd stacked(12);
  for (int c = 0; c < 4; ++c) {
    force += r.impulse_W[c];
    moment += m.contacts[c].p_BC.cross(r.impulse_W[c]);  // body = world axes here, COM at q.head(3)
    stacked.segment<3>(3 * c) = r.impulse_W[c];
  }
  EXPECT_LT((force + spec.mass * v.head<3>()).norm(), 1e-10);
  EXPECT_LT((moment + test::boxInertia(spec) * v.tail<3>()).norm(), 1e-10);
  // Least norm: Π = W y for some y (W the 12 x 6 corner Jacobian rows).
  multibody::Data<double> data(m);
  multibody::forwardKinematics(m, data, q);
  Eigen::MatrixXd W(12, 6);
  for (int c = 0; c < 4; ++c) {
    Eigen::Matrix3Xd J(3, 6);
    multibody::pointJacobian(m, data, m.contacts[c], J);
    W.middleRows<3>(3 * c) = J;
  }
  const Eigen::VectorXd in_row_space = W * W.completeOrthogonalDecomposition().solve(stacked);
  report("box_flat_impulse_off_row_space", (stacked - in_row_space).norm());
  EXPECT_LT((stacked - in_row_space).norm(), 1e-10 * stacked.norm());
  // The plain vertical drop: by symmetry each corner takes a quarter.
  Eigen::VectorXd v_down = Eigen::VectorXd::Zero(6);
  v_down(2) = -1.0;
  const ImpactResult d = impact(m, q, v_down, 1.0);
  ASSERT_TRUE(d.ok) << d.message;
  for (int c = 0; c < 4; ++c) EXPECT_LT((d.impulse_W[c] - Eigen::Vector3d(0, 0, spec.mass / 4)).norm(), 1e-12);
}

// One corner: the box tilted in roll and pitch, translating, hits with its
// lowest corner, which sticks (μ = 2): the impulse of pointStickImpulse, the
// COM velocity v_G⁻ + Π / m, ω⁺ = I_W⁻¹ (r × Π) with r from the COM to the
// corner, and the corner at rest.
TEST(SpatialContact, BoxLandingOnOneCornerConservesMomentumAboutIt) {
  const test::BoxSpec spec;
  const Model m = test::box(spec);
  const Eigen::VectorXd q = boxTouching(m, 0.3, 0.2);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  v.head<3>() << 0.3, -0.1, -1.0;
  const ImpactResult r = impact(m, q, v, 2.0);
  ASSERT_TRUE(r.ok) << r.message;
  multibody::Data<double> data(m);
  const auto ps = pointStates(m, data, ContactOptions{}, q, v);
  int corner = -1, touching = 0;
  for (int c = 0; c < 8; ++c)
    if (ps[c].gap <= 1e-7) corner = c, ++touching;
  ASSERT_EQ(touching, 1);
  EXPECT_EQ(r.mode[corner].state, ContactState::kStick);
  const Eigen::Matrix3d R = data.R_WB[m.bodyIndex("box")];
  const Eigen::Matrix3d I_W = R * test::boxInertia(spec) * R.transpose();
  const Eigen::Vector3d r_GP = ps[corner].p_W - q.head<3>();
  const Eigen::Vector3d P = pointStickImpulse(spec.mass, I_W, r_GP, ps[corner].v_W);
  const auto [w_plus, vG_plus] = boxTwist(m, q, r.v_plus);
  report("box_corner_omega_plus_norm", w_plus.norm());
  EXPECT_LT((r.impulse_W[corner] - P).norm(), 1e-10);
  EXPECT_LT((vG_plus - (v.head<3>() + P / spec.mass)).norm(), 1e-10);
  EXPECT_LT((w_plus - I_W.inverse() * r_GP.cross(P)).norm(), 1e-10);
  EXPECT_LT((vG_plus + w_plus.cross(r_GP)).norm(), 1e-10) << "the corner moves after the impact";
  EXPECT_GT(w_plus.norm(), 0.5);
}

// One edge: the box rolled about x lands on its lower long edge moving in the
// y-z plane. It pivots about the edge: ω⁺ = ω⁺ e_x with angular momentum
// about the edge conserved, ω⁺ = m (r × v_G⁻)_x / (I_xx + m (r_y² + r_z²)),
// r from the edge to the COM, and v_G⁺ = ω⁺ e_x × r. The edge's two corners
// have 6 rows of rank 5; the along-edge split is least-norm (zero here).
TEST(SpatialContact, BoxLandingOnOneEdgePivotsAboutIt) {
  const test::BoxSpec spec;
  const Model m = test::box(spec);
  const double roll = 0.35;
  const Eigen::VectorXd q = boxTouching(m, roll, 0.0);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  v.head<3>() << 0.0, 0.4, -1.2;
  const ImpactResult r = impact(m, q, v, 2.0);
  ASSERT_TRUE(r.ok) << r.message;
  multibody::Data<double> data(m);
  const auto ps = pointStates(m, data, ContactOptions{}, q, v);
  std::vector<int> edge;
  for (int c = 0; c < 8; ++c)
    if (ps[c].gap <= 1e-7) edge.push_back(c);
  ASSERT_EQ(edge.size(), 2u);
  const Eigen::Vector3d p_E = 0.5 * (ps[edge[0]].p_W + ps[edge[1]].p_W);
  const Eigen::Vector3d r_EG = q.head<3>() - p_E;
  EXPECT_NEAR(r_EG.x(), 0.0, 1e-12);
  const double Ixx = test::boxInertia(spec)(0, 0);
  const double w = spec.mass * r_EG.cross(v.head<3>()).x() / (Ixx + spec.mass * r_EG.squaredNorm());
  const auto [w_plus, vG_plus] = boxTwist(m, q, r.v_plus);
  report("box_edge_omega_plus", w_plus.x());
  EXPECT_NEAR(w_plus.x(), w, 1e-10);
  EXPECT_LT(w_plus.tail<2>().norm(), 1e-10);
  EXPECT_LT((vG_plus - Eigen::Vector3d(w, 0, 0).cross(r_EG)).norm(), 1e-10);
  for (int c : edge) {
    EXPECT_EQ(r.mode[c].state, ContactState::kStick) << m.contacts[c].name;
    EXPECT_NEAR(r.impulse_W[c].x(), 0.0, 1e-10) << "least-norm along-edge split";
  }
  EXPECT_LT((r.impulse_W[edge[0]] - r.impulse_W[edge[1]]).norm(), 1e-10);
}

// One corner sliding (μ = 0.2): the impulse is on the cone boundary and
// opposes the post-impact slip, Π = Π_n (e_z - μ e) with e = v_t⁺ / ‖v_t⁺‖,
// v⁺_P = v⁻_P + K Π and v⁺_n = 0. The tilted box's K couples the axes, so
// e differs from the pre-impact slip direction: the simulator iterates it to
// the fixed point (contact.h); the first guess alone is inconsistent.
TEST(SpatialContact, BoxSlidingOnOneCornerImpulseOpposesThePostImpactSlip) {
  const test::BoxSpec spec;
  const Model m = test::box(spec);
  const Eigen::VectorXd q = boxTouching(m, 0.3, 0.2);
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  v.head<3>() << 0.8, 0.5, -1.0;
  const double mu = 0.2;
  const ImpactResult r = impact(m, q, v, mu);
  ASSERT_TRUE(r.ok) << r.message;
  multibody::Data<double> data(m);
  const auto ps = pointStates(m, data, ContactOptions{}, q, v);
  int corner = -1;
  for (int c = 0; c < 8; ++c)
    if (ps[c].gap <= 1e-7) corner = c;
  ASSERT_EQ(r.mode[corner].state, ContactState::kSlide);
  const Eigen::Matrix3d R = data.R_WB[m.bodyIndex("box")];
  const Eigen::Matrix3d I_W = R * test::boxInertia(spec) * R.transpose();
  const Eigen::Vector3d r_GP = ps[corner].p_W - q.head<3>();
  const Eigen::Matrix3d K = Eigen::Matrix3d::Identity() / spec.mass - skew(r_GP) * I_W.inverse() * skew(r_GP);
  const Eigen::Vector3d& P = r.impulse_W[corner];
  const Eigen::Vector3d vP_plus = ps[corner].v_W + K * P;
  const auto [w_plus, vG_plus] = boxTwist(m, q, r.v_plus);
  EXPECT_LT((vG_plus + w_plus.cross(r_GP) - vP_plus).norm(), 1e-10);
  EXPECT_NEAR(vP_plus.z(), 0.0, 1e-10);
  const Eigen::Vector2d vt = vP_plus.head<2>(), Pt = P.head<2>();
  ASSERT_GT(vt.norm(), 1e-3) << "it slides";
  EXPECT_NEAR(Pt.norm(), mu * P.z(), 1e-10);
  EXPECT_LT((Pt / Pt.norm() + vt / vt.norm()).norm(), 1e-8) << "the impulse opposes the post-impact slip";
  const Eigen::Vector2d pre = ps[corner].v_W.head<2>().normalized();
  report("box_corner_slip_turn_rad", std::acos(std::min(1.0, pre.dot(vt.normalized()))));
  EXPECT_GT(std::acos(std::min(1.0, pre.dot(vt.normalized()))), 0.01) << "the test needs a turning slip";
}
