// Bad input files and bad API arguments: each must raise InputError /
// ArgumentError whose message names the file and element (or the argument),
// never crash or fall back to a silent default.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <string>
#include <vector>

#include <unistd.h>

#include "common/error.h"
#include "multibody/derivatives.h"

using namespace dircon;
using namespace dircon::multibody;

namespace {

/// Success iff f() throws exactly E and its message contains every needle.
template <class E, class F>
::testing::AssertionResult throwsNaming(const F& f, const std::vector<std::string>& needles) {
  try {
    f();
  } catch (const E& e) {
    const std::string msg = e.what();
    for (const auto& n : needles)
      if (msg.find(n) == std::string::npos)
        return ::testing::AssertionFailure() << "message \"" << msg << "\" does not contain \"" << n << "\"";
    std::cout << "  [message] " << msg << "\n";  // so the log shows what a user would read
    return ::testing::AssertionSuccess() << msg;
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw the wrong type: " << e.what();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

/// A valid two-link arm: fixed base, revolute shoulder j1 -> upper, revolute
/// elbow j2 -> lower. The pieces a test breaks are parameters.
struct ArmUrdf {
  std::string elbow_type = "revolute";
  std::string elbow_limit = R"(<limit lower="-2" upper="2" effort="10" velocity="5"/>)";
  std::string lower_inertial =
      R"(<inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";
  std::string text() const {
    return R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="lower">)" + lower_inertial + R"(</link>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="j2" type=")" + elbow_type + R"(">
    <parent link="upper"/><child link="lower"/><origin xyz="0 0 -1"/><axis xyz="0 1 0"/>
    )" + elbow_limit + R"(
  </joint>
</robot>
)";
  }
};

std::string inertial(const std::string& mass, const std::string& inertia) {
  return "<inertial><mass value=\"" + mass + "\"/><inertia " + inertia + "/></inertial>";
}

const char* kGoodModel = R"(name: arm
urdf: arm.urdf
planar: true
actuated: [j1, j2]
contacts:
  - {name: tip, link: lower, point: [0, 0, -1]}
)";

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("dircon_bad_input_" + std::to_string(::getpid()) + "_" + info->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const auto path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  /// Writes arm.urdf and model.yaml; returns the model file's path.
  std::string writeArm(const std::string& urdf, const std::string& yaml = kGoodModel) const {
    write("arm.urdf", urdf);
    return write("model.yaml", yaml);
  }

  std::filesystem::path dir_;
};

// ------------------------------------------------------------- URDF ----

TEST_F(BadInput, GoodArmLoads) {
  const Model m = loadModel(writeArm(ArmUrdf{}.text()));
  EXPECT_EQ(m.nq(), 2);
  EXPECT_EQ(m.nu(), 2);
}

TEST_F(BadInput, MalformedXml) {
  const std::string f = writeArm("<robot name=\"arm\"><link name=\"base\">");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "URDF could not be parsed"}));
}

TEST_F(BadInput, UnsupportedJointTypes) {
  for (const std::string type : {"floating", "planar"}) {
    ArmUrdf u;
    u.elbow_type = type;
    u.elbow_limit = "";
    const std::string f = writeArm(u.text());
    EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "joint 'j2'", "type"})) << type;
  }
}

TEST_F(BadInput, MissingInertialOnMovingLink) {
  ArmUrdf u;
  u.lower_inertial = "";
  const std::string f = writeArm(u.text());
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "<inertial>"}));
}

// A moving link below a fixed joint: the fixed link may lump into its parent
// without <inertial>, the moving one below it may not.
TEST_F(BadInput, MissingInertialBelowFixedJoint) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="upper">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
  </link>
  <link name="bracket"/>
  <link name="lower"/>
  <joint name="j1" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="weld" type="fixed"><parent link="upper"/><child link="bracket"/></joint>
  <joint name="j2" type="continuous">
    <parent link="bracket"/><child link="lower"/><origin xyz="0 0 -1"/><axis xyz="0 1 0"/>
  </joint>
</robot>
)";
  const std::string f = writeArm(urdf, "urdf: arm.urdf\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "<inertial>"}));
}

TEST_F(BadInput, ZeroAndNegativeMass) {
  for (const std::string mass : {"0", "-1"}) {
    ArmUrdf u;
    u.lower_inertial = inertial(mass, R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")");
    const std::string f = writeArm(u.text());
    EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "mass"})) << mass;
  }
}

