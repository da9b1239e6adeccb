#pragma once
// First-order hold u(t): the input of a plan between its knots.
#include <Eigen/Core>

namespace dircon::trajectory {

/// First-order hold: u(t) linear between knots (the DIRCON control
/// parametrisation, paper §III-A: u is interpolated linearly between
/// collocation points).
///
///   u(t) = u_k + (t - t_k)/(t_{k+1} - t_k) (u_{k+1} - u_k),  t ∈ [t_k, t_{k+1}],
///
/// with knot times t_0 < t_1 < … < t_N (N + 1 entries) and knot values
/// u_k = values.col(k) (nu x (N + 1)). u is continuous, but its derivative
/// jumps at the knots, so an integrator must stop at every knot.
/// Outside [t_0, t_N] the signal is undefined (value() throws).
class FirstOrderHold {
 public:
  /// Throws ArgumentError naming the argument if `times` has fewer than two
  /// entries, is not strictly increasing or not finite, if `values` does not
  /// have times.size() columns, or has a non-finite entry.
  FirstOrderHold(const Eigen::VectorXd& times, const Eigen::MatrixXd& values);

  /// u(t) = u for t ∈ [t0, tf] (two knots).
  static FirstOrderHold constant(const Eigen::VectorXd& u, double t0, double tf);

  /// u(t), nu. Throws ArgumentError if t is outside [t_0, t_N] or not finite.
  Eigen::VectorXd value(double t) const;

  int nu() const { return static_cast<int>(values_.rows()); }
  int numKnots() const { return static_cast<int>(times_.size()); }
  double startTime() const { return times_(0); }
  double endTime() const { return times_(times_.size() - 1); }
  const Eigen::VectorXd& times() const { return times_; }
  const Eigen::MatrixXd& values() const { return values_; }

 private:
  Eigen::VectorXd times_;   ///< N + 1
  Eigen::MatrixXd values_;  ///< nu x (N + 1)
};

}  // namespace dircon::trajectory
