// The QP controller on a hybrid plan, in closed loop through an impact
// (issue 19): the box with a leg (tests/transcription/test_systems.h) drops 0.3 m
// onto its foot and balances upright on it (DIRCON, footDropModes, solved
// here); the hybrid TVLQR with the jump update at the touchdown
// (lqr::solveHybridConstrainedTvlqr, the paper's planar weights); the
// HybridTracker (src/control) at 1 kHz in the simulator (src/sim, its
// public API), from a perturbed start that lands early or late, against
// the plan's input held open loop. On a point foot with one hip motor the
// standing box is an inverted double pendulum: open loop it falls away
// from the plan, closed loop it is brought back.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <stdexcept>

#include "../transcription/hybrid_systems.h"
#include "../transcription/test_systems.h"
#include "common/error.h"
#include "control/hybrid_tracker.h"
#include "transcription/manifold_check.h"
#include "transcription/plan_trajectory.h"
#include "transcription/transcription.h"
#include "lqr/hybrid_tvlqr.h"
#include "sim/simulator.h"

namespace dircon::control {
namespace {

using Eigen::VectorXd;

constexpr double kMu = 0.8;  // the plan's foot friction (footDropModes)

/// The landing plan and its hybrid TVLQR, solved once.
struct Landing {
  multibody::Model model = dircon::testing::boxWithLeg();
  trajectory::Trajectory plan = solvePlan();
  lqr::LqrWeights weights = lqr::LqrWeights::paperPlanar(model.nq(), model.nu());
  lqr::HybridTvlqrSolution lqr;
  Landing() {
    lqr::HybridTvlqrOptions o;
    o.tvlqr.weights = weights;
    lqr = lqr::solveHybridConstrainedTvlqr(model, plan, o);
  }
  trajectory::Trajectory solvePlan() const {
    auto modes = dircon::testing::footDropModes(6);
    modes[1].num_knots = 17;  // stand 0.8 s after the impact
    transcription::Transcription tr(model, modes, {});
    VectorXd x0 = VectorXd::Zero(model.nx());
    x0.head(4) << 0.0, 0.8, 0.0, 0.0;
    tr.fixState(0, 0, x0);
    tr.addEffortCost(VectorXd::Ones(model.nu()));
    tr.addForceRegularization(1e-6);
    const nlp::SolveResult r = transcription::solveAndCheck(tr, nlp::IpoptOptions{});
    if (!nlp::isSuccess(r.status)) throw std::runtime_error("landing plan: " + r.message);
    return transcription::planTrajectory(tr, r.z);
  }
};

const Landing& landing() {
  static const Landing c;
  return c;
}

QpControllerOptions controllerOptions() {
  QpControllerOptions o;
  o.control_rate = 1000.0;
  o.mu = kMu;
  return o;
}

sim::SimResult simulate(const Landing& L, const VectorXd& x0, const sim::Controller& controller) {
  sim::SimOptions o;
  o.control_rate = 1000.0;
  o.contact.mu = kMu;
  return sim::Simulator(L.model, o).run(x0, L.plan.startTime(), L.plan.endTime(), controller);
}

/// ‖x(T) − x₀(T)‖∞ over pitch, hip and every velocity: the base x and z at
/// rest on the foot follow from where the foot landed, which no input moves.
double finalError(const Landing& L, const sim::SimResult& r) {
  const VectorXd e = r.x.col(r.x.cols() - 1) - L.plan.state(L.plan.endTime());
  return std::max(e.segment(2, 2).cwiseAbs().maxCoeff(), e.tail(4).cwiseAbs().maxCoeff());
}

double firstTouchdown(const sim::SimResult& r) {
  for (const sim::SimEvent& e : r.events)
    if (e.kind == sim::EventKind::kTouchdown) return e.t;
  return -1.0;
}

int touchdowns(const sim::SimResult& r) {
  int n = 0;
  for (const sim::SimEvent& e : r.events) n += e.kind == sim::EventKind::kTouchdown;
  return n;
}

struct Perturbation {
  const char* name;
  double dz;  // start height offset: < 0 lands early, > 0 late
  ImpactTiming timing;
};

void PrintTo(const Perturbation& p, std::ostream* os) { *os << p.name << " (dz " << p.dz << " m)"; }

class HybridTracking : public ::testing::TestWithParam<Perturbation> {};

TEST_P(HybridTracking, ClosedLoopThroughTheImpactEndsOnThePlanAndBeatsOpenLoop) {
  const Landing& L = landing();
  ASSERT_TRUE(L.lqr.ok()) << L.lqr.message;
  const Perturbation& p = GetParam();
  VectorXd x0 = L.plan.state(L.plan.startTime());
  x0(1) += p.dz;   // height
  x0(2) += 0.03;   // pitch, rad
  x0(3) -= 0.05;   // hip, rad
  x0(4) += 0.05;   // forward speed, m/s: the foot lands off its planned spot
  x0(6) += 0.1;    // pitch rate, rad/s

  QpControllerOptions o = controllerOptions();
  o.track_foothold_offset = true;
  HybridTracker tracker(L.model, L.plan, L.lqr, L.weights, o);
  const sim::SimResult closed = simulate(L, x0, std::ref(tracker));
  ASSERT_TRUE(closed.ok()) << sim::toString(closed.status) << ": " << closed.message;
  const sim::SimResult open =
      simulate(L, x0, [&](double t, const VectorXd&) { return L.plan.input(std::min(t, L.plan.endTime())); });
  ASSERT_TRUE(open.ok()) << sim::toString(open.status) << ": " << open.message;

  const TrackingSummary s = tracker.summary();
  const double e_closed = finalError(L, closed), e_open = finalError(L, open);
  const TrackingRecord& last = tracker.records().back();
  double peak_after_impact = 0.0;  // of the cost-to-go, from the touchdown on
  for (const TrackingRecord& r : tracker.records())
    if (r.t >= firstTouchdown(closed)) peak_after_impact = std::max(peak_after_impact, r.cost_to_go);
  std::cout << p.name << ": planned impact " << L.plan.mode(1).startTime() << " s, touchdown "
            << firstTouchdown(closed) << " s, foothold offset " << last.foothold_offset(0) << " m; " << s.steps
            << " steps, " << s.early << " early, " << s.late << " late, " << s.unplanned_contact
            << " with unplanned contact, " << s.failed << " failed; cost-to-go max " << s.max_cost_to_go
            << ", after the impact " << peak_after_impact << ", final " << last.cost_to_go << "; final error closed "
            << e_closed << ", open " << e_open << "; peak |u| " << closed.u.cwiseAbs().maxCoeff() << " N m\n";

  EXPECT_EQ(s.failed, 0) << s.first_failure;
  EXPECT_EQ(touchdowns(closed), 1);  // the foot lands once and stays
  const bool early = p.timing == ImpactTiming::kEarly;
  EXPECT_GT(early ? s.early : s.late, 0);  // the impact rule acted
  EXPECT_EQ(early ? s.late : s.early, 0);
  EXPECT_EQ(s.unplanned_contact, 0);
  // Measured (README): final error 0.13 / 0.12, cost-to-go down to 0.21 of
  // its peak after the impact, open loop 2.45 (it falls over).
  EXPECT_LT(e_closed, 0.2);
  EXPECT_LT(last.cost_to_go, 0.35 * peak_after_impact);
  EXPECT_GT(e_open, 10.0 * e_closed);
  EXPECT_LE(closed.u.cwiseAbs().maxCoeff(), L.model.torque_limit(0) * (1 + 1e-9));
}

TEST(HybridTracker, AFootholdOffsetIsNotAnErrorWithTrackFootholdOffset) {
  // Standing on the plan's state 2 cm further along x: the same pose on
  // another spot of the flat ground. Measured in the plan's coordinates it
  // is an error of 2 cm in base_x, whose projection onto the stance mode's
  // tangent plane reads as a tilt of the leg.
  const Landing& L = landing();
  ASSERT_TRUE(L.lqr.ok()) << L.lqr.message;
  const double t = 0.5 * (L.plan.mode(1).startTime() + L.plan.endTime());
  const VectorXd x_plan = L.plan.state(t);
  VectorXd x_moved = x_plan;
  x_moved(0) += 0.02;
  QpControllerOptions o = controllerOptions();
  HybridTracker plain(L.model, L.plan, L.lqr, L.weights, o);
  o.track_foothold_offset = true;
  HybridTracker shifted(L.model, L.plan, L.lqr, L.weights, o);
  const ControlStep on_plan = shifted.step(t, x_plan), moved = shifted.step(t, x_moved), off = plain.step(t, x_moved);
  ASSERT_TRUE(on_plan.ok() && moved.ok() && off.ok()) << on_plan.message << moved.message << off.message;
  std::cout << "2 cm foothold offset: cost-to-go " << off.cost_to_go << " without, " << moved.cost_to_go
            << " with track_foothold_offset; |u - u(plan)| " << (off.u - on_plan.u).cwiseAbs().maxCoeff() << " / "
            << (moved.u - on_plan.u).cwiseAbs().maxCoeff() << " N m\n";
  EXPECT_NEAR(moved.foothold_offset(0), 0.02, 1e-12);
  EXPECT_NEAR(moved.foothold_offset(1), 0.0, 1e-12);
  EXPECT_LT(moved.x_err.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(moved.cost_to_go, 1e-12);
  EXPECT_LT((moved.u - on_plan.u).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(off.cost_to_go, 0.01);  // without it the offset is tracked as an error
  EXPECT_GT((off.u - on_plan.u).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_EQ(off.foothold_offset.norm(), 0.0);
  ASSERT_EQ(shifted.records().size(), 2u);
  EXPECT_EQ(shifted.records()[1].cost_to_go, moved.cost_to_go);
}

TEST(HybridTracker, AContactThePlanDoesNotHoldIsRecordedAsUnplanned) {
  // At t = 0.1 s (flight, 147 ms before the planned touchdown, outside the
  // 5 ms early window) the box already stands on its foot.
  const Landing& L = landing();
  ASSERT_TRUE(L.lqr.ok()) << L.lqr.message;
  HybridTracker tracker(L.model, L.plan, L.lqr, L.weights, controllerOptions());
  const ControlStep s = tracker.step(0.1, L.plan.state(L.plan.endTime()));
  ASSERT_TRUE(s.ok()) << s.message;
  const TrackingRecord& r = tracker.records().at(0);
  EXPECT_EQ(r.plan_mode, 0);
  EXPECT_EQ(r.timing, ImpactTiming::kOnTime);
  ASSERT_EQ(r.unplanned_contacts.size(), 1u);
  EXPECT_EQ(L.model.contacts[r.unplanned_contacts[0]].name, "foot");
  const TrackingSummary sum = tracker.summary();
  EXPECT_EQ(sum.unplanned_contact, 1);
  EXPECT_EQ(sum.failed, 0);
  EXPECT_GT(r.cost_to_go, 0.0);
}

TEST(HybridTracker, BadInputIsRefusedByName) {
  const Landing& L = landing();
  ASSERT_TRUE(L.lqr.ok()) << L.lqr.message;
  auto expectError = [](const std::function<void()>& f, const std::string& what) {
    try {
      f();
      ADD_FAILURE() << "no error; expected one mentioning '" << what << "'";
    } catch (const ArgumentError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  const lqr::HybridTvlqrSolution failed;  // status kOther, no modes
  expectError([&] { HybridTracker(L.model, L.plan, failed, L.weights, controllerOptions()); }, "hybrid TVLQR failed");
  const trajectory::Trajectory flight_only(L.model.name, L.model.nq(), L.model.nu(), {L.plan.mode(0)});
  expectError([&] { HybridTracker(L.model, flight_only, L.lqr, L.weights, controllerOptions()); }, "one per plan mode");
  const multibody::Model four_bar = multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/four_bar/model.yaml");
  QpControllerOptions o = controllerOptions();
  o.track_foothold_offset = true;
  expectError([&] { HybridTracker(four_bar, L.plan, L.lqr, L.weights, o); }, "'track_foothold_offset'");
  HybridTracker tracker(L.model, L.plan, L.lqr, L.weights, controllerOptions());
  VectorXd x = L.plan.state(0.0);
  x(2) = std::nan("");
  EXPECT_THROW(tracker.step(0.0, x), ArgumentError);
  EXPECT_TRUE(tracker.records().empty());  // nothing recorded for refused input
}

INSTANTIATE_TEST_SUITE_P(Landing, HybridTracking,
                         ::testing::Values(Perturbation{"early", -0.004, ImpactTiming::kEarly},
                                           Perturbation{"late", 0.004, ImpactTiming::kLate}),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace dircon::control
