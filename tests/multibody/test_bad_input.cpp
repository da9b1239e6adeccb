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
      throwsNaming<InputError>([&] { loadModel(f); }, {"arm.urdf", "link 'lower'", "not positive definite"}));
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

TEST_F(BadArguments, UnknownContactName) {
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { makeConstraintSet(model_, {"tip", "heel"}); },
                                          {"unknown contact 'heel'", "tip"}));
  EXPECT_TRUE(throwsNaming<ArgumentError>([&] { makeConstraintSet(model_, {"tip", "tip"}); },
                                          {"'tip'", "twice"}));
}

}  // namespace
