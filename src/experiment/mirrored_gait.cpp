#include "experiment/mirrored_gait.h"

#include <cmath>
#include <sstream>

#include "common/error.h"

namespace dircon::experiment {

namespace {

/// The actuator that drives coordinate `coordinate`, or -1.
int actuatorOf(const multibody::Model& model, int coordinate) {
  for (int i = 0; i < model.nu(); ++i)
    if (model.jointIndex(model.actuated[i]) == coordinate) return i;
  return -1;
}

}  // namespace

MirroredGait::MirroredGait(const multibody::Model& model, const trajectory::Trajectory& plan, int steps,
                           const std::string& forward_coordinate, double periodicity_tolerance)
    : model_(model), plan_(plan), steps_(steps) {
  const char* where = "MirroredGait";
  if (steps < 1) throw ArgumentError(std::string(where) + ": argument 'steps' = " + std::to_string(steps) + " < 1");
  plan.checkModel(where, model);
  if (!model.mirror)
    throw ArgumentError(std::string(where) + ": model '" + model.name + "' declares no mirror map (model file 'mirror:')");
  mirror_ = *model.mirror;
  fwd_ = model.jointIndex(forward_coordinate);
  input_perm_.resize(model.nu());
  input_sign_.resize(model.nu());
  for (int i = 0; i < model.nu(); ++i) {
    const int c = model.jointIndex(model.actuated[i]);
    const int j = actuatorOf(model, mirror_.permutation[c]);
    if (j < 0)
      throw ArgumentError(std::string(where) + ": actuator '" + model.actuated[i] + "' mirrors to coordinate '" +
                          model.coordinateNames()[mirror_.permutation[c]] + "', which no actuator drives");
    input_perm_[i] = j;
    input_sign_(i) = mirror_.sign(c);
  }
  t0_ = plan.startTime();
  T_ = plan.endTime() - t0_;
  const Eigen::VectorXd x_start = plan.mode(0).state.value(t0_);
  const Eigen::VectorXd x_end = plan.modes().back().state.value(plan.endTime());
  d_ = x_end(fwd_) - x_start(fwd_);
  Eigen::VectorXd gap = x_start - mirror_.apply(x_end);
  gap(fwd_) = 0.0;
  periodicity_error_ = gap.cwiseAbs().maxCoeff();
  if (!(periodicity_error_ <= periodicity_tolerance)) {
    std::ostringstream os;
    os << where << ": the plan is not periodic under the mirror map: |x(start) - M x(end)| = " << periodicity_error_
       << " > " << periodicity_tolerance << " (a plan of one step of a periodic gait is needed)";
    throw ArgumentError(os.str());
  }
}

int MirroredGait::stepAt(double t) const {
  const double s = std::floor((t - t0_) / T_ + 1e-12);
  return static_cast<int>(std::min<double>(std::max(s, 0.0), steps_ - 1));
}

Eigen::VectorXd MirroredGait::mirrorState(const Eigen::VectorXd& x, int k) const {
  return k % 2 ? mirror_.apply(x) : x;
}

Eigen::VectorXd MirroredGait::toPlanFrame(const Eigen::VectorXd& x, int k) const {
  Eigen::VectorXd y = x;
  y(fwd_) -= k * d_;
  return mirrorState(y, k);
}

Eigen::VectorXd MirroredGait::inputFromPlanFrame(const Eigen::VectorXd& u_plan, int k) const {
  if (k % 2 == 0) return u_plan;
  Eigen::VectorXd u(u_plan.size());
  for (int i = 0; i < u.size(); ++i) u(i) = input_sign_(i) * u_plan(input_perm_[i]);
  return u;
}

Eigen::VectorXd MirroredGait::nominalState(double t) const {
  const int k = stepAt(t);
  const double tp = std::min(std::max(planTime(t, k), plan_.startTime()), plan_.endTime());
  Eigen::VectorXd x = mirrorState(plan_.state(tp), k);
  x(fwd_) += k * d_;
  return x;
}

Eigen::VectorXd MirroredGait::nominalInput(double t) const {
  const int k = stepAt(t);
  const double tp = std::min(std::max(planTime(t, k), plan_.startTime()), plan_.endTime());
  return inputFromPlanFrame(plan_.input(tp), k);
}

}  // namespace dircon::experiment
