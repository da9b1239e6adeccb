#pragma once
// Per-term scratch for the templated multibody algorithms, one Data per
// scalar type. Terms are logically const; their scratch is not.
#include <memory>

#include "multibody/derivatives.h"
#include "multibody/second_order_ad.h"

namespace dircon::transcription {

/// The second-order scalar of the exact Hessian (multibody/second_order_ad.h).
using multibody::AD2;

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
