#pragma once
// Friction limits on one contact force λ_j (paper §III-A.1). The force's
// components are along the model's constraint axes; the surface normal is
// world z. Normal force λ_n >= 0 is a variable bound; the cone is one of:
//   exact Coulomb cone:  μ² λ_n² − |λ_t|² >= 0                     (1 row)
//   polyhedral, N_d facets (inscribed):  μ cos(π/N_d) λ_n − d_iᵀ λ_t >= 0
//     with d_i = (cos 2πi/N_d, sin 2πi/N_d) in 3D; in the plane the two
//     facets are μ λ_n ∓ λ_x >= 0.                                  (N_d rows)
#include <cmath>

#include "nlp/term.h"

namespace dircon::transcription {

enum class FrictionModel { kNone, kCone, kPolyhedral };

class FrictionCone : public nlp::AutoDiffTerm<FrictionCone> {
 public:
  /// dim: 2 (planar: x, z) or 3 (x, y, z). facets used for kPolyhedral
  /// (forced to 2 in the plane).
  FrictionCone(int dim, double mu, FrictionModel model, int facets)
      : dim_(dim), mu_(mu), model_(model), facets_(dim == 2 ? 2 : facets) {}
  std::string name() const override {
    return model_ == FrictionModel::kCone ? "friction_cone" : "friction_polyhedron";
  }
  int rows() const override { return model_ == FrictionModel::kCone ? 1 : facets_; }
  int vars() const override { return dim_; }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const S ln = z(dim_ - 1);
    out.resize(rows());
    if (model_ == FrictionModel::kCone) {
      S t2 = z(0) * z(0);
      if (dim_ == 3) t2 += z(1) * z(1);
      out(0) = mu_ * mu_ * ln * ln - t2;
      return;
    }
    if (dim_ == 2) {
      out(0) = mu_ * ln - z(0);
      out(1) = mu_ * ln + z(0);
      return;
    }
    const double c = std::cos(M_PI / facets_);
    for (int i = 0; i < facets_; ++i) {
      const double th = 2.0 * M_PI * i / facets_;
      out(i) = mu_ * c * ln - (std::cos(th) * z(0) + std::sin(th) * z(1));
    }
  }

 private:
  int dim_;
  double mu_;
  FrictionModel model_;
  int facets_;
};

}  // namespace dircon::transcription
