#pragma once
// Per-term scratch for the templated multibody algorithms, one Data per
// scalar type. Terms are logically const; their scratch is not.
#include <memory>

#include "multibody/derivatives.h"

namespace dircon::transcription {

/// Second-order forward-mode scalar for the exact Hessian (hessian.h): an AD
/// whose derivatives are themselves AD, so that
/// x.derivatives()(b).derivatives()(a) = ∂²x/∂z_b∂z_a for the
/// kMaxDirections "outer" directions b and "inner" directions a seeded.
using AD2 = Eigen::AutoDiffScalar<Eigen::Matrix<multibody::AD, multibody::kMaxDirections, 1>>;

}  // namespace dircon::transcription

namespace Eigen {
// Eigen declares AD2 x AD (its derivative scalar) in matrix expressions; the
// templated algorithms also mix AD2 with double constants (0.5 * x, the
// model's double matrices), as they do with AD.
template <class BinaryOp>
struct ScalarBinaryOpTraits<dircon::transcription::AD2, double, BinaryOp> {
  typedef dircon::transcription::AD2 ReturnType;
};
template <class BinaryOp>
struct ScalarBinaryOpTraits<double, dircon::transcription::AD2, BinaryOp> {
  typedef dircon::transcription::AD2 ReturnType;
};
}  // namespace Eigen

namespace dircon::transcription {

struct Workspace {
  explicit Workspace(const multibody::Model& model) : deriv(model), model_(&model) {}
  template <class S>
  multibody::Data<S>& get() const {
    if constexpr (std::is_same_v<S, double>) {
      return deriv.d;
    } else if constexpr (std::is_same_v<S, AD2>) {
      if (!ad2_) ad2_ = std::make_unique<multibody::Data<AD2>>(*model_);  // only with the exact Hessian
      return *ad2_;
    } else {
      return deriv.ad;
    }
  }
  /// The same two Data, as the derivative routines take them.
  mutable multibody::DerivativeWorkspace deriv;

 private:
  const multibody::Model* model_;
  mutable std::unique_ptr<multibody::Data<AD2>> ad2_;
};

}  // namespace dircon::transcription
