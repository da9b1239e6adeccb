// URDF patterns of public robot descriptions (issue 7), one small URDF each
// in tests/multibody/urdf_patterns/: each either loads with the right model
// (checked against hand-computed mass properties) or fails with a named
// error. robots/README.md lists what is supported, refused or ignored.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "common/error.h"
#include "multibody/dynamics.h"
#include "urdf_pattern_util.h"

using namespace dircon;
using namespace dircon::multibody;
using namespace dircon::multibody::pattern_test;

namespace {

Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// A massless dummy root fixed to the pelvis: one root body with the
// pelvis's mass properties moved into the dummy's frame.
TEST(UrdfPatterns, MasslessDummyRootMergesIntoPelvis) {
  const Model m = loadModel(pattern("dummy_root.yaml"));
  ASSERT_EQ(m.nq(), 7);  // 6 base coordinates + hip
  const Body& root = m.bodies[6];
  EXPECT_EQ(root.name, "base_link");
  const Eigen::Matrix3d R = rotZ(0.3);
  const Eigen::Vector3d p(0.1, 0, -0.05);
  Eigen::Matrix3d I_pelvis;
  I_pelvis << 0.3, 0.01, 0, 0.01, 0.25, 0, 0, 0, 0.2;
  EXPECT_DOUBLE_EQ(root.mass, 10.0);
  EXPECT_LT((root.com_B - (p + R * Eigen::Vector3d(0.02, 0, 0.05))).norm(), 1e-15);
  EXPECT_LT((root.I_Bcm - R * I_pelvis * R.transpose()).norm(), 1e-15);
  const Body& thigh = m.bodies[7];
  EXPECT_EQ(thigh.parent, 6);
  EXPECT_LT((thigh.p_PJ - (p + R * Eigen::Vector3d(0, 0.1, -0.1))).norm(), 1e-15);
  EXPECT_LT((thigh.R_PJ - R).norm(), 1e-15);
  EXPECT_EQ(m.frames.at("pelvis").body, 6);
  EXPECT_DOUBLE_EQ(m.totalMass(), 12.0);
}

// Sensor, camera and tool frames on fixed joints: the massless ones add
// nothing, the point-mass tool adds its mass at its origin (parallel axis).
TEST(UrdfPatterns, MasslessAndPointMassLinksOnFixedJointsMerge) {
  const Model m = loadModel(pattern("sensor_frames.yaml"));
  ASSERT_EQ(m.nq(), 2);
  const Body& upper = m.bodies[1];
  const Body& lower = m.bodies[2];
  EXPECT_DOUBLE_EQ(upper.mass, 1.0);
  EXPECT_NEAR(upper.I_Bcm(0, 0), 0.02, 1e-15);
  EXPECT_EQ(m.frames.at("imu_link").body, 1);
  EXPECT_EQ(m.frames.at("camera_link").body, 1);
  EXPECT_LT((m.frames.at("camera_link").p_BF - Eigen::Vector3d(0.05, 0, -0.1)).norm(), 1e-15);
  // lower: 0.5 kg at z = -0.2 and the 0.2 kg tool at z = -0.4.
  const double zc = (0.5 * -0.2 + 0.2 * -0.4) / 0.7;
  const double parallel = 0.5 * std::pow(-0.2 - zc, 2) + 0.2 * std::pow(-0.4 - zc, 2);
  EXPECT_DOUBLE_EQ(lower.mass, 0.7);
  EXPECT_NEAR(lower.com_B.z(), zc, 1e-15);
  EXPECT_NEAR(lower.I_Bcm(0, 0), 0.01 + parallel, 1e-15);
  EXPECT_NEAR(lower.I_Bcm(1, 1), 0.01 + parallel, 1e-15);
  EXPECT_NEAR(lower.I_Bcm(2, 2), 0.0005, 1e-15);
  const PointOnBody& tip = m.contacts.at(0);
  EXPECT_EQ(tip.body, 2);
  EXPECT_LT((tip.p_BC - Eigen::Vector3d(0, 0, -0.45)).norm(), 1e-15);
}

// A link welded to the world is part of the robot: total mass, centre of
// mass and potential energy include it; H does not.
TEST(UrdfPatterns, LinksWeldedToTheWorldCountInMassAndPotentialEnergy) {
  const Model m = loadModel(pattern("welded_to_world.yaml"));
  ASSERT_EQ(m.nq(), 1);
  EXPECT_DOUBLE_EQ(m.bodies[0].mass, 20.0);
  EXPECT_DOUBLE_EQ(m.totalMass(), 22.0);
  Data<double> d(m);
  for (const double q : {0.0, 0.7}) {
    const Eigen::VectorXd qv = Eigen::VectorXd::Constant(1, q);
    forwardKinematics(m, d, qv);
    massMatrix(m, d);
    EXPECT_NEAR(d.H(0, 0), 0.05 + 2.0 * 0.25 * 0.25, 1e-14);
    // Arm COM: shoulder at (0.5, 0, 0.8), COM 0.25 along the arm's x, turned about y by q.
    const Eigen::Vector3d c_arm(0.5 + 0.25 * std::cos(q), 0.0, 0.8 - 0.25 * std::sin(q));
    const Eigen::Vector3d c_pedestal(0.5, 0.0, 0.4);
    EXPECT_LT((centerOfMass(m, d) - (20.0 * c_pedestal + 2.0 * c_arm) / 22.0).norm(), 1e-14) << q;
    EXPECT_NEAR(potentialEnergy(m, d, qv), 9.81 * (20.0 * c_pedestal.z() + 2.0 * c_arm.z()), 1e-12) << q;
  }
}

// A <mimic> joint keeps its coordinate and adds one always-active coupling
// row q_b - q_a = 0 (the dynamics: test_public_urdfs.cpp).
TEST(UrdfPatterns, MimicJointBecomesACouplingRow) {
  const Model m = loadModel(pattern("mimic.yaml"));
  ASSERT_EQ(m.nq(), 2);
  ASSERT_EQ(m.loops.size(), 1u);
  EXPECT_EQ(m.loops[0].kind, LoopConstraint::Kind::kJointCoupling);
  EXPECT_EQ(m.loops[0].name, "mimic:finger_b_joint");
  EXPECT_EQ(m.loops[0].coordinate, m.jointIndex("finger_b_joint"));
  EXPECT_EQ(m.loops[0].leader, m.jointIndex("finger_a_joint"));
}

/// Two prismatic fingers on a palm; `mimic_a` and `mimic_b` are the <mimic>
/// elements of their joints ("" for none).
std::string fingers(const std::string& mimic_a, const std::string& mimic_b, const std::string& extra = "") {
  const std::string in = R"(<inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>)";
  return R"(<robot name="g"><link name="palm"/><link name="a">)" + in + R"(</link><link name="b">)" + in + "</link>" + extra +
         R"(<joint name="ja" type="prismatic"><parent link="palm"/><child link="a"/><axis xyz="1 0 0"/>
              <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>)" + mimic_a + R"(</joint>
            <joint name="jb" type="prismatic"><parent link="palm"/><child link="b"/><axis xyz="-1 0 0"/>
              <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/>)" + mimic_b + "</joint></robot>";
}

