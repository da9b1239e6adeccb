#pragma once
// Per-term scratch for the templated multibody algorithms, one Data per
// scalar type. Terms are logically const; their scratch is not.
#include "multibody/derivatives.h"

namespace dircon::transcription {

struct Workspace {
  explicit Workspace(const multibody::Model& model) : deriv(model) {}
  template <class S>
  multibody::Data<S>& get() const {
    if constexpr (std::is_same_v<S, double>) return deriv.d;
    else return deriv.ad;
  }
  /// The same two Data, as the derivative routines take them.
  mutable multibody::DerivativeWorkspace deriv;
};

}  // namespace dircon::transcription
