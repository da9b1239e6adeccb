#pragma once
// The terms that join the modes of a hybrid trajectory (paper §III-A.2) and
// keep its contacts on the right side of the terrain.
//
// Jump from mode j−1 (last knot x⁻ = (q⁻, v⁻)) into mode j (first knot
// x⁺ = (q⁺, v⁺)) whose active set C_j adds contacts (an impact):
//   q⁺ = q⁻                                     (eq. 15; a LinearTerm)
//   v⁺ = v⁻ + H(q⁻)⁻¹ J_j(q⁻)ᵀ Λ                 (eq. 16, G(q, Λ))
//   J_j(q⁺) v⁺ = 0                               (the contacts stick after it)
// with Λ ∈ R^{d_j} the impulse of C_j (loops and every contact of mode j,
// also those already in contact) as decision variables. ImpactMap imposes
// eq. (16) multiplied through by the (symmetric positive definite) mass
// matrix, H(q⁻)(v⁺ − v⁻) − J_j(q⁻)ᵀ Λ = 0, which has the same solutions and
// needs no factorisation in its derivative. A jump that only releases
// contacts (C_j ⊆ C_{j−1}) has no impulse: x⁺ = x⁻.
//
// Guards: a contact inactive in a mode keeps a non-negative terrain gap
// g = p_z − h(p_x, p_y) (multibody::Terrain) at the mode's knots, and a
// contact that becomes active touches the terrain at the transition (its
// normal row of φ at the terrain height, imposed at the new mode's first
// knot). TerrainGap gives g for a list of contacts; it also serves the
// swing-foot clearance (g ≥ c at a mode's middle knot). On a step, a contact
// standing on the top (or the ground) must also stand beyond (before) the
// riser: RiserSide gives s (p_x − step_x) ≥ 0 at its stance's first knot
// (no slip keeps it there) for the contacts whose x position is no anchor
// variable (bounded there instead): a flat foot's heel, whose x row repeats
// the toe's.
#include <string>
#include <vector>

#include "nlp/term.h"
#include "transcription/workspace.h"
#include "multibody/dynamics.h"
#include "multibody/terrain.h"

namespace dircon::transcription {

/// H(q⁻)(v⁺ − v⁻) − J(q⁻)ᵀΛ (n rows), J of the post-jump active set `set`.
/// Local variables: x⁻ = (q⁻, v⁻) (2n), v⁺ (n), Λ (d). Jacobian exact, by
/// forward-mode AD (q enters through H and J).
class ImpactMap : public nlp::AutoDiffTerm<ImpactMap> {
 public:
  ImpactMap(const multibody::Model& model, const multibody::ConstraintSet& set)
      : model_(model), set_(set), d_(multibody::constraintRows(model, set)), ws_(model) {}
  std::string name() const override { return "impact_map"; }
  int rows() const override { return model_.nv(); }
  int vars() const override { return 3 * model_.nv() + d_; }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nv();
    auto& data = ws_.get<S>();
    multibody::forwardKinematics(model_, data, z.head(n));
    const multibody::MatX<S>& H = multibody::massMatrix(model_, data);
    multibody::MatX<S> J;
    multibody::constraintKinematics<S>(model_, data, set_, nullptr, &J, nullptr);
    const multibody::VecX<S> dv = z.segment(2 * n, n) - z.segment(n, n);
    out = H * dv - J.transpose() * z.segment(3 * n, d_);
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  int d_;
  Workspace ws_;
};

/// One row per listed contact, a function of its world position p_W(q):
/// Derived::row<S>(i, p_W). Local variables: q (n). Exact by AD.
template <class Derived>
class ContactPointRows : public nlp::AutoDiffTerm<Derived> {
 public:
  ContactPointRows(const multibody::Model& model, std::vector<int> contacts)
      : model_(model), contacts_(std::move(contacts)), ws_(model) {}
  int rows() const override { return static_cast<int>(contacts_.size()); }
  int vars() const override { return model_.nq(); }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    auto& data = ws_.template get<S>();
    multibody::forwardKinematics(model_, data, z);
    out.resize(rows());
    for (int i = 0; i < rows(); ++i)
      out(i) = static_cast<const Derived&>(*this).template row<S>(
          i, multibody::pointPosition(data, model_.contacts[contacts_[i]]));
  }

 protected:
  const multibody::Model& model_;
  std::vector<int> contacts_;
  Workspace ws_;
};

/// The terrain gap g_i = p_z − h(p_x, p_y) of each listed contact (one row
/// each) [m]. h is piecewise constant (flat, step), so ∂g/∂q = ∂p_z/∂q away
/// from a riser.
class TerrainGap : public ContactPointRows<TerrainGap> {
 public:
  TerrainGap(const multibody::Model& model, std::vector<int> contacts, const multibody::Terrain& terrain)
      : ContactPointRows(model, std::move(contacts)), terrain_(terrain) {}
  std::string name() const override { return "terrain_gap"; }
  template <class S>
  S row(int, const Eigen::Matrix<S, 3, 1>& p_W) const {
    return terrain_.gap<S>(p_W);
  }

 private:
  multibody::Terrain terrain_;
};

/// The signed horizontal distance r_i = s_i (p_x,i − step_x) of each listed
/// contact from the step's riser (one row each) [m], s_i = +1 for a contact
/// on the top (it must stand at x ≥ step_x), −1 on the ground.
class RiserSide : public ContactPointRows<RiserSide> {
 public:
  RiserSide(const multibody::Model& model, std::vector<int> contacts, std::vector<double> sides, double step_x)
      : ContactPointRows(model, std::move(contacts)), sides_(std::move(sides)), step_x_(step_x) {}
  std::string name() const override { return "riser_side"; }
  template <class S>
  S row(int i, const Eigen::Matrix<S, 3, 1>& p_W) const {
    return S(sides_[i]) * (p_W(0) - S(step_x_));
  }

 private:
  std::vector<double> sides_;
  double step_x_;
};

}  // namespace dircon::transcription
