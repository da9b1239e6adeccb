#pragma once
// Checks and interval lookup shared by the piecewise signals of a plan
// (first-order hold, cubic Hermite spline): samples at strictly increasing
// times t_0 < t_1 < … < t_N, one column of values per time.
#include <Eigen/Core>

namespace dircon::trajectory {

/// Throws ArgumentError naming the argument if `times` has fewer than two
/// entries, is not finite or not strictly increasing, or if `values` does not
/// have times.size() columns or has a non-finite entry.
void checkSamples(const char* where, const char* times_name, const Eigen::VectorXd& times, const char* values_name,
                  const Eigen::MatrixXd& values);

/// The interval k (0 ≤ k ≤ N − 1) with t_k ≤ t < t_{k+1}, or N − 1 at t = t_N:
/// at an interior sample time the interval that starts there. Throws
/// ArgumentError naming 't' if t is not finite or outside [t_0, t_N].
Eigen::Index locateInterval(const char* where, const Eigen::VectorXd& times, double t);

}  // namespace dircon::trajectory
