#include "control/hybrid_tracker.h"

#include <algorithm>

namespace dircon::control {

HybridTracker::HybridTracker(const multibody::Model& model, const trajectory::Trajectory& plan,
                             const lqr::HybridTvlqrSolution& lqr, const lqr::LqrWeights& weights,
                             const QpControllerOptions& options)
    : plan_(plan), controller_(model, plan, lqr, weights, options) {}

ControlStep HybridTracker::step(double t, const Eigen::VectorXd& x) {
  ControlStep s = controller_.step(t, x);
  TrackingRecord r;
  r.t = t;
  r.status = s.status;
  r.message = s.message;
  r.timing = s.timing;
  r.plan_mode = s.plan_mode;
  r.t_eval = s.t_eval;
  r.past_plan_end = t > plan_.endTime();
  for (size_t k = 0; k < s.contacts.size(); ++k)
    if (!s.planned[k]) r.unplanned_contacts.push_back(s.contacts[k]);
  r.cost_to_go = s.cost_to_go;
  r.foothold_offset = s.foothold_offset;
  r.error_inf = s.x_err.size() > 0 ? s.x_err.cwiseAbs().maxCoeff() : 0.0;
  records_.push_back(std::move(r));
  return s;
}

Eigen::VectorXd HybridTracker::operator()(double t, const Eigen::VectorXd& x) {
  ControlStep s = step(t, x);
  if (!s.ok()) throw ControlFailure(s.message);
  return std::move(s.u);
}

TrackingSummary summarize(const std::vector<TrackingRecord>& records) {
  TrackingSummary sum;
  for (const TrackingRecord& r : records) {
    ++sum.steps;
    if (!r.ok()) {
      if (sum.failed++ == 0) sum.first_failure = r.message;
    }
    sum.early += r.timing == ImpactTiming::kEarly;
    sum.late += r.timing == ImpactTiming::kLate;
    sum.unplanned_contact += !r.unplanned_contacts.empty();
    sum.past_plan_end += r.past_plan_end;
    sum.max_cost_to_go = std::max(sum.max_cost_to_go, r.cost_to_go);
  }
  return sum;
}

TrackingSummary HybridTracker::summary() const { return summarize(records_); }

void HybridTracker::reset() {
  records_.clear();
  controller_.reset();
}

}  // namespace dircon::control