TEST_F(BadInput, InertiaNotPositiveDefinite) {
  ArmUrdf u;
  u.lower_inertial = inertial("1", R"(ixx="0.1" ixy="0" ixz="0" iyy="-0.1" iyz="0" izz="0.1")");
  const std::string f = writeArm(u.text());
  EXPECT_TRUE(
      throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "not positive semi-definite"}));
}

TEST_F(BadInput, InertiaViolatesTriangleInequality) {
  ArmUrdf u;  // positive definite, but 1.0 > 0.1 + 0.1
  u.lower_inertial = inertial("1", R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="1.0")");
  const std::string f = writeArm(u.text());
  EXPECT_TRUE(
      throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "triangle inequality"}));
}

TEST_F(BadInput, JointLimitLowerAboveUpper) {
  ArmUrdf u;
  u.elbow_limit = R"(<limit lower="1" upper="-1" effort="10" velocity="5"/>)";
  const std::string f = writeArm(u.text());
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "joint 'j2'", "lower"}));
}

TEST_F(BadInput, NegativeEffort) {
  ArmUrdf u;
  u.elbow_limit = R"(<limit lower="-2" upper="2" effort="-5" velocity="5"/>)";
  const std::string f = writeArm(u.text());
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "joint 'j2'", "effort", "negative"}));
}

// The arm's model file says planar: an elbow about x leaves the x-z plane.
TEST_F(BadInput, JointAxisOutOfThePlane) {
  std::string text = ArmUrdf{}.text();
  const std::string axis = R"(<origin xyz="0 0 -1"/><axis xyz="0 1 0"/>)";
  text.replace(text.find(axis), axis.size(), R"(<origin xyz="0 0 -1"/><axis xyz="1 0 0"/>)");
  const std::string f = writeArm(text);
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "joint 'j2'", "<axis>", "planar"}));
}

TEST_F(BadInput, PointMassAloneOnAMovingJoint) {
  ArmUrdf u;  // a singular inertia on a moving body stays refused
  u.lower_inertial = inertial("1", R"(ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0")");
  const std::string f = writeArm(u.text());
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "not positive definite"}));
}

// urdfdom logs why it skips an entry and returns zeros; its reason must be
// in the error text, not only on stderr.
TEST_F(BadInput, UrdfdomReasonIsInTheMessage) {
  ArmUrdf u;
  u.lower_inertial = inertial("nan", R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")");
  std::string f = writeArm(u.text());
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "urdfdom reports", "mass [nan]", "Link [lower]"}));
  u = ArmUrdf{};
  u.elbow_limit = R"(<limit lower="-2" upper="2" velocity="5"/>)";
  f = writeArm(u.text());
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "no effort", "joint [j2]"}));
}

// Finite but absurd numbers would give a non-finite H that a Cholesky
// factorisation reports as a success.
TEST_F(BadInput, AbsurdMagnitudes) {
  std::string text = ArmUrdf{}.text();
  const std::string origin = R"(<origin xyz="0 0 -1"/>)";
  text.replace(text.find(origin), origin.size(), R"(<origin xyz="0 0 -1e200"/>)");
  std::string f = writeArm(text);
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "joint 'j2'", "overflow"}));
  f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\ncontacts:\n  - {name: tip, link: lower, point: [0, 0, -1e200]}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"contacts", "'tip'", "overflow"}));
}

TEST_F(BadInput, ContactOnALinkFixedToTheWorld) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\ncontacts:\n  - {name: foot, link: base, point: [0, 0, 0]}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"contacts", "'foot'", "link 'base'", "fixed to the world"}));
  const std::string g = writeArm(ArmUrdf{}.text(),
                                 "urdf: arm.urdf\nloops:\n  - {name: pin, kind: point_to_world, link: base, "
                                 "point: [0, 0, 0], anchor: [0, 0, 0]}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(g); }, {"loops", "'pin'", "fixed to the world"}));
}

