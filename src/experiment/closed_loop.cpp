#include "experiment/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <memory>

#include "common/error.h"

namespace dircon::experiment {

const char* toString(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kQp: return "qp";
    case ControllerKind::kTvlqr: return "tvlqr";
    case ControllerKind::kOpenLoop: return "open_loop";
  }
  return "?";
}

ControllerKind controllerKindFromString(const std::string& name, const std::string& where) {
  for (ControllerKind k : {ControllerKind::kQp, ControllerKind::kTvlqr, ControllerKind::kOpenLoop})
    if (name == toString(k)) return k;
  throw ArgumentError(where + ": unknown controller '" + name + "' (expected qp, tvlqr or open_loop)");
}

control::TrackingSummary ClosedLoopRun::summary() const { return control::summarize(records); }

namespace {

/// The sampled law: takes the state into the step's plan frame, evaluates
/// the tracker there, records the step and returns the input in the world.
class GaitLaw {
 public:
  GaitLaw(const multibody::Model& model, const MirroredGait& gait, control::HybridTracker* tracker,
          ControllerKind kind, ClosedLoopRun& run)
      : model_(model), gait_(gait), tracker_(tracker), kind_(kind), run_(run) {}

  Eigen::VectorXd operator()(double t, const Eigen::VectorXd& x) {
    const int k = gait_.stepAt(t);
    if (kind_ == ControllerKind::kOpenLoop) return gait_.nominalInput(t);
    if (k != step_) {  // a new step: the plan again from its start, no warm start across
      tracker_->reset();
      step_ = k;
    }
    const auto start = std::chrono::steady_clock::now();
    control::ControlStep s = tracker_->step(gait_.planTime(t, k), gait_.toPlanFrame(x, k));
    run_.control_seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    run_.records.push_back(tracker_->records().back());
    run_.record_step.push_back(k);
    if (kind_ == ControllerKind::kQp) {
      if (!s.ok()) throw control::ControlFailure(s.message);
      return gait_.inputFromPlanFrame(s.u, k);
    }
    const Eigen::VectorXd& limit = model_.torque_limit;
    const Eigen::VectorXd u = s.u_lqr.cwiseMax(-limit).cwiseMin(limit);
    run_.saturated_steps += (u - s.u_lqr).cwiseAbs().maxCoeff() > 0.0;
    return gait_.inputFromPlanFrame(u, k);
  }

 private:
  const multibody::Model& model_;
  const MirroredGait& gait_;
  control::HybridTracker* tracker_;
  ControllerKind kind_;
  ClosedLoopRun& run_;
  int step_ = -1;
};

}  // namespace

ClosedLoopRun runClosedLoop(const multibody::Model& model, const MirroredGait& gait,
                            const lqr::HybridTvlqrSolution& lqr, const lqr::LqrWeights& weights,
                            const ClosedLoopSetup& setup, const Eigen::VectorXd& x_start) {
  const char* where = "runClosedLoop";
  if (setup.qp.control_rate != setup.sim.control_rate)
    throw ArgumentError(std::string(where) + ": the controller's control_rate " + std::to_string(setup.qp.control_rate) +
                        " Hz differs from the simulator's " + std::to_string(setup.sim.control_rate) + " Hz");
  if (setup.end_time && !(*setup.end_time > gait.startTime()))
    throw ArgumentError(std::string(where) + ": argument 'setup.end_time' is not after the gait's start");
  if (x_start.size() != model.nx() || !x_start.allFinite())
    throw ArgumentError(std::string(where) + ": argument 'x_start' is not a finite state of " +
                        std::to_string(model.nx()) + " entries");
  std::unique_ptr<control::HybridTracker> tracker;
  if (setup.controller != ControllerKind::kOpenLoop)
    tracker = std::make_unique<control::HybridTracker>(model, gait.plan(), lqr, weights, setup.qp);
  ClosedLoopRun run;
  GaitLaw law(model, gait, tracker.get(), setup.controller, run);
  const double t_end = setup.end_time ? std::min(*setup.end_time, gait.endTime()) : gait.endTime();
  run.sim = sim::Simulator(model, setup.sim).run(x_start, gait.startTime(), t_end, std::ref(law));
  return run;
}

}  // namespace dircon::experiment
