#pragma once
// Scalar helpers shared by the templated algorithms: the autodiff type and
// the value of a scalar whatever its type.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

namespace dircon::multibody {

/// Largest number of derivative directions one AD pass carries. The
/// derivative vector lives inline (no heap allocation in the hot path);
/// wider Jacobians are taken in chunks of this many directions.
constexpr int kMaxDirections = 64;
using ADDerivatives = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDirections, 1>;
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