// A 10 000-link chain: the loader walks the tree without recursion. (The
// model is not evaluated: H alone would take 800 MB.)
TEST_F(BadInput, TenThousandLinkChainLoads) {
  constexpr int kLinks = 10000;
  std::string urdf = "<robot name='chain'><link name='l0'/>\n";
  for (int i = 1; i <= kLinks; ++i) {
    const std::string l = "l" + std::to_string(i), p = "l" + std::to_string(i - 1);
    urdf += "<link name='" + l + "'>" +
            inertial("0.1", R"(ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001")") + "</link>" +
            "<joint name='j" + std::to_string(i) + "' type='continuous'><parent link='" + p + "'/><child link='" + l +
            "'/><origin xyz='0 0 -0.01'/><axis xyz='0 1 0'/></joint>\n";
  }
  urdf += "</robot>\n";
  const Model m = loadModel(writeArm(urdf, "urdf: arm.urdf\nplanar: true\n"));
  ASSERT_EQ(m.nq(), kLinks);
  EXPECT_NEAR(m.totalMass(), 0.1 * kLinks, 1e-9);
  for (int b = 1; b <= kLinks; ++b) ASSERT_EQ(m.bodies[b].parent, b - 1) << b;
  EXPECT_EQ(m.bodies[kLinks].joint_name, "j" + std::to_string(kLinks));
}

// ------------------------------------------------------- model file ----

TEST_F(BadInput, ContactOnMissingLink) {
  const std::string f = writeArm(ArmUrdf{}.text(), R"(urdf: arm.urdf
contacts:
  - {name: tip, link: forearm, point: [0, 0, -1]}
)");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"contacts", "'tip'", "link 'forearm'"}));
}

TEST_F(BadInput, UnknownModelKey) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nactuators: [j1]\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "unknown key 'actuators'"}));
}

TEST_F(BadInput, MirrorMap) {
  const std::string head = "urdf: arm.urdf\n";
  ArmUrdf same_limits;  // j2 with j1's limits, so that the two may swap
  same_limits.elbow_limit = R"(<limit lower="-3" upper="3" effort="10" velocity="5"/>)";
  const Model m = loadModel(writeArm(same_limits.text(), head + "mirror:\n  swap: [[j1, j2]]\n  flip: [j1, j2]\n"));
  ASSERT_TRUE(m.mirror.has_value());
  EXPECT_EQ(m.mirror->permutation, (std::vector<int>{1, 0}));
  EXPECT_EQ(m.mirror->sign, Eigen::Vector2d(-1.0, -1.0));
  EXPECT_FALSE(loadModel(writeArm(ArmUrdf{}.text(), head)).mirror.has_value());
  auto bad = [&](const std::string& mirror, const std::vector<std::string>& needles) {
    const std::string f = writeArm(same_limits.text(), head + mirror);
    std::vector<std::string> all = needles;
    all.insert(all.begin(), "model.yaml");
    EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, all)) << mirror;
  };
  bad("mirror:\n  swap: [[j1, j2, j1]]\n", {"mirror.swap[0]", "pair", "3 entries"});     // wrong size
  bad("mirror:\n  swap: [j1, j2]\n", {"mirror.swap[0]", "pair"});
  bad("mirror:\n  swap: [[j1, wrist]]\n", {"mirror.swap[0][1]", "unknown joint 'wrist'"});
  bad("mirror:\n  flip: [wrist]\n", {"mirror.flip[0]", "unknown joint 'wrist'"});
  bad("mirror:\n  swap: [[j1, j2], [j2, j1]]\n", {"mirror.swap[1]", "already swapped", "involution"});
  bad("mirror:\n  swap: [[j1, j1]]\n", {"mirror.swap[0]", "with itself"});
  bad("mirror:\n  swap: [[j1, j2]]\n  flip: [j1]\n", {"mirror.flip", "'j1' flips but its mirror 'j2'", "involution"});
  bad("mirror:\n  swaps: [[j1, j2]]\n", {"mirror", "unknown key 'swaps'"});
  bad("mirror: [j1, j2]\n", {"mirror", "mapping"});
}

