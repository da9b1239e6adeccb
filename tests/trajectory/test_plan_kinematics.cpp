// The kinematics export of a plan (trajectory/plan_kinematics.h), what the
// figures draw: planar_biped standing at its home pose (the model file's
// facts: both feet flat on z = 0, toe 0.1728 m ahead of the ankle and heel
// 0.0876 m behind it, the pelvis at base_z), the λ rows of the active
// contacts as world forces, the sample times, the terrain stored in the
// trajectory file and back, its drawable geometry, and the size budget.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <map>
#include <set>

#include "common/error.h"
#include "common/json_file.h"
#include "expect_argument_error.h"
#include "trajectory/model_hash.h"
#include "trajectory/plan_kinematics.h"
#include "trajectory/trajectory_file.h"

using namespace dircon;
using namespace dircon::trajectory;
using dircon::trajectory_testing::expectArgumentError;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using nlohmann::json;
namespace fs = std::filesystem;

namespace {

std::string modelFile(const std::string& robot) { return std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml"; }

const std::vector<std::string> kFeet = {"left_toe", "left_heel", "right_toe", "right_heel"};

/// planar_biped holding q at rest for `modes` consecutive modes of 0.1 s, all
/// four foot contacts active, λ = (1, 2, ..., 8) at every breakpoint.
Trajectory standing(const multibody::Model& model, const VectorXd& q, int modes = 1) {
  std::vector<Mode> list;
  VectorXd x = VectorXd::Zero(2 * model.nq());
  x.head(model.nq()) = q;
  VectorXd lambda(8);
  for (int r = 0; r < 8; ++r) lambda(r) = r + 1.0;
  for (int j = 0; j < modes; ++j) {
    const VectorXd t = VectorXd::LinSpaced(3, 0.1 * j, 0.1 * (j + 1));
    list.push_back(Mode{"stand" + std::to_string(j), kFeet,
                        CubicHermiteSpline(t, x.replicate(1, 3), MatrixXd::Zero(x.size(), 3)),
                        FirstOrderHold(t, MatrixXd::Zero(model.nu(), 3)), FirstOrderHold(t, lambda.replicate(1, 3)),
                        t, VectorXd()});
  }
  return Trajectory(model.name, model.nq(), model.nu(), std::move(list));
}

KinematicsRequest request(int samples = 5) {
  KinematicsRequest r;
  r.samples_per_mode = samples;
  r.terrain = multibody::Terrain::step(0.35, 0.3);
  r.terrain_source = "the test";
  r.model_sha256 = "abc";
  r.trajectory_file = "standing.trajectory.json";
  return r;
}

/// {point name: its world position at sample k}.
std::map<std::string, Eigen::Vector3d> pointsAt(const json& doc, size_t k) {
  std::map<std::string, Eigen::Vector3d> out;
  const json& points = doc["figure"]["points"];
  for (size_t i = 0; i < points.size(); ++i) {
    const auto p = doc["samples"]["p_W"][k][i].get<std::vector<double>>();
    out[points[i]["name"].get<std::string>()] = Eigen::Vector3d(p[0], p[1], p[2]);
  }
  return out;
}

TEST(PlanKinematics, PlanarBipedHomePoseHasBothFeetFlatOnTheGround) {
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const json doc = planKinematics(model, standing(model, model.q_home), request());
  EXPECT_EQ(doc["robot"]["name"], "planar_biped");
  EXPECT_EQ(doc["coordinates"][3], "back");
  EXPECT_EQ(doc["base_coordinates"], 3);
  const auto p = pointsAt(doc, 1);
  for (const auto& c : kFeet) EXPECT_NEAR(p.at(c)(2), 0.0, 1e-9) << c;
  for (const char* side : {"left", "right"}) {
    const std::string s(side);
    EXPECT_NEAR(p.at(s + "_toe")(0) - p.at(s + "_heel")(0), 0.1728 + 0.0876, 1e-9) << s;
    EXPECT_NEAR(p.at(s + "_toe")(0) - p.at(s + "_foot")(0), 0.1728, 1e-9) << s;
    EXPECT_NEAR(p.at(s + "_foot")(2), 0.07645, 1e-9) << s;
  }
  for (int axis : {0, 2})  // the home pose is symmetric: the feet differ only by the hip width (y)
    EXPECT_NEAR(p.at("left_toe")(axis) - p.at("right_toe")(axis), 0.0, 1e-12);
  EXPECT_NEAR(p.at("pelvis")(2), model.q_home(1), 1e-12);
  EXPECT_NEAR(p.at("pelvis")(0), 0.0, 1e-12);
}

TEST(PlanKinematics, TheFigureJoinsEachLinkToItsParentAndEachFootsContacts) {
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const json doc = planKinematics(model, standing(model, model.q_home), request());
  std::set<std::pair<std::string, std::string>> joined;
  const json& f = doc["figure"];
  for (const auto& s : f["segments"])
    joined.insert({f["points"][s["from"].get<int>()]["name"].get<std::string>(),
                   f["points"][s["to"].get<int>()]["name"].get<std::string>()});
  for (const auto& [a, b] : std::vector<std::pair<std::string, std::string>>{
           {"pelvis", "left_thigh"}, {"left_thigh", "left_shin"}, {"left_shin", "left_foot"}, {"left_foot", "left_toe"},
           {"left_foot", "left_heel"}, {"left_toe", "left_heel"}, {"pelvis", "torso"}})
    EXPECT_TRUE(joined.count({a, b})) << a << " - " << b;
  for (const auto& s : f["segments"])  // no segment from the floating base's virtual bodies
    EXPECT_EQ(f["points"][s["from"].get<int>()]["name"].get<std::string>().rfind("base_", 0), std::string::npos);
}

TEST(PlanKinematics, ContactForcesAreTheContactsLambdaRowsAlongTheWorldAxes) {
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const json doc = planKinematics(model, standing(model, model.q_home), request());
  // No loops: contact k of the mode has rows 2k (x) and 2k + 1 (z).
  const json& f = doc["samples"]["contact_force_W"][2];
  for (int k = 0; k < 4; ++k) {
    const int c = model.contactIndex(kFeet[k]);
    EXPECT_EQ(f[c].get<std::vector<double>>(), (std::vector<double>{2.0 * k + 1, 0.0, 2.0 * k + 2})) << kFeet[k];
  }
}

TEST(PlanKinematics, SamplesAreEvenlySpacedPerModeWithTheBreakpointsAndMarkTheKnots) {
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const Trajectory plan = standing(model, model.q_home, 2);
  const std::vector<double> t = modeSampleTimes(plan.mode(0), 5), expected{0.0, 0.025, 0.05, 0.075, 0.1};
  ASSERT_EQ(t.size(), expected.size());
  for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(t[i], expected[i], 1e-15) << i;
  EXPECT_EQ(t[2], 0.05);  // the breakpoint itself, exactly
  const json doc = planKinematics(model, plan, request(3));  // 3 per mode: the breakpoints 0, 0.05, 0.1
  EXPECT_EQ(doc["samples"]["t"].size(), 6u);
  EXPECT_EQ(doc["samples"]["mode"].get<std::vector<int>>(), (std::vector<int>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(doc["samples"]["knot"][1], true);
}

TEST(PlanKinematics, TheTerrainIsStoredInTheTrajectoryFileAndComesBack) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("dircon_plan_kinematics_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const Trajectory plan = standing(model, model.q_home);
  const multibody::Terrain step = multibody::Terrain::step(0.35, 0.3, 0.01);
  saveTrajectory(dir / "step.json", plan, modelFile("planar_biped"), step);
  saveTrajectory(dir / "old.json", plan, modelFile("planar_biped"));
  const auto back = trajectoryTerrain(readJsonFile(dir / "step.json", "t"), dir / "step.json");
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->kind, multibody::Terrain::Kind::kStep);
  EXPECT_EQ(back->step_x, 0.35);
  EXPECT_EQ(back->step_height, 0.3);
  EXPECT_EQ(back->z0, 0.01);
  EXPECT_FALSE(trajectoryTerrain(readJsonFile(dir / "old.json", "t"), dir / "old.json").has_value());
  EXPECT_NO_THROW(loadTrajectory(dir / "step.json", modelFile("planar_biped")));  // the key is known to the loader
  json bad = readJsonFile(dir / "step.json", "t");
  bad["terrain"]["kind"] = "hill";
  try {
    trajectoryFromJson(bad, dir / "bad.json", modelFile("planar_biped"));
    ADD_FAILURE() << "a terrain of kind hill was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json: terrain.kind"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(PlanKinematics, TheStepIsABoxOnTheFarSideOfItsRiserAndTheProfileClimbsIt) {
  const TerrainGeometry up = terrainGeometry(multibody::Terrain::step(0.35, 0.3), -1.0, 2.0, -0.5, 0.5);
  ASSERT_EQ(up.boxes.size(), 1u);
  EXPECT_EQ(up.boxes[0].min, Eigen::Vector3d(0.35, -0.5, 0.0));
  EXPECT_EQ(up.boxes[0].max, Eigen::Vector3d(2.0, 0.5, 0.3));
  ASSERT_EQ(up.profile_xz.size(), 4u);
  EXPECT_EQ(up.profile_xz[2], Eigen::Vector2d(0.35, 0.3));
  const TerrainGeometry down = terrainGeometry(multibody::Terrain::step(0.35, -0.2, 0.1), -1.0, 2.0, -0.5, 0.5);
  ASSERT_EQ(down.boxes.size(), 1u);
  EXPECT_EQ(down.boxes[0].min, Eigen::Vector3d(-1.0, -0.5, -0.1));
  EXPECT_EQ(down.boxes[0].max, Eigen::Vector3d(0.35, 0.5, 0.1));
  const TerrainGeometry flat = terrainGeometry(multibody::Terrain::flat(0.2), -1.0, 2.0, -0.5, 0.5);
  EXPECT_TRUE(flat.boxes.empty());
  ASSERT_EQ(flat.surfaces.size(), 1u);
  EXPECT_EQ(flat.surfaces[0].z, 0.2);
  // The export carries the terrain and its source.
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const json doc = planKinematics(model, standing(model, model.q_home), request());
  EXPECT_EQ(doc["terrain"]["kind"], "step");
  EXPECT_EQ(doc["terrain"]["step_x"], 0.35);
  EXPECT_EQ(doc["terrain"]["source"], "the test");
  EXPECT_EQ(doc["terrain"]["boxes"].size(), 1u);
}

TEST(PlanKinematics, SamplesBeyondTheBudgetAreRefusedNamingTheArgument) {
  const multibody::Model model = multibody::loadModel(modelFile("planar_biped"));
  const Trajectory one = standing(model, model.q_home);
  expectArgumentError([&] { planKinematics(model, one, request(1)); }, "--samples 1");
  expectArgumentError([&] { planKinematics(model, one, request(kMaxKinematicsSamplesPerMode + 1)); }, "--samples 2001");
  // 26 modes of up to 2000 + 3 samples each: more than the 50000 in all.
  const Trajectory many = standing(model, model.q_home, 26);
  expectArgumentError([&] { planKinematics(model, many, request(kMaxKinematicsSamplesPerMode)); }, "budget of 50000");
  EXPECT_NO_THROW(planKinematics(model, many, request(2)));
}

}  // namespace
