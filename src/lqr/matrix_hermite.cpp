#include "lqr/matrix_hermite.h"

#include <algorithm>

namespace dircon::lqr {

Eigen::MatrixXd cubicHermite(double t0, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& d0, double t1,
                             const Eigen::MatrixXd& x1, const Eigen::MatrixXd& d1, double t) {
  const double h = t1 - t0, s = (t - t0) / h, s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * x0 + ((s3 - 2 * s2 + s) * h) * d0 + (-2 * s3 + 3 * s2) * x1 +
         ((s3 - s2) * h) * d1;
}

Eigen::MatrixXd MatrixHermiteSamples::value(double t) const {
  const Eigen::Index M = times.size();
  if (M == 1) return values.front();
  // The interval k with t_k <= t < t_{k+1} (the last one at t_end).
  const double* begin = times.data();
  Eigen::Index k = std::upper_bound(begin, begin + M, t) - begin - 1;
  k = std::min<Eigen::Index>(std::max<Eigen::Index>(k, 0), M - 2);
  const auto kink = std::lower_bound(kinks.begin(), kinks.end(), k + 1);
  const Eigen::MatrixXd& d1 =
      kink != kinks.end() && *kink == k + 1 ? slopes_before[kink - kinks.begin()] : slopes[k + 1];
  return cubicHermite(times(k), values[k], slopes[k], times(k + 1), values[k + 1], d1, t);
}

}  // namespace dircon::lqr
