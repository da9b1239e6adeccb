// Spatial contact in the simulator (issue 19), closed-form answers on a
// rigid box (sim_systems.h): a flat landing on four corners (v⁺ = 0 with
// sticking; the redundant corners' impulses are the least-norm ones and give
// the net wrench), a landing on one corner and on one edge (momentum about
// the contact), sliding impacts and sliding on a slope with the Coulomb cone.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include <Eigen/Dense>

#include "common/error.h"
#include "multibody/dynamics.h"
#include "sim/simulator.h"
#include "sim/standing_pd.h"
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

namespace {

/// The box flat on a slope of angle θ descending towards +x (gravity tilted,
/// sim_systems.h) with μ, from x0 = (q flat touching, v), simulated to t_end.
SimResult slopeRun(double theta, double mu, const Eigen::VectorXd& v, double t_end, Model& m) {
  m = test::box({}, test::tiltedGravity(theta));
  Eigen::VectorXd x0(12);
  x0 << boxTouching(m, 0.0, 0.0), v;
  SimOptions o;
  o.contact.mu = mu;
  o.control_rate = 100.0;
  return Simulator(m, o).run(x0, 0.0, t_end, test::zeroController(m));
}

/// Least-squares acceleration of x(t) = x0 + v0 t + a t²/2 over samples in [t_a, t_b].
double fittedAcceleration(const SimResult& r, int coord, double t_a, double t_b) {
  std::vector<int> k;
  for (int i = 0; i < r.t.size(); ++i)
    if (r.t(i) >= t_a && r.t(i) <= t_b) k.push_back(i);
  Eigen::MatrixXd A(k.size(), 3);
  Eigen::VectorXd b(k.size());
  for (size_t i = 0; i < k.size(); ++i) {
    const double t = r.t(k[i]);
    A.row(i) << 1.0, t, 0.5 * t * t;
    b(i) = r.x(coord, k[i]);
  }
  return A.colPivHouseholderQr().solve(b)(2);
}

}  // namespace

// From rest on a slope the four corners stick while tan θ < μ and slide
// (together, downhill) when tan θ > μ, with acceleration g (sin θ - μ cos θ).
TEST(SpatialContact, BoxOnSlopeSticksBelowAndSlidesAboveTheFrictionAngle) {
  const double mu = 0.5;
  Model m = test::box();
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(6);
  const double below = std::atan(0.9 * mu), above = std::atan(1.1 * mu);
  const SimResult s = slopeRun(below, mu, rest, 0.3, m);
  ASSERT_TRUE(s.ok()) << toString(s.status) << ": " << s.message;
  const Eigen::Index last = s.t.size() - 1;
  for (int c = 0; c < 4; ++c) EXPECT_EQ(s.modes[last][c].state, ContactState::kStick) << m.contacts[c].name;
  EXPECT_LT(s.x.col(last).tail(6).norm(), 1e-9);
  const SimResult d = slopeRun(above, mu, rest, 0.3, m);
  ASSERT_TRUE(d.ok()) << toString(d.status) << ": " << d.message;
  for (int c = 0; c < 4; ++c) {
    EXPECT_EQ(d.modes[d.t.size() - 1][c].state, ContactState::kSlide) << m.contacts[c].name;
    EXPECT_GT(d.modes[d.t.size() - 1][c].slip_W.x(), 0.999) << "downhill";
  }
  const double a = fittedAcceleration(d, 0, 0.0, 0.3), a_exact = kG * (std::sin(above) - mu * std::cos(above));
  report("box_slope_slide_acceleration_error", a - a_exact);
  EXPECT_NEAR(a, a_exact, 1e-6);
  EXPECT_LT(d.x.col(d.t.size() - 1).tail(6).segment<5>(1).norm(), 1e-8) << "pure downhill translation";
}

