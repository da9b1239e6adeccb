#include "reference/input_signal.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"

namespace dircon::reference {

FirstOrderHold::FirstOrderHold(const Eigen::VectorXd& times, const Eigen::MatrixXd& values)
    : times_(times), values_(values) {
  const char* where = "FirstOrderHold";
  if (times.size() < 2) {
    std::ostringstream os;
    os << where << ": argument 'times' needs at least 2 knots, got " << times.size();
    throw ArgumentError(os.str());
  }
  checkFinite(where, "times", times);
  for (Eigen::Index k = 0; k + 1 < times.size(); ++k) {
    if (!(times(k + 1) > times(k))) {
      std::ostringstream os;
      os << where << ": argument 'times' must be strictly increasing, but times(" << k + 1 << ") = " << times(k + 1)
         << " <= times(" << k << ") = " << times(k);
      throw ArgumentError(os.str());
    }
  }
  if (values.cols() != times.size()) {
    std::ostringstream os;
    os << where << ": argument 'values' has " << values.cols() << " columns, expected one per knot ("
       << times.size() << ")";
    throw ArgumentError(os.str());
  }
  checkFinite(where, "values", values);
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
  if (!std::isfinite(t) || t < startTime() || t > endTime()) {
    std::ostringstream os;
    os.precision(17);
    os << "FirstOrderHold::value: argument 't' = " << t << " is outside the signal's span [" << startTime() << ", "
       << endTime() << "]";
    throw ArgumentError(os.str());
  }
  // Interval k with t_k <= t <= t_{k+1}.
  const double* begin = times_.data();
  const double* end = begin + times_.size();
  Eigen::Index k = std::upper_bound(begin, end, t) - begin - 1;
  k = std::clamp<Eigen::Index>(k, 0, times_.size() - 2);
  const double s = (t - times_(k)) / (times_(k + 1) - times_(k));
  return (1.0 - s) * values_.col(k) + s * values_.col(k + 1);
}

}  // namespace dircon::reference