std::string buildError(const std::string& urdf, const ModelOptions& opt = {}) {
  try {
    buildModel(urdf, opt, "inline.urdf");
  } catch (const InputError& e) {
    std::cout << "  [message] " << e.what() << "\n";
    return e.what();
  }
  return "";
}

TEST(UrdfPatterns, MimicOfAMissingOrFixedJointIsRefused) {
  expectContains(buildError(fingers("", R"(<mimic joint="nope"/>)")),
                 {"inline.urdf", "joint 'jb' <mimic joint='nope'>", "does not exist (or is fixed)"});
  const std::string welded = R"(<link name="c"/><joint name="weld" type="fixed"><parent link="palm"/><child link="c"/></joint>)";
  expectContains(buildError(fingers("", R"(<mimic joint="weld"/>)", welded)), {"<mimic joint='weld'>", "is fixed"});
}

TEST(UrdfPatterns, MimicCycleIsRefused) {
  expectContains(buildError(fingers(R"(<mimic joint="jb"/>)", R"(<mimic joint="ja"/>)")),
                 {"inline.urdf", "<mimic joint=", "cycle"});
  expectContains(buildError(fingers("", R"(<mimic joint="jb"/>)")), {"joint 'jb' <mimic joint='jb'>", "cycle"});
}

// A chain of mimics (ja follows jb, which follows jc), listed leader last:
// the rows and the home values follow the chain.
TEST(UrdfPatterns, MimicChainFollowsItsLeaders) {
  const std::string c = R"(<link name="c"><inertial><mass value="0.1"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial></link>
    <joint name="jc" type="prismatic"><parent link="palm"/><child link="c"/><axis xyz="0 0 1"/>
      <limit lower="-0.1" upper="0.1" effort="1" velocity="1"/></joint>)";
  ModelOptions opt;
  opt.home = {{"jc", 0.02}};
  const Model m = buildModel(fingers(R"(<mimic joint="jb" multiplier="2"/>)",
                                     R"(<mimic joint="jc" multiplier="1" offset="0.01"/>)", c),
                             opt, "inline.urdf");
  ASSERT_EQ(m.loops.size(), 2u);
  EXPECT_DOUBLE_EQ(m.q_home(m.jointIndex("jb")), 0.03);
  EXPECT_DOUBLE_EQ(m.q_home(m.jointIndex("ja")), 0.06);
}

