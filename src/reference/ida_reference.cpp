#include "reference/ida_reference.h"

#include <algorithm>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "multibody/dynamics.h"
#include "trajectory/trajectory.h"

namespace dircon::reference {

using multibody::ConstraintSet;
using multibody::Model;
using integration::IdaStepper;
using integration::IntegrationError;
using integration::IntegratorStatus;
using integration::StepOutcome;
using integration::StepperCounters;
using integration::StepperMode;

const IdaResult& IdaResult::orThrow() const {
  if (!ok()) throw IntegrationError(status, std::string("integrateIda: ") + toString(status) + ": " + message);
  return *this;
}

namespace {

void checkArguments(const Model& model, const FirstOrderHold& input, const Eigen::VectorXd& x0,
                    const Eigen::VectorXd& output_times, const IdaOptions& opt) {
  const char* where = "integrateIda";
  checkSize(where, "x0", x0.size(), model.nx());
  checkFinite(where, "x0", x0);
  if (input.nu() != model.nu()) {
    std::ostringstream os;
    os << where << ": argument 'input' has " << input.nu() << " channels, the model '" << model.name << "' has nu = "
       << model.nu();
    throw ArgumentError(os.str());
  }
  if (output_times.size() == 0) throw ArgumentError(std::string(where) + ": argument 'output_times' is empty");
  checkFinite(where, "output_times", output_times);
  for (Eigen::Index k = 0; k < output_times.size(); ++k) {
    std::ostringstream os;
    os.precision(17);
    if (output_times(k) < input.startTime() || output_times(k) > input.endTime()) {
      os << where << ": argument 'output_times' entry " << k << " = " << output_times(k)
         << " is outside the input's span [" << input.startTime() << ", " << input.endTime() << "]";
      throw ArgumentError(os.str());
    }
    if (k > 0 && output_times(k) < output_times(k - 1)) {
      os << where << ": argument 'output_times' must be non-decreasing, but entry " << k << " = " << output_times(k)
         << " < entry " << k - 1 << " = " << output_times(k - 1);
      throw ArgumentError(os.str());
    }
  }
  checkStepperOptions(where, opt);
  if (!(opt.manifold_tolerance > 0.0))
    throw ArgumentError(std::string(where) + ": argument 'options': manifold_tolerance must be positive");
}

/// The manifold check of x0: loops closed at q0 and J(q0) v0 = 0 (contacts
/// are held wherever they are).
void checkOnManifold(const Model& model, const ConstraintSet& set, const Eigen::VectorXd& x0, double tolerance) {
  if (multibody::constraintRows(model, set) == 0) return;
  const int n = model.nq();
  multibody::Data<double> data(model);
  multibody::forwardKinematics(model, data, x0.head(n));
  Eigen::VectorXd phi;
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model, data, set, &phi, &J, nullptr);
  const int loop_rows = multibody::contactRowOffset(model, set, 0);
  const double loop_error = loop_rows > 0 ? phi.head(loop_rows).lpNorm<Eigen::Infinity>() : 0.0;
  const double Jv_error = (J * x0.tail(n)).lpNorm<Eigen::Infinity>();
  if (loop_error > tolerance || Jv_error > tolerance) {
    std::ostringstream os;
    os << "integrateIda: argument 'x0' is off the constraint manifold of model '" << model.name
       << "': |phi_loops(q0)| = " << loop_error << ", |J(q0) v0| = " << Jv_error << " (tolerance " << tolerance
       << ")";
    throw ArgumentError(os.str());
  }
}

/// Records integrateIda's outputs as the stepper passes their times: the
/// state and its least-norm constraint force, and the drift at every step.
class OutputRecorder {
 public:
  OutputRecorder(const Model& model, const ConstraintSet& set, const FirstOrderHold& input,
                 const Eigen::VectorXd& times, IdaStepper& stepper, IdaResult& result)
      : model_(model), set_(set), input_(input), times_(times), stepper_(stepper), result_(result), data_(model) {
    result_.t = times;
    result_.x.resize(2 * model.nq(), times.size());
    result_.lambda.resize(multibody::constraintRows(model, set), times.size());
  }
  bool done() const { return next_ >= times_.size(); }
  /// The first output time not yet recorded (while !done()).
  double nextTime() const { return times_(next_); }
  /// The stepper has reached t with state xs: its drift, and every output
  /// time up to t (at t itself or interpolated).
  IntegratorStatus reached(double t, const Eigen::VectorXd& xs) {
    double dphi, dJv;
    stepper_.drift(xs.head(model_.nq()), xs.tail(model_.nq()), dphi, dJv);
    result_.max_phi_drift = std::max(result_.max_phi_drift, dphi);
    result_.max_Jv_drift = std::max(result_.max_Jv_drift, dJv);
    while (!done() && nextTime() <= t) {
      if (nextTime() == t) {
        record(xs);
        continue;
      }
      Eigen::VectorXd xo;
      if (const IntegratorStatus s = stepper_.interpolate(nextTime(), xo); s != IntegratorStatus::kSuccess) return s;
      record(xo);
    }
    return IntegratorStatus::kSuccess;
  }

