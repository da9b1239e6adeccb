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

}  // namespace

IdaResult integrateIda(const Model& model, const ConstraintSet& set, const FirstOrderHold& input,
                       const Eigen::VectorXd& x0, const Eigen::VectorXd& output_times, const IdaOptions& options) {
  checkArguments(model, input, x0, output_times, options);
  checkOnManifold(model, set, x0, options.manifold_tolerance);
  const int n = model.nq();
  const double t0 = input.startTime();
  const double t_end = output_times(output_times.size() - 1);
  multibody::Data<double> data(model);

  IdaResult result;
  IdaStepper stepper(model, options);
  auto fail = [&](IntegratorStatus status) {
    const StepperCounters c = stepper.counters();
    result.steps = c.steps;
    result.status = status;
    result.message = stepper.message();
    result.t.resize(0);
    result.x.resize(0, 0);
    result.lambda.resize(0, 0);
    return result;
  };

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
  if (status != IntegratorStatus::kSuccess) return fail(status);

  // --- Outputs.
  const Eigen::Index nt = output_times.size();
  result.t = output_times;
  result.x.resize(2 * n, nt);
  result.lambda.resize(multibody::constraintRows(model, set), nt);
  Eigen::Index next_out = 0;
  auto record = [&](const Eigen::VectorXd& xs) {
    const double to = output_times(next_out);
    result.x.col(next_out) = xs;
    const auto acc = multibody::constrainedForwardDynamics(model, data, set, xs.head(n), xs.tail(n), input.value(to));
    result.lambda.col(next_out) = acc.lambda;
    ++next_out;
  };
  auto track_drift = [&](const Eigen::VectorXd& xs) {
    double dphi, dJv;
    stepper.drift(xs.head(n), xs.tail(n), dphi, dJv);
    result.max_phi_drift = std::max(result.max_phi_drift, dphi);
    result.max_Jv_drift = std::max(result.max_Jv_drift, dJv);
  };
  {
    const Eigen::VectorXd xs = stepper.state();
    track_drift(xs);
    while (next_out < nt && output_times(next_out) <= t0) record(xs);
  }

  // --- Knot intervals: stop at every knot, restart with fresh history.
  const Eigen::VectorXd& knots = input.times();
  double t = t0;
  for (Eigen::Index k = 1; k < knots.size() && next_out < nt; ++k) {
    if (knots(k) <= t) continue;
    const double t_stop = std::min(knots(k), t_end);
    if (t > t0 && (status = stepper.restart()) != IntegratorStatus::kSuccess) return fail(status);
    for (;;) {
      // Stop exactly at the knot, and (without a restart) at output times.
      double t_target = t_stop;
      if (options.stop_at_outputs && next_out < nt && output_times(next_out) > t)
        t_target = std::min(t_target, output_times(next_out));
      const StepOutcome step = stepper.step(t_target);
      if (!step.ok()) return fail(step.status);
      t = step.t;
      const Eigen::VectorXd xs = stepper.state();
      track_drift(xs);
      while (next_out < nt && output_times(next_out) <= t) {
        if (output_times(next_out) == t) {
          record(xs);
        } else {
          Eigen::VectorXd xo;
          if ((status = stepper.interpolate(output_times(next_out), xo)) != IntegratorStatus::kSuccess)
            return fail(status);
          record(xo);
        }
      }
      if (t >= t_stop) break;
    }
  }
  const StepperCounters c = stepper.counters();
  result.steps = c.steps;
  result.residual_evals = c.residual_evals;
  result.jacobian_evals = c.jacobian_evals;
  result.error_test_failures = c.error_test_failures;
  result.nonlinear_failures = c.nonlinear_failures;
  result.restarts = c.restarts;
  if (next_out < nt) {
    result.status = IntegratorStatus::kOther;
    std::ostringstream os;
    os.precision(17);
    os << "integration ended before the last output time at t = " << t;
    result.message = os.str();
    result.t.resize(0);
    result.x.resize(0, 0);
    result.lambda.resize(0, 0);
    return result;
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
