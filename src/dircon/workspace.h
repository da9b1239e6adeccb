#pragma once
// Per-term scratch for the templated multibody algorithms, one Data per
// scalar type. Terms are logically const; their scratch is not.
#include "multibody/data.h"
#include "multibody/scalar.h"

namespace dircon::transcription {

struct Workspace {
  explicit Workspace(const multibody::Model& model) : d(model), ad(model) {}
  template <class S>
  multibody::Data<S>& get() const {
    if constexpr (std::is_same_v<S, double>) return d;
    else return ad;
  }
  mutable multibody::Data<double> d;
  mutable multibody::Data<multibody::AD> ad;
};

}  // namespace dircon::transcription