// Maps the limits or the kinematics do not allow (issue 23): a mirrored
// state must meet the limits the original meets, and a joint maps onto one
// of its kind.
TEST_F(BadInput, MirrorMapOfJointsThatDoNotCorrespond) {
  const auto refused = [&](const std::string& urdf, const std::string& yaml, const std::vector<std::string>& needles) {
    std::vector<std::string> all = needles;
    all.insert(all.begin(), "model.yaml");
    const std::string f = writeArm(urdf, yaml);
    EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, all)) << yaml;
  };
  const std::string head = "urdf: arm.urdf\n";
  // j1 in [-3, 3], j2 in [-2, 2].
  refused(ArmUrdf{}.text(), head + "mirror:\n  swap: [[j1, j2]]\n",
          {"mirror", "'j1' <-> 'j2'", "[-3, 3]", "[-2, 2]", "do not match"});
  ArmUrdf one_sided;  // j2 in [0, 2]: flipping it alone maps 1 to -1, outside its limits
  one_sided.elbow_limit = R"(<limit lower="0" upper="2" effort="10" velocity="5"/>)";
  refused(one_sided.text(), head + "mirror:\n  flip: [j2]\n", {"mirror", "'j2' <-> 'j2'", "sign flip", "[0, 2]"});
  std::string floating = ArmUrdf{}.text();  // the base with a mass, on a planar floating base
  const std::string massless_base = R"(<link name="base"/>)";
  floating.replace(floating.find(massless_base), massless_base.size(),
                   R"(<link name="base">)" + inertial("1", R"(ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1")") +
                       "</link>");
  refused(floating, head + "floating_base: planar\nmirror:\n  swap: [[base_x, base_z]]\n",
          {"mirror", "'base_x' <-> 'base_z'", "different kinds", "prismatic along (1, 0, 0)", "(0, 0, 1)"});
  ArmUrdf slider;  // j2 prismatic
  slider.elbow_type = "prismatic";
  slider.elbow_limit = R"(<limit lower="-3" upper="3" effort="10" velocity="5"/>)";
  refused(slider.text(), head + "mirror:\n  swap: [[j1, j2]]\n", {"mirror", "different kinds", "revolute", "prismatic"});
}

TEST_F(BadInput, UnknownFloatingBase) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nfloating_base: hovering\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "floating_base", "'hovering'"}));
}

TEST_F(BadInput, MissingUrdfFile) {
  const std::string f = write("model.yaml", "urdf: no_such.urdf\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "no_such.urdf"}));
}

TEST_F(BadInput, MissingModelFile) {
  const std::string f = (dir_ / "absent.yaml").string();
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"absent.yaml"}));
}

TEST_F(BadInput, ActuatedJointMissing) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nactuated: [j1, wrist]\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"actuated", "joint 'wrist'"}));
}

TEST_F(BadInput, DuplicateKeysInTheModelFile) {
  std::string f = writeArm(ArmUrdf{}.text(), std::string(kGoodModel) + "actuated: [j1]\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "actuated", "duplicate key"}));
  f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\ncontacts:\n  - {name: a, link: lower, point: [0, 0, 0], name: b}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "contacts[0].name", "duplicate key"}));
}

// A scalar where a list or mapping belongs must not load as "none" (the
// paper's ankle springs would vanish without a word).
TEST_F(BadInput, ScalarWhereAListOrMappingBelongs) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"contacts: 5", "expected a list"},       {"springs: 5", "expected a mapping"},
      {"loops: 5", "expected a list"},          {"actuated: j1", "expected a list"},
      {"torque_limits: 5", "expected a mapping"}, {"home: 5", "expected a mapping"},
      {"torque_limits: [1, 2]", "expected a mapping"}, {"contacts: [5]", "expected a mapping"}};
  for (const auto& [line, needle] : cases) {
    const std::string key = line.substr(0, line.find(':'));
    const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nactuated: [j1, j2]\n" + line + "\n");
    if (key == "actuated") {
      const std::string g = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\n" + line + "\n");
      EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(g); }, {"model.yaml", key, needle})) << line;
      continue;
    }
    EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", key, needle})) << line;
  }
}

// yaml-cpp's own exceptions (wrong node kinds, non-scalar keys) come out as
// InputError with the file and the key path.
TEST_F(BadInput, WrongNodeKindsNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"actuated: [j1, j2]\ntorque_limits: {j1: [1, 2]}", "torque_limits.j1"},
      {"contacts:\n  - {name: [x], link: lower, point: [0, 0, 0]}", "contacts[0].name"},
      {"contacts:\n  - {name: tip, link: lower, point: 5}", "contacts[0].point"},
      {"springs: {j2: 5}", "springs.j2"},
      {"home: {[j1]: 1}", "home: keys must be plain strings"},
      {"planar: maybe", "planar"},
      {"actuated: [[j1]]", "actuated[0]"}};
  for (const auto& [text, needle] : cases) {
    const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\n" + text + "\n");
    EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", needle})) << text;
  }
}

TEST_F(BadInput, ContactWithoutPoint) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\ncontacts:\n  - {name: tip, link: lower}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "contacts[0]", "missing key 'point'"}));
}

