#pragma once
// Piecewise cubic Hermite interpolation of matrix-valued samples (S(t) and
// K(t) of the TVLQR, tvlqr.h) whose slope may jump at chosen samples.
//
// On [t_k, t_{k+1}], h = t_{k+1} − t_k, s = (t − t_k)/h:
//   X(t) = (2s³ − 3s² + 1) X_k + (s³ − 2s² + s) h Ẋ_k⁺
//        + (−2s³ + 3s²) X_{k+1} + (s³ − s²) h Ẋ_{k+1}⁻,
// with Ẋ_k⁺ the slope after sample k and Ẋ_{k+1}⁻ the slope before sample
// k + 1. They are equal except at the samples listed as kinks (the plan's
// spline breakpoints, where ẍ₀ jumps and with it Ṗ, Ṡ and K̇).
#include <vector>

#include <Eigen/Core>

namespace dircon::lqr {

/// The cubic of one interval at t (formula above).
Eigen::MatrixXd cubicHermite(double t0, const Eigen::MatrixXd& x0, const Eigen::MatrixXd& d0, double t1,
                             const Eigen::MatrixXd& x1, const Eigen::MatrixXd& d1, double t);

/// Samples ascending in time: values[k], slopes[k] (after sample k; at the
/// last sample, before it), and for each kinks[j] (ascending sample
/// indices) the slope before it, slopes_before[j].
struct MatrixHermiteSamples {
  const Eigen::VectorXd& times;
  const std::vector<Eigen::MatrixXd>& values;
  const std::vector<Eigen::MatrixXd>& slopes;
  const std::vector<Eigen::Index>& kinks;
  const std::vector<Eigen::MatrixXd>& slopes_before;

  /// X(t) for t in [times(0), times(end)] (the caller checks the range).
  Eigen::MatrixXd value(double t) const;
};

}  // namespace dircon::lqr
