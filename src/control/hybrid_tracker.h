#pragma once
// The QP controller run over a whole hybrid plan (paper §III-C, issue 19):
// one QpController built from the plan and its hybrid TVLQR
// (lqr::solveHybridConstrainedTvlqr), so every mode's S, x₀, u₀ come from
// one consistent solution with the jump update at each transition, and the
// early/late impact rule of qp_controller.h picks between them; plus a
// record of every control step for the caller (an experiment, a test):
// which mode and plan time were tracked, whether the impact came early or
// late, which points touched that the tracked mode does not hold, the
// cost-to-go x̃ᵀSx̃, and a QP that was not solved (its ControlStatus and
// message, never a torque). No dependency on the simulator: operator()
// has the shape of sim::Controller and throws ControlFailure on a failed
// QP, which the simulator reports as kControllerError.
#include <stdexcept>
#include <string>
#include <vector>

#include "control/qp_controller.h"

namespace dircon::control {

/// Thrown by HybridTracker::operator() when the step's QP was not solved.
class ControlFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One control step on a hybrid plan, as recorded.
struct TrackingRecord {
  double t = 0.0;
  ControlStatus status = ControlStatus::kQpNumericalError;  ///< kOk: the QP gave a torque
  std::string message;     ///< empty if ok(); else the step's message (QP status, solver message, t)
  ImpactTiming timing = ImpactTiming::kOnTime;
  int plan_mode = 0;       ///< the mode tracked
  double t_eval = 0.0;     ///< the plan time tracked
  bool past_plan_end = false;           ///< t after the plan's end (its final point is held)
  std::vector<int> unplanned_contacts;  ///< model contacts in touch that plan_mode does not hold
  double cost_to_go = 0.0;              ///< x̃ᵀSx̃ (also of a failed step: it is formed before the QP)
  double error_inf = 0.0;               ///< ‖x̃‖∞
  Eigen::Vector2d foothold_offset = Eigen::Vector2d::Zero();  ///< ControlStep::foothold_offset
  bool ok() const { return status == ControlStatus::kOk; }
};

/// Counts over the recorded steps.
struct TrackingSummary {
  int steps = 0, failed = 0, early = 0, late = 0, unplanned_contact = 0, past_plan_end = 0;
  double max_cost_to_go = 0.0;
  std::string first_failure;  ///< the message of the first failed step; empty if none
};

/// Counts over `records` (HybridTracker::summary, and callers that keep records of several trackers).
TrackingSummary summarize(const std::vector<TrackingRecord>& records);

class HybridTracker {
 public:
  /// Throws as QpController's hybrid constructor (a failed TVLQR, a plan of
  /// another robot, a TVLQR of another plan, bad weights or options). Keeps
  /// references to model, plan and lqr.
  HybridTracker(const multibody::Model& model, const trajectory::Trajectory& plan,
                const lqr::HybridTvlqrSolution& lqr, const lqr::LqrWeights& weights,
                const QpControllerOptions& options = {});

  /// One control step (QpController::step), recorded. Throws as it does
  /// for bad t or x (nothing recorded then).
  ControlStep step(double t, const Eigen::VectorXd& x);
  /// step(t, x).u; throws ControlFailure with the step's message if its QP
  /// was not solved (the step is recorded first).
  Eigen::VectorXd operator()(double t, const Eigen::VectorXd& x);

  const std::vector<TrackingRecord>& records() const { return records_; }
  TrackingSummary summary() const;
  /// Forgets the records and the warm start (before another run).
  void reset();

 private:
  const trajectory::Trajectory& plan_;
  QpController controller_;
  std::vector<TrackingRecord> records_;
};

}  // namespace dircon::control