TEST_F(BadInput, LoopKeysMissingOrMisplaced) {
  std::string f = writeArm(ArmUrdf{}.text(),
                           "urdf: arm.urdf\nloops:\n  - {name: pin, kind: point_to_world, link: lower, point: [0, 0, 0]}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "loops[0]", "missing key 'anchor'"}));
  f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nloops:\n  - {name: pin, kind: point_to_world, link: lower, "
                                 "point: [0, 0, 0], anchor: [0, 0, 0], length: 1}\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "loops[0].length", "does not apply"}));
}

TEST_F(BadInput, PlanarFalseWithAPlanarBase) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nfloating_base: planar\nplanar: false\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "planar: false", "floating_base: planar"}));
}

TEST_F(BadInput, SpatialBaseWithPlanarContacts) {
  const std::string f = writeArm(ArmUrdf{}.text(), "urdf: arm.urdf\nfloating_base: spatial\nplanar: true\n");
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "planar: true", "floating_base: spatial"}));
}

// -------------------------------------------------------------- API ----

class BadArguments : public BadInput {
 protected:
  void SetUp() override {
    BadInput::SetUp();
    model_ = loadModel(writeArm(ArmUrdf{}.text()));
    set_ = makeConstraintSet(model_, {"tip"});
  }
  Model model_;
  ConstraintSet set_;
  Eigen::VectorXd q2 = Eigen::VectorXd::Constant(2, 0.3), v2 = Eigen::VectorXd::Constant(2, 0.1),
                  u2 = Eigen::VectorXd::Zero(2), lam2 = Eigen::VectorXd::Zero(2), bad3 = Eigen::VectorXd::Zero(3);
};