TEST(UrdfPatterns, HomeMustFollowAMimic) {
  ModelOptions opt;
  opt.home = {{"ja", 0.05}, {"jb", 0.0}};
  const std::string urdf = fingers("", R"(<mimic joint="ja" multiplier="2" offset="-0.01"/>)");
  expectContains(buildError(urdf, opt), {"home: joint 'jb'", "breaks its <mimic> of 'ja'", "0.09"});
  opt.home = {{"ja", 0.06}};  // jb would follow to 0.11 > 0.1
  expectContains(buildError(urdf, opt), {"home: joint 'jb' follows", "0.11", "outside its limits"});
  opt.home = {{"ja", 0.05}};
  EXPECT_DOUBLE_EQ(buildModel(urdf, opt, "inline.urdf").q_home(1), 0.09);
}

/// A two-link arm whose lower link carries `geometry` (visual/collision
/// elements) and whose elbow has `elbow_limit`, with `lower_mass`.
std::string armWith(const std::string& geometry, const std::string& elbow_limit = R"(<limit effort="1" velocity="1"/>)",
                    const std::string& lower_mass = "1") {
  return R"(<robot name="arm"><link name="upper"><inertial><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
    <link name="lower"><inertial><mass value=")" + lower_mass + R"("/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>)" + geometry + R"(</link>
    <joint name="elbow" type="revolute"><parent link="upper"/><child link="lower"/><axis xyz="0 1 0"/>)" +
         elbow_limit + "</joint></robot>";
}

// urdfdom refuses the whole file for a bad <visual> or <collision>; the model
// uses neither, so the load goes on with a warning naming the link.
TEST(UrdfPatterns, BadVisualOrCollisionIsAWarningNamingTheLink) {
  for (const std::string bad : {R"(<visual><material name="m"><color rgba="0 0 0 1"/></material></visual>)",
                                R"(<collision><geometry><mesh/></geometry></collision>)",
                                R"(<visual><geometry><box size="a b c"/></geometry></visual>)"}) {
    const Model m = buildModel(armWith(bad), {}, "inline.urdf");
    ASSERT_EQ(m.warnings.size(), 1u) << bad;
    expectContains(m.warnings[0], {"inline.urdf", "link 'lower'", "<visual>/<collision> elements are ignored",
                                   "urdfdom reports"});
    EXPECT_EQ(m.nq(), 1);
    EXPECT_DOUBLE_EQ(m.bodies[1].mass, 1.0);
  }
  const Model good = buildModel(armWith(R"(<visual><geometry><box size="1 1 1"/></geometry></visual>)"), {}, "i.urdf");
  EXPECT_TRUE(good.warnings.empty());
}

// ... but a bad visual does not hide an error elsewhere: inertials, joints
// and limits stay fatal, with urdfdom's reason.
TEST(UrdfPatterns, BadVisualDoesNotHideAJointOrInertialError) {
  const std::string bad = R"(<visual><material name="m"/></visual>)";
  expectContains(buildError(armWith(bad, R"(<limit lower="-1" upper="1" velocity="1"/>)")),
                 {"inline.urdf", "URDF could not be parsed", "no effort"});
  expectContains(buildError(armWith(bad, R"(<limit effort="1" velocity="1"/>)", "nan")),
                 {"inline.urdf", "URDF could not be parsed", "mass [nan]"});
}

TEST(UrdfPatterns, ZeroRangeLimitIsRefused) {
  expectContains(loadError(pattern("zero_range_limit.yaml")),
                 {"zero_range_limit.urdf", "joint 'wrist'", "<limit>", "fixed joint"});
}

// Without lower and upper, a revolute joint has no position limit (urdfdom
// would read [0, 0]); that stays so, and is documented.
TEST(UrdfPatterns, LimitWithoutLowerAndUpperIsUnbounded) {
  const std::string urdf = R"(<robot name="r"><link name="base"/>
    <link name="arm"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial></link>
    <joint name="shoulder" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
      <limit effort="10" velocity="5"/></joint></robot>)";
  const Model m = buildModel(urdf, {}, "inline.urdf");
  EXPECT_EQ(m.q_lower(0), -std::numeric_limits<double>::infinity());
  EXPECT_EQ(m.q_upper(0), std::numeric_limits<double>::infinity());
}

TEST(UrdfPatterns, JointFrictionIsRefusedUnlessIgnoredExplicitly) {
  expectContains(loadError(pattern("joint_friction.yaml")),
                 {"joint_friction.urdf", "joint 'shoulder'", "friction", "ignore_joint_friction"});
  const Model m = loadModel(pattern("joint_friction_ignored.yaml"));
  EXPECT_DOUBLE_EQ(m.damping(0), 0.7);  // damping is still used
}

}  // namespace