// A sliding impact on the slope: landing flat with tangential speed v_t
// above μ times the normal speed v_n, the corners' impulses lie on the cone
// boundary, v_t⁺ = v_t - μ v_n and v_n⁺ = 0; then (tan θ < μ) the box
// decelerates at g (μ cos θ - sin θ), stops at t = v_t⁺ / that and sticks.
TEST(SpatialContact, BoxSlidingImpactOnSlopeThenDeceleratesAndSticks) {
  const double mu = 0.5, theta = 0.2, vt = 1.2, vn = 0.8;
  Model m = test::box();
  Eigen::VectorXd v = Eigen::VectorXd::Zero(6);
  v(0) = vt;
  v(2) = -vn;
  const SimResult r = slopeRun(theta, mu, v, 0.6, m);
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  ASSERT_FALSE(r.events.empty());
  const SimEvent& start = r.events.front();
  ASSERT_EQ(start.kind, EventKind::kStart);
  const Eigen::VectorXd v_plus = start.x_after.tail(6);
  const double vt_plus = vt - mu * vn;
  EXPECT_NEAR(v_plus(0), vt_plus, 1e-10);
  EXPECT_LT(v_plus.tail(5).norm(), 1e-10);
  for (int c = 0; c < 4; ++c) {
    const Eigen::Vector3d& P = start.impulse_W[c];
    EXPECT_NEAR(-P.x(), mu * P.z(), 1e-10) << m.contacts[c].name << " on the cone boundary";
  }
  const double decel = kG * (mu * std::cos(theta) - std::sin(theta)), t_stop = vt_plus / decel;
  ASSERT_LT(t_stop, 0.5);
  const double a = fittedAcceleration(r, 0, 0.02, t_stop - 0.02);
  report("box_slope_deceleration_error", -a - decel);
  EXPECT_NEAR(-a, decel, 1e-6);
  const SimEvent* stop = nullptr;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kSlipStop && !stop) stop = &e;
  ASSERT_NE(stop, nullptr) << "no slip stop";
  report("box_slope_stop_time_error", stop->t - t_stop);
  EXPECT_NEAR(stop->t, t_stop, 1e-6);
  const Eigen::Index last = r.t.size() - 1;
  for (int c = 0; c < 4; ++c) EXPECT_EQ(r.modes[last][c].state, ContactState::kStick) << m.contacts[c].name;
  EXPECT_NEAR(r.x(0, last), vt_plus * t_stop / 2, 1e-6) << "distance slid";
}

// The choice among redundant corners when the least-norm forces leave a cone
// (force_distribution.h): at rest on a slope with tan θ = 0.9 μ the
// least-norm distribution gives every corner the same tangential force, so
// the lightly loaded uphill corners need 1.16 μ; the simulator's forces are
// the least-norm ones inside the cones: the same net wrench (the weight,
// no moment about the COM), every corner inside, uphill corners taking less
// tangential force, and the same numbers on every call.
TEST(SpatialContact, RedundantCornerForcesStayInTheConesWithTheSameNetWrench) {
  const double mu = 0.5, theta = std::atan(0.9 * mu);
  const test::BoxSpec spec;
  const Model m = test::box(spec, test::tiltedGravity(theta));
  const Eigen::VectorXd q = boxTouching(m, 0.0, 0.0), v = Eigen::VectorXd::Zero(6);
  Mode mode(m.contacts.size());
  for (int c = 0; c < 4; ++c) mode[c].state = ContactState::kStick;
  ContactOptions o;
  o.mu = mu;
  multibody::Data<double> data(m);
  const auto acc = integration::modeDynamics(m, data, stepperMode(m, mode, mu), q, v, Eigen::VectorXd::Zero(0));
  EXPECT_LT(acc.vdot.norm(), 1e-12);
  const auto least_norm = contactForces(m, mode, acc.lambda);
  const auto F = modeContactForces(m, data, o, mode, acc.lambda);
  const auto F_again = modeContactForces(m, data, o, mode, acc.lambda);
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  double worst_least_norm = 0.0;
  for (int c = 0; c < 4; ++c) {
    force += F[c];
    moment += m.contacts[c].p_BC.cross(F[c]);
    EXPECT_LE(F[c].head<2>().norm(), mu * F[c].z() + 1e-12) << m.contacts[c].name;
    EXPECT_EQ(F[c], F_again[c]) << "deterministic";
    worst_least_norm = std::max(worst_least_norm, least_norm[c].head<2>().norm() / least_norm[c].z());
    if (m.contacts[c].p_BC.x() < 0)  // uphill
      EXPECT_LT(F[c].head<2>().norm(), least_norm[c].head<2>().norm()) << m.contacts[c].name;
  }
  report("slope_least_norm_worst_friction_ratio", worst_least_norm / mu);
  EXPECT_GT(worst_least_norm, mu) << "the least-norm forces must leave a cone for this test to mean something";
  EXPECT_LT((force + spec.mass * m.gravity_W).norm(), 1e-10);
  EXPECT_LT(moment.norm(), 1e-10);
}

