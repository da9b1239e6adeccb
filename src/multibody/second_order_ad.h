#pragma once
// The second-order forward-mode scalar of the exact Hessians
// (nlp::autodiffWeightedHessian, nlp/hessian.h; the transcription's
// per-term Data<AD2>, transcription/workspace.h).
#include "multibody/scalar.h"

namespace dircon::multibody {

/// An AD whose derivatives are themselves AD, so that
/// x.derivatives()(b).derivatives()(a) = ∂²x/∂z_b∂z_a for the
/// kMaxDirections "outer" directions b and "inner" directions a seeded.
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<AD, kMaxDirections, 1>>;

}  // namespace dircon::multibody

namespace Eigen {
// Eigen declares AD2 x AD (its derivative scalar) in matrix expressions; the
// templated algorithms also mix AD2 with double constants (0.5 * x, the
// model's double matrices), as they do with AD.
template <class BinaryOp>
struct ScalarBinaryOpTraits<dircon::multibody::AD2, double, BinaryOp> {
  typedef dircon::multibody::AD2 ReturnType;
};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, dircon::multibody::AD2, BinaryOp> {
  typedef dircon::multibody::AD2 ReturnType;
};
}  // namespace Eigen
