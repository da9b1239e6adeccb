#pragma once
// Scalar helpers shared by the templated algorithms: the autodiff type and
// the value of a scalar whatever its type.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace dircon::multibody {

/// Number of derivative directions one AD pass carries. The derivative
/// vector has this fixed size: no heap allocation, no run-time size checks,
/// and constants carry explicit zero derivatives (a dynamic-size derivative
/// vector lets a size-0 constant meet a sized one, which Eigen does not
/// reconcile inside expressions). Wider Jacobians are taken in chunks.
constexpr int kMaxDirections = 12;
using ADDerivatives = Eigen::Matrix<double, kMaxDirections, 1>;
/// Forward-mode autodiff scalar used for all exact derivatives.
using AD = Eigen::AutoDiffScalar<ADDerivatives>;

inline double valueOf(double x) { return x; }
inline double valueOf(const AD& x) { return x.value(); }

template <class Derived>
Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> valuesOf(
    const Eigen::MatrixBase<Derived>& x) {
  Eigen::Matrix<double, Derived::RowsAtCompileTime, Derived::ColsAtCompileTime> r(x.rows(), x.cols());
  for (Eigen::Index j = 0; j < x.cols(); ++j)
    for (Eigen::Index i = 0; i < x.rows(); ++i) r(i, j) = valueOf(x(i, j));
  return r;
}

}  // namespace dircon::multibody