// planar_biped and biped3d standing at home on every foot contact under
// StandingPd at 1 kHz (zero-order hold) keep every contact sticking with no
// event for 0.3 s. biped3d is fully actuated: home is an equilibrium and the
// pelvis stays within 0.1 mm. planar_biped's ankles are passive springs, so
// no torque makes home an equilibrium; it sinks slowly (14 mm in 0.3 s) and
// is allowed 2 cm. With gains scaled by H_ii instead of the effective inertia
// 1 / (H⁻¹)_ii the planar torso input grew fivefold per sample and the robot
// left the ground within 5 ms (integrator failure after the touchdown).
TEST(SpatialContact, BothBipedsStandUnderTheSampledStandingPd) {
  for (const std::string name : {"planar_biped", "biped3d"}) {
    const Model m = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
    std::vector<std::string> all;
    for (const auto& c : m.contacts) all.push_back(c.name);
    const StandingPd pd(m, m.q_home, all);
    Eigen::VectorXd x0 = Eigen::VectorXd::Zero(m.nx());
    x0.head(m.nq()) = m.q_home;
    const SimResult r = Simulator(m).run(x0, 0.0, 0.3, [&pd](double t, const Eigen::VectorXd& x) { return pd(t, x); });
    ASSERT_TRUE(r.ok()) << name << ": " << r.endDescription();
    EXPECT_EQ(r.end_reason, EndReason::kTimeReached) << name;
    EXPECT_EQ(r.events.size(), 1u) << name << ": only the start";
    const Eigen::Index last = r.t.size() - 1;
    for (size_t c = 0; c < m.contacts.size(); ++c)
      EXPECT_EQ(r.modes[last][c].state, ContactState::kStick) << name << " " << m.contacts[c].name;
    const int z = m.jointIndex("base_z");
    report(name + "_standing_pelvis_sink_m", m.q_home(z) - r.x(z, last));
    EXPECT_NEAR(r.x(z, last), m.q_home(z), name == "biped3d" ? 1e-4 : 0.02) << name;
  }
}

