#pragma once
// The closed loop of a periodic gait (issue 19, paper §III-C, §IV-A): the
// simulator (src/sim) from a start state over every step of a MirroredGait,
// under one of three laws sampled at the control rate with zero-order hold:
//   qp         the QP controller of eq. (24) (control::HybridTracker on the
//              plan's hybrid TVLQR), the early/late impact rule; a QP not
//              solved ends the run (kControllerError), never a torque;
//   tvlqr      u₀ − K x̃ at the same mode and plan time the QP would use
//              (ControlStep::u_lqr), saturated at the torque limits;
//   open_loop  the gait's nominal input u₀(t).
// Every control step of qp and tvlqr is recorded (TrackingRecord) with the
// gait step it belongs to and its wall time (the QP build + solve).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/hybrid_tracker.h"
#include "experiment/mirrored_gait.h"
#include "lqr/hybrid_tvlqr.h"
#include "sim/simulator.h"

namespace dircon::experiment {

enum class ControllerKind { kQp, kTvlqr, kOpenLoop };
const char* toString(ControllerKind kind);  ///< "qp", "tvlqr", "open_loop"
/// The kind of its name; ArgumentError naming `where` for another name.
ControllerKind controllerKindFromString(const std::string& name, const std::string& where);

struct ClosedLoopSetup {
  ControllerKind controller = ControllerKind::kQp;
  control::QpControllerOptions qp;  ///< control_rate must equal sim.control_rate
  sim::SimOptions sim;
  /// Stop at this time instead of the gait's end (a short horizon: tests).
  std::optional<double> end_time;
};

struct ClosedLoopRun {
  sim::SimResult sim;
  std::vector<control::TrackingRecord> records;  ///< qp, tvlqr: one per control step (in the plan's frame)
  std::vector<int> record_step;                   ///< the gait step of each record
  std::vector<double> control_seconds;            ///< wall time of each recorded step
  int saturated_steps = 0;                        ///< tvlqr: steps with an input clipped at its limit
  control::TrackingSummary summary() const;
};

/// Runs the closed loop from x_start at gait.startTime() to gait.endTime().
/// Throws ArgumentError for a setup whose two control rates differ, a start
/// state of the wrong size or not finite, and what HybridTracker refuses (a
/// TVLQR of another plan). The run's own failures (a QP not solved, an
/// integrator failure, a fall) are in ClosedLoopRun::sim, never thrown.
ClosedLoopRun runClosedLoop(const multibody::Model& model, const MirroredGait& gait,
                            const lqr::HybridTvlqrSolution& lqr, const lqr::LqrWeights& weights,
                            const ClosedLoopSetup& setup, const Eigen::VectorXd& x_start);

}  // namespace dircon::experiment
