// The suite's robots (robots/<name>/model.yaml, written by
// robots/generate_robots.py): sizes, masses, actuation, springs, torque
// limits, and the home configurations (loops closed, feet on the ground,
// H(q_home) symmetric positive definite).
//
// Expected masses are recomputed here from the Atlas reference table
// (/work/shared/reference/atlas_parameters.md), independently of the
// generator's arithmetic.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "common/error.h"
#include "multibody/dynamics.h"

using namespace dircon::multibody;

namespace {

// ---- Atlas masses (kg), straight from the reference table.
constexpr double kPelvis = 9.509, kLtorso = 2.270, kMtorso = 0.799, kUtorso = 84.409;
constexpr double kHead = 1.42 + 0.5;  // head + sensors
constexpr double kLeg = 1.959 + 0.898 + 8.204 + 4.515 + 0.125 + 2.41;               // uglut..foot
constexpr double kArm = 4.466 + 3.899 + 4.386 + 3.248 + 2.4798 + 0.648 + 0.5839;     // clav..hand
constexpr double kAtlas = kPelvis + kLtorso + kMtorso + kUtorso + kHead + 2 * kLeg + 2 * kArm;
constexpr double kInf = std::numeric_limits<double>::infinity();

struct Expected {
  std::string name;
  int nq, nu, contacts, loop_rows;
  double mass;
  FloatingBase base;
  std::map<std::string, double> torque_limits;  ///< every actuated joint, by name
};

void PrintTo(const Expected& e, std::ostream* os) { *os << e.name; }

const std::vector<Expected>& expectations() {
  static const std::vector<Expected> e = {
      {"planar_biped", 10, 5, 4, 0, kAtlas, FloatingBase::kPlanar,
       {{"back", 445}, {"left_hip", 840}, {"left_knee", 890}, {"right_hip", 840}, {"right_knee", 890}}},
      {"planar_climber", 11, 8, 5, 0, kAtlas, FloatingBase::kPlanar,
       {{"left_hip", 840}, {"left_knee", 890}, {"left_ankle", 740}, {"right_hip", 840}, {"right_knee", 890},
        {"right_ankle", 740}, {"shoulder", 2 * 99}, {"elbow", 2 * 112}}},
      {"biped3d", 18, 12, 8, 0, kAtlas, FloatingBase::kSpatial,
       {{"left_hip_yaw", 275}, {"left_hip_roll", 530}, {"left_hip_pitch", 840}, {"left_knee", 890},
        {"left_ankle_pitch", 740}, {"left_ankle_roll", 360}, {"right_hip_yaw", 275}, {"right_hip_roll", 530},
        {"right_hip_pitch", 840}, {"right_knee", 890}, {"right_ankle_pitch", 740}, {"right_ankle_roll", 360}}},
      {"acrobot", 2, 1, 0, 0, 2.0, FloatingBase::kNone, {{"elbow", kInf}}},
      {"four_bar", 3, 1, 0, 2, 2.0 * (0.2 + 0.7 + 0.5), FloatingBase::kNone, {{"crank", 20}}},
      {"pendulum_maximal", 2, 0, 0, 1, 1.0 + 1e-9, FloatingBase::kNone, {}},
      {"box_with_leg", 4, 1, 3, 0, 6.0, FloatingBase::kPlanar, {{"hip", 50}}},
  };
  return e;
}

std::string modelFile(const std::string& robot) { return std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml"; }

class RobotModel : public ::testing::TestWithParam<Expected> {};

TEST_P(RobotModel, SizesMassAndActuation) {
  const Expected& e = GetParam();
  const Model m = loadModel(modelFile(e.name));
  EXPECT_EQ(m.nq(), e.nq);
  EXPECT_EQ(m.nx(), 2 * e.nq);
  EXPECT_EQ(m.nu(), e.nu);
  EXPECT_EQ(static_cast<int>(m.contacts.size()), e.contacts);
  EXPECT_EQ(constraintRows(m, ConstraintSet{}), e.loop_rows);
  EXPECT_EQ(m.floating_base, e.base);
  EXPECT_NEAR(m.totalMass(), e.mass, 1e-9);
  ASSERT_EQ(static_cast<int>(m.actuated.size()), e.nu);
  for (int k = 0; k < m.nu(); ++k) {
    const std::string& joint = m.actuated[k];
    ASSERT_TRUE(e.torque_limits.count(joint)) << e.name << ": unexpected actuated joint " << joint;
    EXPECT_EQ(m.torque_limit(k), e.torque_limits.at(joint)) << joint;
    // B maps input k onto exactly that joint's coordinate.
    EXPECT_EQ(m.B.col(k).sum(), 1.0);
    EXPECT_EQ(m.B(m.jointIndex(joint), k), 1.0) << joint;
  }
}

TEST_P(RobotModel, HomeMassMatrixIsSymmetricPositiveDefinite) {
  const Model m = loadModel(modelFile(GetParam().name));
  ASSERT_EQ(m.q_home.size(), m.nq());
  EXPECT_TRUE((m.q_home.array() >= m.q_lower.array()).all() && (m.q_home.array() <= m.q_upper.array()).all());
  Data<double> d(m);
  forwardKinematics(m, d, m.q_home);
  const Eigen::MatrixXd H = massMatrix(m, d);
  EXPECT_LE((H - H.transpose()).norm(), 1e-12 * H.norm());
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(H).eigenvalues();
  std::cout << GetParam().name << ": eig(H(q_home)) in [" << eig.minCoeff() << ", " << eig.maxCoeff() << "]\n";
  EXPECT_GT(eig.minCoeff(), 1e-9 * eig.maxCoeff());
}

INSTANTIATE_TEST_SUITE_P(AllRobots, RobotModel, ::testing::ValuesIn(expectations()),
                         [](const auto& info) { return info.param.name; });

// ---- springs: only the planar biped's ankles are passive spring-dampers.
TEST(RobotModels, PlanarBipedAnkleSprings) {
  const Model m = loadModel(modelFile("planar_biped"));
  for (int i = 0; i < m.nv(); ++i) {
    const std::string joint = m.coordinateNames()[i];
    const bool ankle = joint == "left_ankle" || joint == "right_ankle";
    EXPECT_EQ(m.stiffness(i), ankle ? 10.0 : 0.0) << joint;
    EXPECT_EQ(m.damping(i), ankle ? 2.0 : 0.0) << joint;
    EXPECT_EQ(m.q_rest(i), 0.0) << joint;
    EXPECT_EQ(m.B.row(i).sum(), ankle || joint.rfind("base_", 0) == 0 ? 0.0 : 1.0) << joint;
  }
  const Model climber = loadModel(modelFile("planar_climber"));
  EXPECT_EQ(climber.stiffness.norm(), 0.0);
  EXPECT_EQ(climber.damping.norm(), 0.0);
}

TEST(RobotModels, CoordinateNames) {
  const std::vector<std::string> planar = {"base_x", "base_z", "base_pitch", "back", "left_hip", "left_knee",
                                           "left_ankle", "right_hip", "right_knee", "right_ankle"};
  EXPECT_EQ(loadModel(modelFile("planar_biped")).coordinateNames(), planar);
  const auto climber = loadModel(modelFile("planar_climber")).coordinateNames();
  EXPECT_EQ(std::set<std::string>(climber.begin(), climber.end()),
            (std::set<std::string>{"base_x", "base_z", "base_pitch", "left_hip", "left_knee", "left_ankle",
                                   "right_hip", "right_knee", "right_ankle", "shoulder", "elbow"}));
}

// ---- Spong's acrobot mass matrix, closed form.
TEST(RobotModels, AcrobotMassMatrix) {
  const Model m = loadModel(modelFile("acrobot"));
  Data<double> d(m);
  Eigen::VectorXd q(2);
  q << 0.3, 0.7;
  forwardKinematics(m, d, q);
  const Eigen::MatrixXd H = massMatrix(m, d);
  const double l1 = 1, m1 = 1, m2 = 1, lc1 = 0.5, lc2 = 1, I1 = 0.083, I2 = 0.33, c2 = std::cos(0.7);
  EXPECT_NEAR(H(0, 0), m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2, 1e-12);
  EXPECT_NEAR(H(0, 1), m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2, 1e-12);
  EXPECT_NEAR(H(1, 1), m2 * lc2 * lc2 + I2, 1e-12);
  EXPECT_EQ(m.q_home, Eigen::VectorXd::Zero(2));
}

// ---- loop closures hold at home, and the check notices a perturbation.
TEST(RobotModels, LoopsClosedAtHome) {
  for (const std::string robot : {"four_bar", "pendulum_maximal"}) {
    const Model m = loadModel(modelFile(robot));
    Data<double> d(m);
    Eigen::VectorXd phi;
    forwardKinematics(m, d, m.q_home);
    constraintKinematics<double>(m, d, ConstraintSet{}, &phi, nullptr, nullptr);
    ASSERT_EQ(phi.size(), robot == "four_bar" ? 2 : 1);
    EXPECT_LT(phi.cwiseAbs().maxCoeff(), 1e-10) << robot;
    Eigen::VectorXd q = m.q_home;
    q(0) += 0.05;
    forwardKinematics(m, d, q);
    constraintKinematics<double>(m, d, ConstraintSet{}, &phi, nullptr, nullptr);
    EXPECT_GT(phi.cwiseAbs().maxCoeff(), 1e-3) << robot << ": the closure check is blind to q";
  }
  // The maximal-coordinate bob sits where the 1 m pendulum at q = 0.5 does.
  const Model m = loadModel(modelFile("pendulum_maximal"));
  EXPECT_NEAR(m.q_home(m.jointIndex("slide_x")), std::sin(0.5), 1e-15);
  EXPECT_NEAR(m.q_home(m.jointIndex("slide_z")), -std::cos(0.5), 1e-15);
}

// ---- bipeds stand at home: every foot contact on z = 0, COM above the soles.
TEST(RobotModels, BipedFeetOnGroundAtHome) {
  Eigen::Vector3d com_first;
  for (const std::string robot : {"planar_biped", "planar_climber", "biped3d"}) {
    const Model m = loadModel(modelFile(robot));
    Data<double> d(m);
    forwardKinematics(m, d, m.q_home);
    double x_min = kInf, x_max = -kInf;
    for (const auto& c : m.contacts) {
      const Eigen::Vector3d p = pointPosition(d, c);
      if (c.name == "hand") {
        EXPECT_GT(p.z(), 0.3) << robot << ": the hand should hang clear of the ground";
        continue;
      }
      EXPECT_NEAR(p.z(), 0.0, 1e-12) << robot << " " << c.name;
      x_min = std::min(x_min, p.x());
      x_max = std::max(x_max, p.x());
    }
    const Eigen::Vector3d com = centerOfMass(m, d);
    EXPECT_GT(com.x(), x_min) << robot;
    EXPECT_LT(com.x(), x_max) << robot;
    EXPECT_GT(com.z(), 0.9) << robot;
    // The three lumpings of the same Atlas at the same pose agree on the COM.
    if (robot == "planar_biped") com_first = com;
    else EXPECT_LT((com - com_first).norm(), 1e-12) << robot;
  }
}

// ---- the mirror map of the model file: mirroring a pose across the sagittal
// plane puts each contact where its left/right twin was, reflected (y -> -y).
TEST(RobotModels, BipedMirrorMapsSwapTheLegs) {
  for (const std::string robot : {"planar_biped", "biped3d"}) {
    const Model m = loadModel(modelFile(robot));
    ASSERT_TRUE(m.mirror.has_value()) << robot << ": the model file declares no mirror map";
    const MirrorMap& M = *m.mirror;
    Eigen::VectorXd q = m.q_home;
    for (int i = 0; i < m.nq(); ++i) q(i) += 0.1 * std::sin(1.0 + 3.0 * i);  // a pose without symmetry
    EXPECT_EQ(M.apply(M.apply(q)), q) << robot;
    EXPECT_LT((M.apply(m.q_home) - m.q_home).cwiseAbs().maxCoeff(), 1e-12) << robot << ": home is symmetric";
    Data<double> d(m), d_mirror(m);
    forwardKinematics(m, d, q);
    forwardKinematics(m, d_mirror, M.apply(q));
    for (const auto& c : m.contacts) {
      std::string twin = c.name;
      const bool left = twin.rfind("left_", 0) == 0;
      twin = (left ? "right_" : "left_") + twin.substr(left ? 5 : 6);
      // biped3d's sole corners are named by the edge (toe_left = outer on the left foot): the edge swaps too.
      for (auto [a, b] : {std::pair<std::string, std::string>{"_left", "_right"}, {"_right", "_left"}})
        if (twin.size() > a.size() && twin.compare(twin.size() - a.size(), a.size(), a) == 0) {
          twin = twin.substr(0, twin.size() - a.size()) + b;
          break;
        }
      Eigen::Vector3d p = pointPosition(d, m.contacts[m.contactIndex(twin)]);
      p.y() = -p.y();
      EXPECT_LT((pointPosition(d_mirror, c) - p).norm(), 1e-12) << robot << " " << c.name << " vs " << twin;
    }
  }
  EXPECT_FALSE(loadModel(modelFile("acrobot")).mirror.has_value());
}

// ---- the home key: zeros by default, unknown joints rejected with file and key.
TEST(RobotModels, HomeKey) {
  const Model pendulum = loadModel(modelFile("pendulum"));
  EXPECT_EQ(pendulum.q_home, Eigen::VectorXd::Zero(1));

  const auto dir = std::filesystem::temp_directory_path() / "dircon_test_robot_models";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "bad_home.yaml").string();
  auto write = [&](const std::string& home) {
    std::ofstream(file) << "urdf: " << DIRCON_ROBOTS_DIR << "/pendulum/pendulum.urdf\nhome: " << home << "\n";
  };
  write("{no_such_joint: 0.1}");
  try {
    loadModel(file);
    ADD_FAILURE() << "an unknown home joint was accepted";
  } catch (const dircon::InputError& err) {
    const std::string what = err.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find("home"), std::string::npos) << what;
    EXPECT_NE(what.find("no_such_joint"), std::string::npos) << what;
  }
  write("{pivot: .nan}");
  EXPECT_THROW(loadModel(file), dircon::InputError);
  write("[1, 2]");
  EXPECT_THROW(loadModel(file), dircon::InputError);
  write("{pivot: 0.25}");
  EXPECT_EQ(loadModel(file).q_home(0), 0.25);
  std::filesystem::remove_all(dir);
}

// ---- the committed files are what the generator writes.
TEST(RobotModels, GeneratedFilesAreUpToDate) {
  const std::string cmd = "/usr/bin/python3 " + std::string(DIRCON_SOURCE_DIR) + "/robots/generate_robots.py --check";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
}

}  // namespace