// biped3d dropped 2 cm onto both feet under StandingPd (ω = 100 rad/s) to its
// home pose, the holding torques applied only once a sole corner touches
// (applied in flight they rotate the light feet, 36 N·m on ~0.01 kg m², so
// the soles arrive tilted and sliding and land corner by corner: the
// kNoConsistentImpact of issue 19, together with the unstable sampled gains
// and the least-norm corner forces, src/sim/README.md). It falls
// sqrt(2 · 0.02 / g), all eight corners strike at once and stick, and it
// stands: no fall (the detector watching pelvis height and tilt), the feet
// do not move, the pelvis settles back to within 2 mm of home.
TEST(SpatialContact, Biped3dDroppedOntoBothFeetLandsAndStands) {
  const Model m = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/biped3d/model.yaml");
  std::vector<std::string> all;
  for (const auto& c : m.contacts) all.push_back(c.name);
  StandingPdGains gains;
  gains.omega = 100.0;
  const StandingPd pd(m, m.q_home, all, gains);
  auto data = std::make_shared<multibody::Data<double>>(m);
  const Controller controller = [&pd, &m, data](double t, const Eigen::VectorXd& x) {
    multibody::forwardKinematics(m, *data, x.head(m.nq()));
    double lowest = INFINITY;
    for (const auto& c : m.contacts) lowest = std::min(lowest, multibody::pointPosition(*data, c).z());
    const double feed_forward = lowest <= 1e-6 ? 1.0 : 0.0;
    return Eigen::VectorXd(pd(t, x) - (1.0 - feed_forward) * pd.holdingTorques());
  };
  const double drop = 0.02, t_end = 0.8;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(m.nx());
  x0.head(m.nq()) = m.q_home;
  const int z = m.jointIndex("base_z");
  x0(z) += drop;
  SimOptions o;
  FallCriteria fall;
  fall.pelvis_body = "pelvis";
  fall.min_pelvis_height = 0.8;
  fall.max_torso_angle = 0.3;
  fall.foot_bodies = {"left_foot", "right_foot"};
  o.fall = fall;
  const SimResult r = Simulator(m, o).run(x0, 0.0, t_end, controller);
  ASSERT_TRUE(r.ok()) << r.endDescription();
  EXPECT_EQ(r.end_reason, EndReason::kTimeReached) << r.endDescription();
  int touchdowns = 0;
  const SimEvent* td = nullptr;
  for (const auto& e : r.events)
    if (e.kind == EventKind::kTouchdown) ++touchdowns, td = &e;
  ASSERT_EQ(touchdowns, 1) << "the eight corners strike together";
  EXPECT_NEAR(td->t, std::sqrt(2 * drop / kG), 1e-4);
  const Eigen::Index last = r.t.size() - 1;
  for (size_t c = 0; c < m.contacts.size(); ++c) {
    EXPECT_EQ(td->mode_after[c].state, ContactState::kStick) << m.contacts[c].name;
    EXPECT_EQ(r.modes[last][c].state, ContactState::kStick) << m.contacts[c].name;
  }
  multibody::Data<double> d(m);
  const auto at_touchdown = pointStates(m, d, o.contact, td->x_after.head(m.nq()), td->x_after.tail(m.nv()));
  const auto at_end = pointStates(m, d, o.contact, r.x.col(last).head(m.nq()), r.x.col(last).tail(m.nv()));
  for (size_t c = 0; c < m.contacts.size(); ++c)
    EXPECT_LT((at_end[c].p_W - at_touchdown[c].p_W).norm(), 1e-6) << m.contacts[c].name << " moved";
  Eigen::Index k_before = last;
  while (k_before > 0 && r.t(k_before) > t_end - 0.1) --k_before;
  report("biped3d_drop_pelvis_height_error_m", r.x(z, last) - m.q_home(z));
  report("biped3d_drop_pelvis_drift_last_100ms_m", r.x(z, last) - r.x(z, k_before));
  EXPECT_NEAR(r.x(z, last), m.q_home(z), 2e-3) << "pelvis height";
  EXPECT_LT(std::abs(r.x(z, last) - r.x(z, k_before)), 1e-3) << "settled";
  report("biped3d_drop_max_speed_at_end", r.x.col(last).tail(m.nv()).cwiseAbs().maxCoeff());
  EXPECT_LT(r.x.col(last).tail(m.nv()).cwiseAbs().maxCoeff(), 0.2) << "settling (measured 0.08 rad/s at 0.8 s)";
}

TEST(SpatialContact, StandingPdBadInputIsAClearError) {
  const Model m = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/biped3d/model.yaml");
  const auto message = [&](const Eigen::VectorXd& q, const std::vector<std::string>& contacts, StandingPdGains g) {
    try {
      StandingPd pd(m, q, contacts, g);
    } catch (const ArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(Eigen::VectorXd::Zero(3), {}, {}).find("q_star"), std::string::npos);
  Eigen::VectorXd nan_q = m.q_home;
  nan_q(0) = NAN;
  EXPECT_NE(message(nan_q, {}, {}).find("q_star"), std::string::npos);
  EXPECT_NE(message(m.q_home, {"left_toe_left", "nose"}, {}).find("nose"), std::string::npos);
  StandingPdGains bad;
  bad.omega = -1.0;
  EXPECT_NE(message(m.q_home, {}, bad).find("gains"), std::string::npos);
}
