#include "trajectory/first_order_hold.h"

#include "trajectory/samples.h"

namespace dircon::trajectory {

FirstOrderHold::FirstOrderHold(const Eigen::VectorXd& times, const Eigen::MatrixXd& values)
    : times_(times), values_(values) {
  checkSamples("FirstOrderHold", "times", times, "values", values);
}

FirstOrderHold FirstOrderHold::constant(const Eigen::VectorXd& u, double t0, double tf) {
  Eigen::VectorXd times(2);
  times << t0, tf;
  Eigen::MatrixXd values(u.size(), 2);
  values.col(0) = u;
  values.col(1) = u;
  return FirstOrderHold(times, values);
}

Eigen::VectorXd FirstOrderHold::value(double t) const {
  const Eigen::Index k = locateInterval("FirstOrderHold::value", times_, t);
  const double s = (t - times_(k)) / (times_(k + 1) - times_(k));
  return (1.0 - s) * values_.col(k) + s * values_.col(k + 1);
}

}  // namespace dircon::trajectory