 private:
  void record(const Eigen::VectorXd& xs) {
    const int n = model_.nq();
    result_.x.col(next_) = xs;
    const auto acc =
        multibody::constrainedForwardDynamics(model_, data_, set_, xs.head(n), xs.tail(n), input_.value(nextTime()));
    result_.lambda.col(next_) = acc.lambda;
    ++next_;
  }

  const Model& model_;
  const ConstraintSet& set_;
  const FirstOrderHold& input_;
  const Eigen::VectorXd& times_;
  IdaStepper& stepper_;
  IdaResult& result_;
  multibody::Data<double> data_;
  Eigen::Index next_ = 0;
};

/// Steps from t to t_stop, stopping exactly there (and, with
/// stop_at_outputs, at the output times on the way); t follows.
IntegratorStatus integrateTo(IdaStepper& stepper, OutputRecorder& out, const IdaOptions& options, double& t,
                             double t_stop) {
  for (;;) {
    double t_target = t_stop;
    if (options.stop_at_outputs && !out.done() && out.nextTime() > t) t_target = std::min(t_target, out.nextTime());
    const StepOutcome step = stepper.step(t_target);
    if (!step.ok()) return step.status;
    t = step.t;
    if (const IntegratorStatus s = out.reached(t, stepper.state()); s != IntegratorStatus::kSuccess) return s;
    if (t >= t_stop) return IntegratorStatus::kSuccess;
  }
}

/// A failed run: its status, the stepper's message and step count, no samples.
IdaResult failed(IdaResult& result, IdaStepper& stepper, IntegratorStatus status, std::string message) {
  result.steps = stepper.counters().steps;
  result.status = status;
  result.message = std::move(message);
  result.t.resize(0);
  result.x.resize(0, 0);
  result.lambda.resize(0, 0);
  return result;
}

}  // namespace

IdaResult integrateIda(const Model& model, const ConstraintSet& set, const FirstOrderHold& input,
                       const Eigen::VectorXd& x0, const Eigen::VectorXd& output_times, const IdaOptions& options) {
  checkArguments(model, input, x0, output_times, options);
  checkOnManifold(model, set, x0, options.manifold_tolerance);
  const double t0 = input.startTime();
  const double t_end = output_times(output_times.size() - 1);

  IdaResult result;
  IdaStepper stepper(model, options);
  StepperMode mode;
  mode.set = set;
  const IdaStepper::Input u_of_t = [&input](double t) { return input.value(t); };
  IntegratorStatus status;
  try {
    status = stepper.start(t0, x0, mode, u_of_t);
  } catch (const std::exception& e) {
    throw ArgumentError(std::string("integrateIda: argument 'x0': consistent initial values failed: ") + e.what());
  }
  result.rank = stepper.rank();
  result.independent_rows = stepper.independentRows();
  if (status != IntegratorStatus::kSuccess) return failed(result, stepper, status, stepper.message());

  OutputRecorder out(model, set, input, output_times, stepper, result);
  if ((status = out.reached(t0, stepper.state())) != IntegratorStatus::kSuccess)
    return failed(result, stepper, status, stepper.message());
  // Knot intervals: stop at every knot, restart with fresh history.
  const Eigen::VectorXd& knots = input.times();
  double t = t0;
  for (Eigen::Index k = 1; k < knots.size() && !out.done(); ++k) {
    if (knots(k) <= t) continue;
    if (t > t0 && (status = stepper.restart()) != IntegratorStatus::kSuccess)
      return failed(result, stepper, status, stepper.message());
    if ((status = integrateTo(stepper, out, options, t, std::min(knots(k), t_end))) != IntegratorStatus::kSuccess)
      return failed(result, stepper, status, stepper.message());
  }
  const StepperCounters c = stepper.counters();
  result.steps = c.steps;
  result.residual_evals = c.residual_evals;
  result.jacobian_evals = c.jacobian_evals;
  result.error_test_failures = c.error_test_failures;
  result.nonlinear_failures = c.nonlinear_failures;
  result.restarts = c.restarts;
  if (!out.done()) {
    std::ostringstream os;
    os.precision(17);
    os << "integration ended before the last output time at t = " << t;
    return failed(result, stepper, IntegratorStatus::kOther, os.str());
  }
  result.status = IntegratorStatus::kSuccess;
  return result;
}

IdaResult replayMode(const Model& model, const trajectory::Trajectory& plan, int mode,
                     const Eigen::VectorXd& output_times, const IdaOptions& options) {
  plan.checkModel("replayMode", model);
  const trajectory::Mode& M = plan.mode(mode);
  const ConstraintSet set = multibody::makeConstraintSet(model, M.contacts);
  return integrateIda(model, set, M.input, M.state.value(M.startTime()), output_times, options);
}

}  // namespace dircon::reference
