// The fall detector (issue 19): each criterion fires in a run built to
// trigger it, ends the run at that sample with EndReason::kFell (a success,
// not a failure), and names itself; a run that does not fall ends with
// kTimeReached; bad criteria are clear errors.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "multibody/dynamics.h"
#include "sim/simulator.h"
#include "sim_systems.h"

using namespace dircon;
using namespace dircon::sim;
using multibody::Model;

namespace {

const double kG = 9.81;

using test::zeroController;

/// Only the given criterion active.
FallCriteria only(const std::string& body) {
  FallCriteria c;
  c.pelvis_body = body;
  c.min_pelvis_height = -INFINITY;
  c.max_torso_angle = 4.0;  // > π: never
  return c;
}

}  // namespace

// A box dropped from 1 m (ground at 0) with the pelvis threshold at 0.6 m:
// it fires at the first sample after the free-fall time sqrt(2 · 0.4 / g).
TEST(FallDetector, PelvisHeightBelowThresholdEndsTheRun) {
  const Model m = test::box();
  SimOptions o;
  o.fall = only("box");
  o.fall->min_pelvis_height = 0.6;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  x0(2) = 1.0;
  const SimResult r = Simulator(m, o).run(x0, 0.0, 2.0, zeroController(m));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.end_reason, EndReason::kFell);
  EXPECT_EQ(r.fall.reason, FallReason::kPelvisLow);
  const double t_cross = std::sqrt(2 * 0.4 / kG), t_last = r.t(r.t.size() - 1);
  EXPECT_GE(t_last, t_cross);
  EXPECT_LT(t_last, t_cross + 1.0 / o.control_rate + 1e-12);
  EXPECT_NE(r.endDescription().find("pelvis low"), std::string::npos) << r.endDescription();
}

// A box spinning about x at 2 rad/s in free fall far above the ground, the
// tilt threshold 0.5 rad: it fires at the first sample after t = 0.25 s.
TEST(FallDetector, TorsoAngleAboveThresholdEndsTheRun) {
  const Model m = test::box();
  SimOptions o;
  o.contact.terrain = multibody::Terrain::flat(-100.0);
  o.fall = only("box");
  o.fall->max_torso_angle = 0.5;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  x0(9) = 2.0;  // roll rate
  const SimResult r = Simulator(m, o).run(x0, 0.0, 2.0, zeroController(m));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.end_reason, EndReason::kFell);
  EXPECT_EQ(r.fall.reason, FallReason::kTorsoTilted);
  const double t_last = r.t(r.t.size() - 1);
  EXPECT_GE(t_last, 0.25);
  EXPECT_LT(t_last, 0.25 + 1.0 / o.control_rate + 1e-12);
}

// robots/box_with_leg standing on its foot with no torque tips over; its box
// corners are contacts on a non-foot body (and a monitor point on the box's
// top is never reached): the non-foot criterion fires when a corner lands.
TEST(FallDetector, NonFootContactEndsTheRun) {
  const Model m = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml");
  SimOptions o;
  o.fall = only("box");
  o.fall->foot_bodies = {"leg"};
  o.fall->monitor_points = {{"lid", "box", Eigen::Vector3d(0, 0, 0.2)}};
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(m.nx());
  x0.head(m.nq()) = m.q_home;
  x0(m.nq() + 2) = 0.3;  // a push in pitch
  const SimResult r = Simulator(m, o).run(x0, 0.0, 3.0, zeroController(m));
  ASSERT_TRUE(r.ok()) << toString(r.status) << ": " << r.message;
  EXPECT_EQ(r.end_reason, EndReason::kFell);
  EXPECT_EQ(r.fall.reason, FallReason::kNonFootContact);
  EXPECT_NE(r.fall.detail.find("corner_"), std::string::npos) << r.fall.detail;
  EXPECT_LT(r.t(r.t.size() - 1), 3.0);
}

// Without a fall the run ends at t_end with kTimeReached; a failed run ends with kFailure.
TEST(FallDetector, RunsThatDoNotFallEndAtTheirTime) {
  const Model m = test::box();
  SimOptions o;
  o.fall = only("box");
  o.fall->min_pelvis_height = 0.05;
  o.fall->max_torso_angle = 0.3;
  o.fall->foot_bodies = {"box"};  // its corners may touch
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(12);
  x0(2) = 0.1;  // resting flat on its four corners
  const SimResult r = Simulator(m, o).run(x0, 0.0, 0.2, zeroController(m));
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.end_reason, EndReason::kTimeReached);
  EXPECT_EQ(r.fall.reason, FallReason::kNone);
  EXPECT_DOUBLE_EQ(r.t(r.t.size() - 1), 0.2);
  const Controller bad = [](double, const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(3); };
  const SimResult f = Simulator(m, o).run(x0, 0.0, 0.2, bad);
  EXPECT_EQ(f.end_reason, EndReason::kFailure);
  EXPECT_NE(f.endDescription().find("controller error"), std::string::npos) << f.endDescription();
}

TEST(FallDetector, BadCriteriaAreClearErrors) {
  const Model m = test::box();
  const auto message = [&](const FallCriteria& c) {
    SimOptions o;
    o.fall = c;
    try {
      Simulator s(m, o);
    } catch (const ArgumentError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(only("torso")).find("fall.pelvis_body"), std::string::npos);
  FallCriteria feet = only("box");
  feet.foot_bodies = {"box", "shoe"};
  EXPECT_NE(message(feet).find("fall.foot_bodies[1]"), std::string::npos);
  FallCriteria mon = only("box");
  mon.monitor_points = {{"knee", "shin", Eigen::Vector3d::Zero()}};
  EXPECT_NE(message(mon).find("fall.monitor_points[0].body"), std::string::npos);
  FallCriteria nan = only("box");
  nan.min_pelvis_height = NAN;
  EXPECT_NE(message(nan).find("fall.min_pelvis_height"), std::string::npos);
}
