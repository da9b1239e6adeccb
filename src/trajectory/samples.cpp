#include "trajectory/samples.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"

namespace dircon::trajectory {

void checkSamples(const char* where, const char* times_name, const Eigen::VectorXd& times, const char* values_name,
                  const Eigen::MatrixXd& values) {
  if (times.size() < 2) {
    std::ostringstream os;
    os << where << ": argument '" << times_name << "' needs at least 2 knots, got " << times.size();
    throw ArgumentError(os.str());
  }
  checkFinite(where, times_name, times);
  for (Eigen::Index k = 0; k + 1 < times.size(); ++k) {
    if (!(times(k + 1) > times(k))) {
      std::ostringstream os;
      os.precision(17);
      os << where << ": argument '" << times_name << "' must be strictly increasing, but " << times_name << "("
         << k + 1 << ") = " << times(k + 1) << " <= " << times_name << "(" << k << ") = " << times(k);
      throw ArgumentError(os.str());
    }
  }
  if (values.cols() != times.size()) {
    std::ostringstream os;
    os << where << ": argument '" << values_name << "' has " << values.cols() << " columns, expected one per knot ("
       << times.size() << ")";
    throw ArgumentError(os.str());
  }
  checkFinite(where, values_name, values);
}

Eigen::Index locateInterval(const char* where, const Eigen::VectorXd& times, double t) {
  const Eigen::Index N = times.size() - 1;
  if (!std::isfinite(t) || t < times(0) || t > times(N)) {
    std::ostringstream os;
    os.precision(17);
    os << where << ": argument 't' = " << t << " is outside the signal's span [" << times(0) << ", " << times(N)
       << "]";
    throw ArgumentError(os.str());
  }
  const double* begin = times.data();
  const Eigen::Index k = std::upper_bound(begin, begin + times.size(), t) - begin - 1;
  return std::clamp<Eigen::Index>(k, 0, N - 1);
}

}  // namespace dircon::trajectory
