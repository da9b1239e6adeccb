#pragma once
// Piecewise cubic Hermite spline x(t): the state of a plan between its
// breakpoints (the knots, and the collocation points where the
// transcription has them).
#include <Eigen/Core>

namespace dircon::trajectory {

/// Through breakpoints t_0 < … < t_N with values x_i and slopes ẋ_i
/// (dim x (N + 1) each), on [t_i, t_{i+1}] with h = t_{i+1} − t_i,
/// s = (t − t_i)/h:
///
///   x(t) = (2s³ − 3s² + 1) x_i + (s³ − 2s² + s) h ẋ_i
///        + (−2s³ + 3s²) x_{i+1} + (s³ − s²) h ẋ_{i+1}.
///
/// x and ẋ are continuous (C¹); ẍ jumps at the breakpoints, where
/// secondDerivative() returns the value of the interval that starts there
/// (the last interval's at t_N). This is the Hermite–Simpson state spline of
/// paper eq. (8): with the knots alone, its midpoint is the collocation state
/// x_c = ½(x_k + x_{k+1}) + h/8 (ẋ_k − ẋ_{k+1}); adding (t_c, x_c, ẋ_s(t_c))
/// as a breakpoint reproduces the same cubic exactly.
class CubicHermiteSpline {
 public:
  /// Throws ArgumentError naming the argument for fewer than 2 breakpoints,
  /// non-increasing or non-finite times, a column count other than one per
  /// breakpoint, values and slopes of different row counts, or a non-finite entry.
  CubicHermiteSpline(const Eigen::VectorXd& times, const Eigen::MatrixXd& values, const Eigen::MatrixXd& slopes);

  /// x(t), ẋ(t), ẍ(t) (dim). Throw ArgumentError outside [t_0, t_N] or for a non-finite t.
  Eigen::VectorXd value(double t) const;
  Eigen::VectorXd derivative(double t) const;
  Eigen::VectorXd secondDerivative(double t) const;

  /// The interval i with t_i ≤ t < t_{i+1} (the last one at t_N); throws as value().
  Eigen::Index intervalAt(double t) const;
  /// The cubic of interval i evaluated at any finite t, also outside
  /// [t_i, t_{i+1}] (a polynomial continuation, for difference stencils that
  /// must not straddle a breakpoint, where ẍ jumps). Throws ArgumentError
  /// for an i outside [0, N − 1].
  Eigen::VectorXd pieceValue(Eigen::Index i, double t) const;

  int dim() const { return static_cast<int>(values_.rows()); }
  int numBreakpoints() const { return static_cast<int>(times_.size()); }
  double startTime() const { return times_(0); }
  double endTime() const { return times_(times_.size() - 1); }
  const Eigen::VectorXd& times() const { return times_; }
  const Eigen::MatrixXd& values() const { return values_; }
  const Eigen::MatrixXd& slopes() const { return slopes_; }

 private:
  /// The order-th t-derivative (0, 1, 2) of the cubic of interval i at t.
  Eigen::VectorXd combine(Eigen::Index i, double t, int order) const;

  Eigen::VectorXd times_;
  Eigen::MatrixXd values_, slopes_;
};

}  // namespace dircon::trajectory
