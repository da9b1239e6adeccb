// Trajectory files (trajectory/trajectory_file.h): a two-mode plan of
// robots/box_with_leg (flight, then stance on the foot after an impact)
// written and read back, and the refusals: another robot, an edited model, a
// truncated file, wrong sizes, missing and unknown keys.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "common/error.h"
#include "common/json_file.h"
#include "trajectory/model_hash.h"
#include "trajectory/trajectory_file.h"

using namespace dircon;
using namespace dircon::trajectory;
using Eigen::MatrixXd;
using Eigen::VectorXd;
namespace fs = std::filesystem;

namespace {

std::string modelFile(const std::string& robot) { return std::string(DIRCON_ROBOTS_DIR) + "/" + robot + "/model.yaml"; }

/// A scratch directory per test process.
fs::path scratch() {
  const fs::path dir = fs::path(::testing::TempDir()) / ("dircon_trajectory_file_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

/// Smooth made-up samples (the file does not care whether they are physical).
MatrixXd samples(int rows, const VectorXd& t, double phase) {
  MatrixXd M(rows, t.size());
  for (int i = 0; i < rows; ++i)
    for (Eigen::Index k = 0; k < t.size(); ++k) M(i, k) = std::sin(phase + 0.7 * i + 3.1 * t(k)) / 3.0;
  return M;
}

/// box_with_leg (nq = 4, nu = 1): flight on [0, 0.3] (no forces), stance on
/// the foot (d = 2) on [0.3, 0.6] with an impulse; state breakpoints at knots
/// and midpoints as a Hermite–Simpson plan has them.
Trajectory boxPlan() {
  std::vector<Mode> modes;
  const double t0[] = {0.0, 0.3};
  for (int j = 0; j < 2; ++j) {
    const VectorXd knots = VectorXd::LinSpaced(5, t0[j], t0[j] + 0.3);
    const VectorXd times = VectorXd::LinSpaced(9, t0[j], t0[j] + 0.3);
    const int d = j == 0 ? 0 : 2;
    Mode M{j == 0 ? "flight" : "stance",
           j == 0 ? std::vector<std::string>{} : std::vector<std::string>{"foot"},
           CubicHermiteSpline(times, samples(8, times, j), samples(8, times, 1.0 + j)),
           FirstOrderHold(knots, samples(1, knots, 2.0 + j)),
           FirstOrderHold(times, samples(d, times, 3.0 + j)),
           knots,
           j == 0 ? VectorXd() : VectorXd(Eigen::Vector2d(0.25, 14.5))};
    modes.push_back(std::move(M));
  }
  return Trajectory("box_with_leg", 4, 1, std::move(modes));
}

double maxDiff(const MatrixXd& a, const MatrixXd& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  return a.size() ? (a - b).cwiseAbs().maxCoeff() : 0.0;
}

/// Expects InputError mentioning every fragment.
void expectInputError(const std::function<void()>& f, const std::vector<std::string>& fragments) {
  try {
    f();
    ADD_FAILURE() << "no InputError thrown";
  } catch (const InputError& e) {
    for (const auto& frag : fragments) EXPECT_NE(std::string(e.what()).find(frag), std::string::npos) << e.what();
  }
}

void writeText(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

/// boxPlan() saved as <scratch>/box.trajectory.json; returns that path.
fs::path savedBoxPlan() {
  const fs::path file = scratch() / "box.trajectory.json";
  saveTrajectory(file, boxPlan(), modelFile("box_with_leg"));
  return file;
}

}  // namespace

TEST(TrajectoryFile, RoundTripKeepsEveryNumber) {
  const Trajectory plan = boxPlan();
  const fs::path file = scratch() / "box.trajectory.json";
  saveTrajectory(file, plan, modelFile("box_with_leg"));
  const Trajectory back = loadTrajectory(file, modelFile("box_with_leg"));
  ASSERT_EQ(back.numModes(), 2);
  EXPECT_EQ(back.robot(), "box_with_leg");
  EXPECT_EQ(back.nq(), 4);
  EXPECT_EQ(back.nu(), 1);
  // nlohmann writes the shortest text that parses back to the same double,
  // so the round trip is exact; asserted with a tolerance of 1e-15 (absolute
  // on O(1) numbers) so that a change to fixed precision would fail.
  const double tol = 1e-15;
  for (int j = 0; j < 2; ++j) {
    const Mode &a = plan.mode(j), &b = back.mode(j);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.contacts, b.contacts);
    EXPECT_LE(maxDiff(a.state.times(), b.state.times()), tol);
    EXPECT_LE(maxDiff(a.state.values(), b.state.values()), tol);
    EXPECT_LE(maxDiff(a.state.slopes(), b.state.slopes()), tol);
    EXPECT_LE(maxDiff(a.input.times(), b.input.times()), tol);
    EXPECT_LE(maxDiff(a.input.values(), b.input.values()), tol);
    EXPECT_LE(maxDiff(a.force.times(), b.force.times()), tol);
    EXPECT_LE(maxDiff(a.force.values(), b.force.values()), tol);
    EXPECT_LE(maxDiff(a.knot_times, b.knot_times), tol);
    EXPECT_LE(maxDiff(a.impulse, b.impulse), tol);
  }
  EXPECT_EQ(back.mode(0).impulse.size(), 0);
  EXPECT_EQ(back.mode(1).impulse.size(), 2);
  // The loaded plan evaluates like the original between its samples (and
  // takes the post-impact mode at the boundary).
  for (double t : {0.0, 0.0123, 0.29, 0.3, 0.4567, 0.6}) {
    EXPECT_LE(maxDiff(plan.state(t), back.state(t)), 1e-14) << t;
    EXPECT_LE(maxDiff(plan.input(t), back.input(t)), 1e-14) << t;
  }
  // The file carries the robot's model hash (as provenance.json's model_sha256).
  const nlohmann::json doc = readJsonFile(file, "test");
  EXPECT_EQ(doc["robot"]["model_sha256"].get<std::string>(), hashModelFiles(modelFile("box_with_leg")).sha256);
  EXPECT_EQ(doc["robot"]["model_sha256"].get<std::string>().size(), 64u);
}

TEST(TrajectoryFile, RefusesAnotherRobotAndAnEditedModel) {
  const fs::path file = savedBoxPlan(), dir = file.parent_path();
  expectInputError([&] { loadTrajectory(file, modelFile("acrobot")); },
                   {file.string(), "robot.name", "'box_with_leg'", "'acrobot'"});
  // A copy of the robot with one URDF inertia changed: same name, other hash.
  const fs::path robot = dir / "box_with_leg";
  fs::create_directories(robot);
  fs::copy_file(modelFile("box_with_leg"), robot / "model.yaml", fs::copy_options::overwrite_existing);
  std::string urdf = readTextFile(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/box_with_leg.urdf", "urdf");
  const size_t at = urdf.find("<mass value=\"5.0\"/>");
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, 19, "<mass value=\"5.5\"/>");
  writeText(robot / "box_with_leg.urdf", urdf);
  expectInputError([&] { loadTrajectory(file, (robot / "model.yaml").string()); },
                   {file.string(), "robot.model_sha256", "another version of robot 'box_with_leg'"});
  // Saving a plan for a model it does not fit is refused too.
  EXPECT_THROW(saveTrajectory(dir / "x.json", boxPlan(), modelFile("acrobot")), ArgumentError);
}

TEST(TrajectoryFile, RefusesTruncatedAndMalformedFiles) {
  const fs::path file = savedBoxPlan(), dir = file.parent_path();
  const std::string text = readTextFile(file, "test");
  const fs::path cut = dir / "truncated.json";
  writeText(cut, text.substr(0, text.size() / 2));
  expectInputError([&] { loadTrajectory(cut, modelFile("box_with_leg")); }, {cut.string(), "malformed JSON"});
  expectInputError([&] { loadTrajectory(dir / "absent.json", modelFile("box_with_leg")); },
                   {"absent.json", "cannot open"});
}

TEST(TrajectoryFile, RefusesWrongSizesAndKeys) {
  const fs::path file = savedBoxPlan(), dir = file.parent_path();
  const nlohmann::json good = readJsonFile(file, "test");
  const fs::path bad = dir / "bad.json";
  const auto expectRefused = [&](const std::function<void(nlohmann::json&)>& edit,
                                 const std::vector<std::string>& fragments) {
    nlohmann::json doc = good;
    edit(doc);
    writeText(bad, doc.dump());
    std::vector<std::string> all = fragments;
    all.push_back(bad.string());
    expectInputError([&] { loadTrajectory(bad, modelFile("box_with_leg")); }, all);
  };
  expectRefused([](auto& d) { d["modes"][1]["state"]["values"][3].erase(0); },
                {"modes[1].state.values[3]", "has 7 numbers, expected 2 nq = 8"});
  expectRefused([](auto& d) { d["modes"][1]["force"]["values"][0].push_back(1.0); },
                {"modes[1].force.values[0]", "expected d = 2"});
  expectRefused([](auto& d) { d["modes"][0]["input"]["values"].erase(0); },
                {"modes[0].input.values", "expected one per time (5)"});
  expectRefused([](auto& d) { d["modes"][1]["impulse"] = {1.0, 2.0, 3.0}; }, {"modes[1].impulse", "has 3 numbers"});
  expectRefused([](auto& d) { d["modes"][0].erase("knot_times"); }, {"modes[0].knot_times", "missing"});
  // Knot times out of order (each still a breakpoint of the state): issue 23.
  expectRefused([](auto& d) { std::swap(d["modes"][0]["knot_times"][1], d["modes"][0]["knot_times"][2]); },
                {"modes[0].knot_times[2]", "strictly increasing"});
  expectRefused([](auto& d) { d["modes"][0]["colour"] = "red"; }, {"modes[0].colour", "unknown key"});
  expectRefused([](auto& d) { d["robot"]["nq"] = 5; }, {"robot", "nq = 5"});
  expectRefused([](auto& d) { d["version"] = 2; }, {"version", "2 is not supported"});
  expectRefused([](auto& d) { d["format"] = "csv"; }, {"format", "'csv'"});
  expectRefused([](auto& d) { d["modes"][1]["contacts"] = {"hand"}; }, {"modes[1].contacts", "hand"});
  expectRefused([](auto& d) { d["modes"][1]["start_time"] = 0.31; }, {"modes[1].start_time", "not the state's first"});
  expectRefused([](auto& d) { d["modes"][0]["state"]["values"][2][1] = "x"; },
                {"modes[0].state.values[2][1]", "expected a number"});
  // Modes that do not join in time (the Trajectory constructor's check).
  expectRefused(
      [](auto& d) {
        auto& m = d["modes"][1];
        for (auto* times : {&m["state"]["times"], &m["input"]["times"], &m["force"]["times"], &m["knot_times"]})
          for (auto& t : *times) t = t.template get<double>() + 0.1;
        m["start_time"] = m["start_time"].template get<double>() + 0.1;
        m["end_time"] = m["end_time"].template get<double>() + 0.1;
      },
      {"modes: ", "modes must be consecutive"});
}
