// The closed loop of the planar walk (issue 19): the stored one-step plan
// mirrored step to step (experiment/mirrored_gait.h), its hybrid TVLQR with
// the paper's planar weights, the QP controller / TVLQR law / open loop in
// the simulator (experiment/closed_loop.h) and the metrics of the tracking
// experiment (experiment/tracking_metrics.h).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <iostream>
#include <map>

#include "common/error.h"
#include "experiment/config.h"
#include "experiment/tracking_config.h"
#include "experiment/closed_loop.h"
#include "experiment/tangent_perturbation.h"
#include "experiment/tracking_metrics.h"
#include "multibody/constraints.h"
#include "multibody/kinematics.h"
#include "multibody/dynamics.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {
namespace {

using Eigen::VectorXd;



const std::string kModelFile = std::string(DIRCON_ROBOTS_DIR) + "/planar_biped/model.yaml";
const std::string kPlanFile = std::string(DIRCON_SOURCE_DIR) + "/results/planar_biped_walk/dircon.best.trajectory.json";

struct Walk {
  multibody::Model model = multibody::loadModel(kModelFile);
  trajectory::Trajectory plan = trajectory::loadTrajectory(kPlanFile, kModelFile);
  lqr::LqrWeights weights = lqr::LqrWeights::paperPlanar(model.nq(), model.nu());
  lqr::HybridTvlqrSolution lqr;
  Walk() {
    lqr::HybridTvlqrOptions o;
    o.tvlqr.weights = weights;
    lqr = lqr::solveHybridConstrainedTvlqr(model, plan, o);
  }
};

void expectArgumentError(const std::function<void()>& f, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << "no error; expected one mentioning '" << what << "'";
  } catch (const ArgumentError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

const Walk& walk() {
  static const Walk w;
  return w;
}

ClosedLoopSetup setup(ControllerKind kind) {
  ClosedLoopSetup s;
  s.controller = kind;
  s.qp.control_rate = s.sim.control_rate = 1000.0;
  s.qp.mu = 1.0;
  s.sim.contact.mu = 1.5;
  s.sim.ida.rtol = s.sim.ida.atol = 1e-8;
  s.sim.ida.max_steps = 300000;
  s.qp.track_foothold_offset = true;
  return s;
}

std::vector<int> trackedCoordinates(const multibody::Model& m) {
  std::vector<int> c;
  for (const char* name : {"base_pitch", "back", "left_hip", "left_knee", "left_ankle", "right_hip", "right_knee", "right_ankle"})
    c.push_back(m.jointIndex(name));
  return c;
}

/// max |a - b| over the entries.
double maxDiff(const VectorXd& a, const VectorXd& b) { return (a - b).cwiseAbs().maxCoeff(); }

TEST(MirroredGait, StepsJoinAndTheControllerFrameIsThePlans) {
  const Walk& W = walk();
  const MirroredGait gait(W.model, W.plan, 4, "base_x");
  const double T = gait.stepDuration();
  EXPECT_LT(gait.periodicityError(), 1e-6);
  EXPECT_GT(gait.stepLength(), 0.1);
  for (int k = 1; k < 4; ++k) {
    const double t = gait.startTime() + k * T;
    EXPECT_EQ(gait.stepAt(t), k);
    EXPECT_EQ(gait.stepAt(t - 1e-6), k - 1);
    // The nominal is continuous across the step boundary (the mirrored plan
    // joins its predecessor: positions and velocities).
    EXPECT_LT(maxDiff(gait.nominalState(t - 1e-9), gait.nominalState(t)), 1e-5) << "step " << k;
    // Taken into the plan's frame, the nominal of step k is the plan.
    const double tm = t + 0.3 * T;
    EXPECT_LT(maxDiff(gait.toPlanFrame(gait.nominalState(tm), k), W.plan.state(tm - k * T)), 1e-12);
  }
  // Odd steps swap the legs: the left hip's nominal input in step 1 is the
  // plan's right hip input.
  const int lh = 1, rh = 3;  // planar_biped's actuated: back, left_hip, left_knee, right_hip, right_knee
  ASSERT_EQ(W.model.actuated[lh], "left_hip");
  ASSERT_EQ(W.model.actuated[rh], "right_hip");
  const double tp = 0.4 * T;
  EXPECT_NEAR(gait.nominalInput(gait.startTime() + T + tp)(lh), W.plan.input(tp)(rh), 1e-9);
  EXPECT_NEAR(gait.nominalInput(gait.startTime() + T + tp)(0), W.plan.input(tp)(0), 1e-9);
  EXPECT_NEAR(gait.nominalInput(gait.startTime() + 2 * T + tp)(lh), W.plan.input(tp)(lh), 1e-9);
  EXPECT_GT(std::abs(W.plan.input(tp)(lh) - W.plan.input(tp)(rh)), 1.0);  // the swap is visible
  const int lk = W.model.jointIndex("left_knee"), rk = W.model.jointIndex("right_knee");
  EXPECT_NEAR(gait.nominalState(gait.startTime() + T + tp)(lk), W.plan.state(tp)(rk), 1e-9);
  EXPECT_NEAR(gait.nominalState(gait.startTime() + 3 * T + tp)(0), W.plan.state(tp)(0) + 3 * gait.stepLength(), 1e-12);
}

TEST(MirroredGait, RefusesBadStepsAPlanThatIsNotPeriodicAndAModelWithoutMirror) {
  const Walk& W = walk();
  expectArgumentError([&] { MirroredGait(W.model, W.plan, 0, "base_x"); }, "'steps'");
  const trajectory::Trajectory first_two(W.model.name, W.model.nq(), W.model.nu(), {W.plan.mode(0), W.plan.mode(1)});
  expectArgumentError([&] { MirroredGait(W.model, first_two, 2, "base_x"); }, "not periodic");
  multibody::Model no_mirror = W.model;
  no_mirror.mirror.reset();
  expectArgumentError([&] { MirroredGait(no_mirror, W.plan, 2, "base_x"); }, "no mirror map");
  const multibody::Model box = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml");
  EXPECT_THROW(MirroredGait(box, W.plan, 2, "base_x"), ArgumentError);  // a plan of another robot
}

/// The first 15 ms of the walk (double support) from the plan's start.
ClosedLoopRun shortRun(ControllerKind kind) {
  const Walk& W = walk();
  const MirroredGait gait(W.model, W.plan, 1, "base_x");
  ClosedLoopSetup s = setup(kind);
  s.end_time = W.plan.startTime() + 0.015;
  return runClosedLoop(W.model, gait, W.lqr, W.weights, s, W.plan.state(W.plan.startTime()));
}

TEST(ClosedLoopWalk, TheQpFollowsThePlanInDoubleSupport) {
  ASSERT_TRUE(walk().lqr.ok()) << walk().lqr.message;
  const ClosedLoopRun qp = shortRun(ControllerKind::kQp);
  ASSERT_TRUE(qp.sim.ok()) << qp.sim.endDescription();
  EXPECT_EQ(qp.sim.end_reason, sim::EndReason::kTimeReached);
  const control::TrackingSummary s = qp.summary();
  EXPECT_EQ(s.failed, 0) << s.first_failure;
  EXPECT_EQ(s.steps, 16);  // samples at 0, 1, ..., 15 ms
  EXPECT_EQ(s.unplanned_contact, 0);
  const Walk& W = walk();
  const MirroredGait gait(W.model, W.plan, 1, "base_x");
  const TrackingMetrics m = trackingMetrics(W.model, gait, qp.sim, trackedCoordinates(W.model));
  ASSERT_EQ(m.steps.size(), 1u);
  std::cout << "QP, 15 ms: q max " << m.steps[0].q_max << ", v max " << m.steps[0].v_max << "\n";
  // Measured: q 1.5e-5 rad, v 9.3e-3 rad/s (the plan is dynamically consistent at its knots only).
  EXPECT_LT(m.steps[0].q_max, 1e-4);
  EXPECT_LT(m.steps[0].v_max, 0.03);
  // The input stays near the plan's (the QP corrects small errors).
  for (Eigen::Index k = 0; k < qp.sim.t.size(); ++k)
    EXPECT_LT(maxDiff(qp.sim.u.col(k), gait.nominalInput(qp.sim.t(k))), 20.0) << "t " << qp.sim.t(k);
}

TEST(ClosedLoopWalk, TheTvlqrLawIsSaturatedAtTheTorqueLimits) {
  // The walk's double support needs up to ~50 N m at the back and hips;
  // with limits of 20 N m the TVLQR input is clipped.
  const Walk& W = walk();
  multibody::Model weak = W.model;
  weak.torque_limit.setConstant(20.0);
  const MirroredGait gait(weak, W.plan, 1, "base_x");
  ClosedLoopSetup s = setup(ControllerKind::kTvlqr);
  s.end_time = W.plan.startTime() + 0.015;
  const ClosedLoopRun lqr = runClosedLoop(weak, gait, W.lqr, W.weights, s, W.plan.state(W.plan.startTime()));
  EXPECT_EQ(lqr.records.size(), 16u);
  EXPECT_GT(lqr.saturated_steps, 0);
  for (Eigen::Index k = 0; k + 1 < lqr.sim.u.cols(); ++k)
    EXPECT_LE(lqr.sim.u.col(k).cwiseAbs().maxCoeff(), 20.0 + 1e-12) << "sample " << k;
  const ClosedLoopRun open = shortRun(ControllerKind::kOpenLoop);
  ASSERT_TRUE(open.sim.ok()) << open.sim.endDescription();
  EXPECT_TRUE(open.records.empty());  // open loop has no controller steps
}

TEST(ClosedLoopWalk, ARunBeyondItsBudgetIsAReportedFailureNotAResult) {
  // The walk's closed loop chatters at the rear foot's release (README:
  // 25 397 phases in the first 0.1 s); a budget of 3000 IDA steps ends it.
  const Walk& W = walk();
  const MirroredGait gait(W.model, W.plan, 1, "base_x");
  ClosedLoopSetup s = setup(ControllerKind::kQp);
  s.sim.ida.max_steps = 3000;
  const ClosedLoopRun run = runClosedLoop(W.model, gait, W.lqr, W.weights, s, W.plan.state(W.plan.startTime()));
  EXPECT_FALSE(run.sim.ok());
  EXPECT_EQ(run.sim.end_reason, sim::EndReason::kFailure);
  EXPECT_EQ(run.sim.status, sim::SimStatus::kIntegratorFailure) << run.sim.endDescription();
  EXPECT_LT(run.sim.t(run.sim.t.size() - 1), gait.endTime());
  std::cout << "budget 3000 IDA steps: " << run.sim.endDescription() << "\n";
}

TEST(TangentPerturbation, StaysOnTheManifoldAtTheSizeAskedAndRefusesSizeZero) {
  const Walk& W = walk();
  const VectorXd x0 = W.plan.state(W.plan.startTime());
  const std::vector<std::string>& contacts = W.plan.mode(0).contacts;
  std::mt19937_64 rng(7);
  const multibody::ConstraintSet set = multibody::makeConstraintSet(W.model, contacts);
  multibody::Data<double> data(W.model);
  VectorXd phi0, phi, Jv;
  Eigen::MatrixXd J;
  multibody::forwardKinematics(W.model, data, x0.head(W.model.nq()), x0.tail(W.model.nq()));
  multibody::constraintKinematics<double>(W.model, data, set, &phi0, &J, static_cast<VectorXd*>(nullptr));
  for (double size : {1e-3, 1e-2, 5e-2}) {
    const VectorXd x = perturbOnManifold(W.model, contacts, x0, size, rng);
    multibody::forwardKinematics(W.model, data, x.head(W.model.nq()), x.tail(W.model.nq()));
    multibody::constraintKinematics<double>(W.model, data, set, &phi, &J, static_cast<VectorXd*>(nullptr));
    EXPECT_LT(maxDiff(phi, phi0), 1e-12) << size;                               // the feet stay where they were
    EXPECT_LT((J * x.tail(W.model.nq())).cwiseAbs().maxCoeff(), 1e-10) << size;  // and do not move
    EXPECT_NEAR((x - x0).norm(), size, 0.05 * size) << size;
  }
  expectArgumentError([&] { perturbOnManifold(W.model, contacts, x0, 0.0, rng); }, "'size'");
  expectArgumentError([&] { perturbOnManifold(W.model, contacts, x0, -0.1, rng); }, "'size'");
}

TEST(ClosedLoopWalk, RefusesATvlqrOfAnotherPlanANanStartAndMismatchedRates) {
  const Walk& W = walk();
  const MirroredGait gait(W.model, W.plan, 1, "base_x");
  const VectorXd x0 = W.plan.state(W.plan.startTime());
  // The hybrid TVLQR of the first two modes only: not this plan's.
  const trajectory::Trajectory first_two(W.model.name, W.model.nq(), W.model.nu(), {W.plan.mode(0), W.plan.mode(1)});
  lqr::HybridTvlqrOptions o;
  o.tvlqr.weights = W.weights;
  const lqr::HybridTvlqrSolution other = lqr::solveHybridConstrainedTvlqr(W.model, first_two, o);
  ASSERT_TRUE(other.ok()) << other.message;
  expectArgumentError([&] { runClosedLoop(W.model, gait, other, W.weights, setup(ControllerKind::kQp), x0); },
                      "one per plan mode");
  VectorXd bad = x0;
  bad(3) = std::nan("");
  expectArgumentError([&] { runClosedLoop(W.model, gait, W.lqr, W.weights, setup(ControllerKind::kQp), bad); },
                      "'x_start'");
  ClosedLoopSetup s = setup(ControllerKind::kQp);
  s.sim.control_rate = 500.0;
  expectArgumentError([&] { runClosedLoop(W.model, gait, W.lqr, W.weights, s, x0); }, "control_rate");
  expectArgumentError([&] { controllerKindFromString("pid", "controllers[1]"); }, "controllers[1]");
}

// The config: every bad input refused naming its key before anything runs.
const std::string kConfig = R"(experiment: tracking
params:
  robot: planar_biped
  plan: ../results/planar_biped_walk/dircon.best.trajectory.json
  forward_coordinate: base_x
  steps: 4
  controllers: [qp, tvlqr, open_loop]
  control_rate: 1000.0
  lqr: {position_weight: 100.0, velocity_weight: 1.0, input_weight: 0.01}
  friction: 1.0
  simulator: {friction: 1.5, rtol: 1.0e-8, max_steps: 300000}
  track_foothold_offset: true
  tracked_coordinates: [base_pitch, back, left_hip]
  impact_window: 0.05
  periodicity_tolerance: 1.0e-6
  fall: {pelvis_body: pelvis, min_pelvis_height: 0.6, max_torso_angle: 0.8, foot_bodies: [left_foot, right_foot]}
tiers: {quick: {}, full: {}}
)";

TrackingProblem parse(const std::string& quick_tier) {
  std::string text = kConfig;
  text.replace(text.find("quick: {}"), 9, "quick: {" + quick_tier + "}");
  const ExperimentFile f =
      ExperimentFile::parse(text, std::string(DIRCON_SOURCE_DIR) + "/experiments/track_test.yaml",
                            RobotSearchPath(DIRCON_ROBOTS_DIR));
  const Config cfg = f.tier("quick");
  cfg.validate(trackingSchema(), "tracking");
  return parseTrackingProblem(cfg);
}

void expectInputError(const std::string& tier, const std::string& what) {
  try {
    parse(tier);
    ADD_FAILURE() << "no error for {" << tier << "}; expected one mentioning '" << what << "'";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }
}

TEST(TrackingConfig, TheStoredConfigParses) {
  const TrackingProblem p = parse("");
  EXPECT_EQ(p.steps, 4);
  EXPECT_EQ(p.controllers.size(), 3u);
  EXPECT_EQ(p.tracked.size(), 3u);
  EXPECT_EQ(p.plan->numModes(), 3);
  EXPECT_EQ(p.setup.qp.control_rate, 1000.0);
}

TEST(TrackingConfig, BadInputIsRefusedByKey) {
  expectInputError("robot: box_with_leg", "params.plan: robot 'box_with_leg'");  // a plan for another robot
  expectInputError("plan: ../results/box_drop/dircon.best.trajectory.json", "plan");
  expectInputError("control_rate: 60.0", "control_rate");                     // 2 samples per 0.02 s interval need 100 Hz
  expectInputError("control_rate: .nan", "control_rate");
  expectInputError("steps: 0", "steps");
  expectInputError("simulator: {max_steps: 0}", "simulator.max_steps");
  expectInputError("simulator: {friction: -1.0}", "simulator.friction");
  expectInputError("controllers: [qp, pid]", "controllers");
  expectInputError("tracked_coordinates: [base_pitch, elbow]", "tracked_coordinates[1]");
  expectInputError("forward_coordinate: base_y", "forward_coordinate");
  expectInputError("fall: {pelvis_body: head}", "fall");
  expectInputError("basin: {sizes: [0.01, 0.0], trials: 5, success_fraction: 0.9, controller: qp}", "basin.sizes");
  expectInputError("basin: {sizes: [0.01, -0.1], trials: 5, success_fraction: 0.9, controller: qp}", "basin.sizes");
  expectInputError("basin: {sizes: [0.02, 0.01], trials: 5, success_fraction: 0.9, controller: qp}", "increase");
  expectInputError("basin: {sizes: [0.01], trials: 0, success_fraction: 0.9, controller: qp}", "basin.trials");
}

}  // namespace
}  // namespace dircon::experiment
