// The eight kinds of public robot description of issue 23 (Solo12, iiwa14,
// Atlas v3-ish, Atlas with fixed joints, TALOS full and reduced, Panda,
// ANYmal), each as a small URDF written for the test in the same pattern
// (tests/multibody/urdf_patterns/*_pattern.urdf): seven load (TALOS reduced
// with the model file's `inertia_repair: balance`), ANYmal's base inertia
// (0, 0, 3e-6) is refused unless repaired by the same opt-in. Mimic joints
// are checked against hand-derived reduced dynamics (coupled pendulums).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "multibody/constraints.h"
#include "multibody/dynamics.h"
#include "urdf_pattern_util.h"

using namespace dircon;
using namespace dircon::multibody;
using namespace dircon::multibody::pattern_test;

namespace {

/// The warnings of `m` that contain every needle.
int countWarnings(const Model& m, const std::vector<std::string>& needles) {
  int n = 0;
  for (const auto& w : m.warnings) {
    bool all = true;
    for (const auto& s : needles) all = all && w.find(s) != std::string::npos;
    n += all;
  }
  return n;
}

const LoopConstraint& loop(const Model& m, const std::string& name) {
  for (const auto& L : m.loops)
    if (L.name == name) return L;
  throw std::runtime_error("no loop " + name);
}

// Two pendulums on a fixed frame, each about y: pendulum a (m 1.5 kg, COM
// 0.4 m below the axis, I_yy 0.03 about the COM) and b (0.8 kg, 0.25 m,
// 0.015), with q_b = α q_a + β (α = -0.5, β = 0.2). By hand, with θ = q_a:
//   H = diag(Ia, Ib),  Ia = 0.03 + 1.5·0.4², Ib = 0.015 + 0.8·0.25²,
//   C = (m_a g l_a sin q_a, m_b g l_b sin q_b)   (no velocity terms),
// and the reduced system (T = ∂q/∂θ = (1, α)):
//   M_r = Ia + α² Ib,  C_r(θ) = m_a g l_a sin θ + α m_b g l_b sin(αθ + β),
//   M_r θ̈ = u − C_r.
TEST(PublicUrdfs, CoupledPendulumsMatchTheHandReducedDynamics) {
  const Model m = loadModel(pattern("coupled_pendulums.yaml"));
  ASSERT_EQ(m.nq(), 2);
  ASSERT_EQ(m.loops.size(), 1u);
  const LoopConstraint& L = m.loops[0];
  EXPECT_EQ(L.name, "mimic:joint_b");
  EXPECT_EQ(L.kind, LoopConstraint::Kind::kJointCoupling);
  EXPECT_EQ(L.coordinate, m.jointIndex("joint_b"));
  EXPECT_EQ(L.leader, m.jointIndex("joint_a"));
  const double alpha = -0.5, beta = 0.2, g = 9.81;
  EXPECT_DOUBLE_EQ(m.q_home(1), alpha * 0.3 + beta);  // follows its leader's home

  const double Ia = 0.03 + 1.5 * 0.4 * 0.4, Ib = 0.015 + 0.8 * 0.25 * 0.25;
  const double M_r = Ia + alpha * alpha * Ib;
  Eigen::Vector2d T(1.0, alpha);
  Data<double> d(m);
  const ConstraintSet set = makeConstraintSet(m, {});
  for (const double theta : {0.0, 0.3, -1.1, 2.5}) {
    const double theta_dot = 1.7 - theta, u = 0.4 * theta + 0.1;
    const Eigen::Vector2d q(theta, alpha * theta + beta), v = T * theta_dot;
    const Eigen::VectorXd uv = Eigen::VectorXd::Constant(1, u);
    forwardKinematics(m, d, q, v);
    const Eigen::MatrixXd H = massMatrix(m, d);
    const Eigen::VectorXd C = biasForces(m, d, q, v);
    const double C_r = 1.5 * g * 0.4 * std::sin(theta) + alpha * 0.8 * g * 0.25 * std::sin(alpha * theta + beta);
    EXPECT_NEAR(T.dot(H * T), M_r, 1e-14) << theta;
    EXPECT_NEAR(T.dot(C), C_r, 1e-13) << theta;
    // The library's constrained dynamics with the coupling row.
    Eigen::VectorXd phi, Jdotv;
    Eigen::MatrixXd J;
    constraintKinematics<double>(m, d, set, &phi, &J, &Jdotv);
    ASSERT_EQ(J.rows(), 1);
    EXPECT_NEAR(phi(0), 0.0, 1e-15);
    EXPECT_EQ(J(0, 0), -alpha);
    EXPECT_EQ(J(0, 1), 1.0);
    EXPECT_EQ(Jdotv(0), 0.0);
    const auto acc = constrainedForwardDynamics(m, d, set, q, v, uv);
    const double theta_ddot = (u - C_r) / M_r;
    EXPECT_NEAR(acc.vdot(0), theta_ddot, 1e-13) << theta;
    EXPECT_NEAR(acc.vdot(1), alpha * theta_ddot, 1e-13) << theta;
    // The coupling force: pendulum b's own equation, Ib q̈_b + C_b = λ.
    const double C_b = 0.8 * g * 0.25 * std::sin(alpha * theta + beta);
    EXPECT_NEAR(acc.lambda(0), Ib * alpha * theta_ddot + C_b, 1e-13) << theta;
  }
}

// Panda: 7 revolute joints, a hand on fixed joints, two prismatic fingers,
// the second mimicking the first: 9 coordinates and one coupling row.
TEST(PublicUrdfs, PandaLoadsWithItsMimicFinger) {
  const Model m = loadModel(pattern("panda_pattern.yaml"));
  ASSERT_EQ(m.nq(), 9);
  EXPECT_EQ(m.nu(), 8);
  ASSERT_EQ(m.loops.size(), 1u);
  const LoopConstraint& L = loop(m, "mimic:panda_finger_joint2");
  const int f1 = m.jointIndex("panda_finger_joint1"), f2 = m.jointIndex("panda_finger_joint2");
  EXPECT_EQ(L.coordinate, f2);
  EXPECT_EQ(L.leader, f1);
  EXPECT_EQ(L.multiplier, 1.0);
  EXPECT_EQ(L.offset, 0.0);
  EXPECT_DOUBLE_EQ(m.q_home(f2), 0.02);
  EXPECT_DOUBLE_EQ(m.velocity_limit(f1), 0.2);
  EXPECT_DOUBLE_EQ(m.effort_limit(m.jointIndex("panda_joint1")), 87.0);
  EXPECT_DOUBLE_EQ(m.q_lower(m.jointIndex("panda_joint4")), -3.07);
  EXPECT_NEAR(m.totalMass(), 0.6 + (2.0 + 1.8 + 1.6 + 1.4 + 1.2 + 1.0 + 0.8) + 0.73 + 0.03, 1e-12);
  EXPECT_TRUE(m.warnings.empty());
  // The constrained dynamics keep the fingers together: v̇_2 = v̇_1.
  Data<double> d(m);
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(9, -0.5, 0.7);
  v(f2) = v(f1);
  const Eigen::VectorXd u = Eigen::VectorXd::LinSpaced(8, 1.0, -2.0);
  const auto acc = constrainedForwardDynamics(m, d, makeConstraintSet(m, {}), m.q_home, v, u);
  EXPECT_NEAR(acc.vdot(f2), acc.vdot(f1), 1e-12);
  EXPECT_GT(std::abs(acc.vdot(f1)), 1e-3);  // the fingers do move
}

TEST(PublicUrdfs, Solo12LoadsWithAFloatingBaseAndFourFeet) {
  const Model m = loadModel(pattern("solo12_pattern.yaml"));
  EXPECT_EQ(m.nq(), 18);
  EXPECT_EQ(m.contacts.size(), 4u);
  EXPECT_EQ(m.frames.at("FL_FOOT").body, m.bodyIndex("FL_LOWER_LEG"));
  EXPECT_NEAR(m.totalMass(), 1.25 + 4 * (0.14 + 0.15 + 0.03), 1e-12);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(PublicUrdfs, Iiwa14LoadsWithMeshesAndCollisions) {
  const Model m = loadModel(pattern("iiwa14_pattern.yaml"));
  EXPECT_EQ(m.nq(), 7);
  EXPECT_DOUBLE_EQ(m.bodies[0].mass, 5.0);  // iiwa_link_0, welded to the world
  EXPECT_DOUBLE_EQ(m.torque_limit(0), 320.0);
  EXPECT_DOUBLE_EQ(m.velocity_limit(6), 1.48);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(PublicUrdfs, AtlasV3LoadsWithAContinuousJoint) {
  const Model m = loadModel(pattern("atlas_v3_pattern.yaml"));
  EXPECT_EQ(m.nq(), 6 + 9);
  const int h = m.jointIndex("hokuyo_joint");
  EXPECT_EQ(m.q_lower(h), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.q_upper(h), std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(m.velocity_limit(h), 10.0);
  EXPECT_TRUE(m.warnings.empty());
}

// The hokuyo link's <visual> has a material but no geometry: urdfdom refuses
// it ("Could not parse visual element"); the model uses no visual, so the
// file loads with a warning naming the link, and the link's mass counts.
TEST(PublicUrdfs, AtlasWithFixedJointsLoadsWithAWarningOnTheHokuyoVisual) {
  const Model m = loadModel(pattern("atlas_fixed_pattern.yaml"));
  EXPECT_EQ(m.nq(), 6 + 7);
  EXPECT_EQ(m.frames.at("hokuyo_link").body, m.bodyIndex("utorso"));
  EXPECT_EQ(m.frames.at("l_foot_sensor").body, m.bodyIndex("l_foot"));
  EXPECT_NEAR(m.totalMass(), 14.0 + 30.0 + 1.4 + 0.06 + 2 * (8.0 + 4.5 + 2.0), 1e-12);
  ASSERT_EQ(m.warnings.size(), 1u) << m.warnings.front();
  EXPECT_EQ(countWarnings(m, {"atlas_fixed_pattern.urdf", "link 'hokuyo_link'", "<visual>", "ignored",
                              "Could not parse visual element"}),
            1);
}

// TALOS full: four mimic rows (inner and fingertip joints of both grippers),
// their home values following the grippers'.
TEST(PublicUrdfs, TalosFullLoadsWithMimicGrippers) {
  const Model m = loadModel(pattern("talos_full_pattern.yaml"));
  EXPECT_EQ(m.nq(), 6 + 1 + 2 * 4 + 6);
  ASSERT_EQ(m.loops.size(), 4u);
  const LoopConstraint& tip = loop(m, "mimic:gripper_left_fingertip_1_joint");
  EXPECT_EQ(tip.leader, m.jointIndex("gripper_left_joint"));
  EXPECT_DOUBLE_EQ(tip.multiplier, -1.0731);
  EXPECT_DOUBLE_EQ(m.q_home(m.jointIndex("gripper_left_inner_double_joint")), -0.5);
  EXPECT_DOUBLE_EQ(m.q_home(m.jointIndex("gripper_left_fingertip_1_joint")), 1.0731 * 0.5);
  Data<double> d(m);
  Eigen::VectorXd phi;
  forwardKinematics(m, d, m.q_home);
  constraintKinematics<double>(m, d, makeConstraintSet(m, {}), &phi, nullptr, nullptr);
  EXPECT_LT(phi.lpNorm<Eigen::Infinity>(), 1e-15);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(PublicUrdfs, TalosReducedInertiaIsRefusedWithoutTheOptIn) {
  expectContains(loadError(pattern("talos_reduced_unrepaired.yaml")),
                 {"talos_reduced_pattern.urdf", "gripper_", "_inner_double_link", "triangle inequality",
                  "inertia_repair: balance"});
}

// With `inertia_repair: balance`, each gripper inner link's moments
// (7.86e-5, 1.47e-4, 2.32e-4), deficit δ = 6.4e-6, move by (+δ/3, +δ/3, -δ/3).
TEST(PublicUrdfs, TalosReducedLoadsWithTheBalanceRepairNamingEachLink) {
  const Model m = loadModel(pattern("talos_reduced_pattern.yaml"));
  EXPECT_EQ(m.inertia_repair, "balance");
  ASSERT_EQ(m.inertia_repairs.size(), 2u);
  const double delta = 2.32e-4 - 7.86e-5 - 1.47e-4;
  for (const auto& r : m.inertia_repairs) {
    EXPECT_LT((r.before - Eigen::Vector3d(7.86e-5, 1.47e-4, 2.32e-4)).norm(), 1e-18);
    EXPECT_LT((r.after - r.before - delta / 3 * Eigen::Vector3d(1, 1, -1)).norm(), 1e-18);
    EXPECT_NEAR(r.after(0) + r.after(1), r.after(2), 1e-18);
  }
  for (const std::string side : {"left", "right"})
    EXPECT_EQ(countWarnings(m, {"link 'gripper_" + side + "_inner_double_link'", "inertia_repair: balance",
                                "changed them by"}),
              1)
        << side;
  EXPECT_EQ(m.warnings.size(), 2u);
}

TEST(PublicUrdfs, AnymalBaseInertiaIsRefusedByDefault) {
  expectContains(loadError(pattern("anymal_pattern.yaml")),
                 {"anymal_pattern.urdf", "link 'base' <inertial>", "triangle inequality"});
}

TEST(PublicUrdfs, AnymalBaseInertiaLoadsWhenRepaired) {
  const Model m = loadModel(pattern("anymal_repaired.yaml"));
  EXPECT_EQ(m.nq(), 18);
  ASSERT_EQ(m.inertia_repairs.size(), 1u);
  EXPECT_EQ(m.inertia_repairs[0].link, "base");
  EXPECT_LT((m.inertia_repairs[0].after - Eigen::Vector3d(1e-6, 1e-6, 2e-6)).norm(), 1e-20);
  EXPECT_EQ(countWarnings(m, {"link 'base'", "inertia_repair: balance"}), 1);
}

}  // namespace
