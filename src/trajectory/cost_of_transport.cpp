#include "trajectory/cost_of_transport.h"

#include <cmath>
#include <string>

#include "common/error.h"
#include "trajectory/mode_integral.h"

namespace dircon::trajectory {

double absoluteActuatorWork(const Trajectory& plan, const multibody::Model& model, int subintervals) {
  plan.checkModel("absoluteActuatorWork", model);
  if (subintervals < 2 || subintervals % 2 != 0)
    throw ArgumentError("absoluteActuatorWork: subintervals must be even and >= 2, got " + std::to_string(subintervals));
  const int nq = model.nq();
  const auto power = [&](const Mode& m, double t) {
    const Eigen::VectorXd v = m.state.value(t).tail(nq);
    return (m.input.value(t).array() * (model.B.transpose() * v).array()).abs().sum();
  };
  double work = 0.0;
  for (const Mode& m : plan.modes()) work += integrateOverMode(m, [&](double t) { return power(m, t); }, subintervals);
  return work;
}

double distanceTravelled(const Trajectory& plan, int forward_index) {
  if (forward_index < 0 || forward_index >= plan.nq())
    throw ArgumentError("distanceTravelled: forward_index " + std::to_string(forward_index) + " outside [0, nq = " +
                        std::to_string(plan.nq()) + ")");
  const Mode& first = plan.modes().front();
  const Mode& last = plan.modes().back();
  return last.state.value(last.endTime())(forward_index) - first.state.value(first.startTime())(forward_index);
}

double costOfTransport(const Trajectory& plan, const multibody::Model& model, int forward_index, double min_distance,
                       int subintervals) {
  const double d = distanceTravelled(plan, forward_index);
  if (!(std::abs(d) >= min_distance))
    throw ArgumentError("costOfTransport: the plan travels " + std::to_string(d) + " m, less than " +
                        std::to_string(min_distance) + " m: no cost of transport");
  const double weight = model.totalMass() * model.gravity_W.norm();
  return absoluteActuatorWork(plan, model, subintervals) / (weight * std::abs(d));
}

}  // namespace dircon::trajectory