TEST_F(BadArguments, WrongSizesNameTheArgument) {
  Data<double> d(model_);
  DerivativeWorkspace ws(model_);
  ForwardDynamicsDerivatives fdd;
  ConstrainedDynamicsDerivatives cdd;
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardKinematics(model_, d, bad3); },
                                          {"forwardKinematics", "'q'", "size 3", "expected 2"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardKinematics(model_, d, q2, bad3); },
                                          {"forwardKinematics", "'v'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, bad3, v2, u2, lam2); },
                                          {"forwardDynamics", "'q'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, q2, bad3, u2, lam2); },
                                          {"forwardDynamics", "'v'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, q2, v2, bad3, lam2); },
                                          {"forwardDynamics", "'u'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, q2, v2, u2, bad3); },
                                          {"forwardDynamics", "'lambda'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { constrainedForwardDynamics(model_, d, set_, bad3, v2, u2); },
                                          {"constrainedForwardDynamics", "'q'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { constrainedForwardDynamics(model_, d, set_, q2, bad3, u2); },
                                          {"constrainedForwardDynamics", "'v'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { constrainedForwardDynamics(model_, d, set_, q2, v2, bad3); },
                                          {"constrainedForwardDynamics", "'u'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { forwardDynamicsDerivatives(model_, ws, set_, bad3, v2, u2, lam2, fdd); },
      {"forwardDynamicsDerivatives", "'q'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { forwardDynamicsDerivatives(model_, ws, set_, q2, bad3, u2, lam2, fdd); },
      {"forwardDynamicsDerivatives", "'v'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { forwardDynamicsDerivatives(model_, ws, set_, q2, v2, bad3, lam2, fdd); },
      {"forwardDynamicsDerivatives", "'u'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { forwardDynamicsDerivatives(model_, ws, set_, q2, v2, u2, bad3, fdd); },
      {"forwardDynamicsDerivatives", "'lambda'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { constrainedForwardDynamicsDerivatives(model_, ws, set_, bad3, v2, u2, cdd); },
      {"constrainedForwardDynamicsDerivatives", "'q'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { constrainedForwardDynamicsDerivatives(model_, ws, set_, q2, bad3, u2, cdd); },
      {"constrainedForwardDynamicsDerivatives", "'v'"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { constrainedForwardDynamicsDerivatives(model_, ws, set_, q2, v2, bad3, cdd); },
      {"constrainedForwardDynamicsDerivatives", "'u'"}));
}

TEST_F(BadArguments, NonFiniteInputsToDerivatives) {
  DerivativeWorkspace ws(model_);
  ForwardDynamicsDerivatives fdd;
  ConstrainedDynamicsDerivatives cdd;
  Eigen::VectorXd qnan = q2;
  qnan(1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { forwardDynamicsDerivatives(model_, ws, set_, qnan, v2, u2, lam2, fdd); },
      {"forwardDynamicsDerivatives", "'q'", "index 1"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { constrainedForwardDynamicsDerivatives(model_, ws, set_, qnan, v2, u2, cdd); },
      {"constrainedForwardDynamicsDerivatives", "'q'", "index 1"}));
  Eigen::VectorXd lam_inf = lam2;
  lam_inf(0) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { forwardDynamicsDerivatives(model_, ws, set_, q2, v2, u2, lam_inf, fdd); },
      {"forwardDynamicsDerivatives", "'lambda'", "index 0"}));
}

// ----------------------------------------------------- size budgets ----

/// A "billion laughs" YAML document: 9 levels of 10 aliases of the level
/// before, 10^9 nodes once its aliases are followed (a few hundred bytes).
std::string aliasBomb(const std::string& under_key) {
  std::string s = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 8; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    s += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 10; ++k) s += ", " + prev;
    s += "]\n";
  }
  return s + under_key + ": *l8\n";
}

// An alias bomb in a model file is refused by the node budget (before, the
// recursive duplicate-key check walked its 10^9 nodes for hours).
TEST_F(BadInput, ModelFileAliasBombIsRefusedByTheNodeBudget) {
  const std::string f = writeArm(ArmUrdf{}.text(), std::string(kGoodModel) + aliasBomb("description"));
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(f); }, {"model.yaml", "100000 nodes", "alias"}));
}

// /dev/zero as the model file or as the URDF: refused by the input file
// budget, naming the file (before: memory grew to std::bad_alloc).
TEST_F(BadInput, DevZeroAsModelFileOrUrdfIsRefusedByTheFileBudget) {
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel("/dev/zero"); },
                                       {"/dev/zero", "the model file", "larger than the input budget of 64 MiB"}));
  const std::string f = write("model.yaml", "urdf: /dev/zero\nplanar: true\n");
  EXPECT_TRUE(throwsNaming<InputError>(
      [&] { loadModel(f); }, {"model.yaml", "urdf", "/dev/zero", "the URDF", "larger than the input budget"}));
  EXPECT_TRUE(throwsNaming<InputError>([&] { loadModel(dir_.string()); }, {dir_.string(), "is a directory"}));
}

// The public dynamics entry points refuse a NaN or infinite state, input or
// force instead of returning NaN (or a plausible λ of zeros).
TEST_F(BadArguments, NonFiniteInputsToDynamics) {
  Data<double> d(model_);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  Eigen::VectorXd qnan = q2, vinf = v2, unan = u2, lnan = lam2;
  qnan(1) = nan;
  vinf(0) = -inf;
  unan(1) = nan;
  lnan(1) = nan;
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, qnan, v2, u2, lam2); },
                                          {"forwardDynamics", "'q'", "index 1"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, q2, vinf, u2, lam2); },
                                          {"forwardDynamics", "'v'", "index 0"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, q2, v2, unan, lam2); },
                                          {"forwardDynamics", "'u'", "index 1"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { forwardDynamics(model_, d, set_, q2, v2, u2, lnan); },
                                          {"forwardDynamics", "'lambda'", "index 1"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { constrainedForwardDynamics(model_, d, set_, qnan, v2, u2); },
                                          {"constrainedForwardDynamics", "'q'", "index 1"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { constrainedForwardDynamics(model_, d, set_, q2, vinf, u2); },
                                          {"constrainedForwardDynamics", "'v'", "index 0"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { constrainedForwardDynamics(model_, d, set_, q2, v2, unan); },
                                          {"constrainedForwardDynamics", "'u'", "index 1"}));
  // Expressions are checked too (no .data() needed).
  EXPECT_TRUE(throwsNaming<ArgumentError>(
      [&] { constrainedForwardDynamics(model_, d, set_, q2 + 0.0 * qnan, v2, u2); },
      {"constrainedForwardDynamics", "'q'"}));
}

TEST_F(BadArguments, UnknownContactName) {
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { makeConstraintSet(model_, {"tip", "heel"}); },
                                          {"unknown contact 'heel'", "tip"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { makeConstraintSet(model_, {"tip", "tip"}); },
                                          {"'tip'", "twice"}));
}

}  // namespace
