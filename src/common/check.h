#pragma once
// Argument checks that stay on in Release (assert does not).
#include <cmath>
#include <sstream>
#include <string>
#include <type_traits>

#include <Eigen/Core>

#include "common/error.h"

namespace dircon {

/// Throws ArgumentError "<where>: argument '<name>' has size <got>, expected <want>".
inline void checkSize(const char* where, const char* name, Eigen::Index got, Eigen::Index want) {
  if (got != want) {
    std::ostringstream os;
    os << where << ": argument '" << name << "' has size " << got << ", expected " << want;
    throw ArgumentError(os.str());
  }
}

/// Throws ArgumentError naming the first non-finite entry of a double vector
/// or matrix (column-major index); any Eigen expression. One allFinite()
/// pass when all is well; no-op for other scalars (autodiff).
template <class Derived>
void checkFinite(const char* where, const char* name, const Eigen::MatrixBase<Derived>& x) {
  using Scalar = typename Derived::Scalar;
  if constexpr (std::is_same_v<Scalar, double>) {
    if (x.allFinite()) return;
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      for (Eigen::Index i = 0; i < x.rows(); ++i) {
        if (!std::isfinite(x(i, j))) {
          std::ostringstream os;
          os << where << ": argument '" << name << "' has a non-finite entry at index " << i + j * x.rows();
          throw ArgumentError(os.str());
        }
      }
    }
  }
}

}  // namespace dircon
