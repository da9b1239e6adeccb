#pragma once
// Holonomic constraints φ(q) = 0 of an active set (paper eqs. 3-5):
// position φ, Jacobian J = ∂φ/∂q, and the bias J̇v so that
// ψ = J v (eq. 4) and α = J̇v + J v̇ (eq. 5).
#include <string>
#include <vector>

#include "multibody/kinematics.h"

namespace dircon::multibody {

/// Which constraints are active: the model's loop constraints (always, unless
/// `loops` is false) followed by the listed contact points, in that order.
struct ConstraintSet {
  std::vector<int> contacts;  ///< indices into Model::contacts
  bool loops = true;
};

/// Builds a set from contact names; throws ArgumentError on an unknown name.
ConstraintSet makeConstraintSet(const Model& model, const std::vector<std::string>& contact_names,
                                bool loops = true);

/// Number of rows d of φ for the set: pointDim() per point constraint and
/// contact, 1 per distance or joint-coupling constraint.
int constraintRows(const Model& model, const ConstraintSet& set);

/// Row offset of contact `k` (position in set.contacts) inside φ.
int contactRowOffset(const Model& model, const ConstraintSet& set, int k);

/// Evaluates the active constraints. For a contact, φ holds the contact
/// point's world coordinates along the model's constraint axes (the anchor is
/// the caller's business); loops carry their anchors. Any output may be null.
/// Needs forwardKinematics(q, v) (or (q) if Jdotv is null).
template <class S>
void constraintKinematics(const Model& model, const Data<S>& data, const ConstraintSet& set, VecX<S>* phi,
                          MatX<S>* J, VecX<S>* Jdotv) {
  const int d = constraintRows(model, set);
  const int n = model.nv();
  if (phi) phi->resize(d);
  if (J) J->resize(d, n);
  if (Jdotv) Jdotv->resize(d);
  const auto& axes = model.constraint_axes;
  const int pd = model.pointDim();
  Mat3X<S> Ja(3, n), Jb(3, n);
  int row = 0;
  auto putPoint = [&](const Vec3<S>& p, const Mat3X<S>* Jp, const Vec3<S>& a) {
    for (int k = 0; k < pd; ++k) {
      if (phi) (*phi)(row + k) = p(axes[k]);
      if (J) J->row(row + k) = Jp->row(axes[k]);
      if (Jdotv) (*Jdotv)(row + k) = a(axes[k]);
    }
    row += pd;
  };
  if (set.loops) {
    for (const auto& L : model.loops) {
      if (L.kind == LoopConstraint::Kind::kJointCoupling) {
        if (phi) (*phi)(row) = data.q(L.coordinate) - L.multiplier * data.q(L.leader) - L.offset;
        if (J) {
          J->row(row).setZero();
          (*J)(row, L.coordinate) = S(1.0);
          (*J)(row, L.leader) = S(-L.multiplier);
        }
        if (Jdotv) (*Jdotv)(row) = S(0.0);  // φ is linear in q: J is constant
        row += 1;
        continue;
      }
      const Vec3<S> pa = pointPosition(data, L.a);
      if (J) pointJacobian(model, data, L.a, Ja);
      const Vec3<S> aa = Jdotv ? pointBiasAcceleration(data, L.a) : Vec3<S>::Zero();
      switch (L.kind) {
        case LoopConstraint::Kind::kPointToWorld:
          putPoint(pa - L.anchor_W.template cast<S>(), &Ja, aa);
          break;
        case LoopConstraint::Kind::kPointToPoint: {
          const Vec3<S> pb = pointPosition(data, L.b);
          if (J) {
            pointJacobian(model, data, L.b, Jb);
            Ja -= Jb;
          }
          const Vec3<S> ab = Jdotv ? pointBiasAcceleration(data, L.b) : Vec3<S>::Zero();
          putPoint(pa - pb, &Ja, aa - ab);
          break;
        }
        case LoopConstraint::Kind::kDistance: {
          // φ = ½(|r|² - L²), r = p_WA - anchor; ψ = rᵀ ṙ; α = rᵀ r̈ + |ṙ|².
          const Vec3<S> r = pa - L.anchor_W.template cast<S>();
          if (phi) (*phi)(row) = 0.5 * (r.squaredNorm() - L.length * L.length);
          if (J) J->row(row) = r.transpose() * Ja;
          if (Jdotv) {
            const Vec3<S> rdot = pointVelocity<S>(data.V_W[L.a.body], pa);
            (*Jdotv)(row) = r.dot(aa) + rdot.squaredNorm();
          }
          row += 1;
          break;
        }
        case LoopConstraint::Kind::kJointCoupling:
          break;  // handled above
      }
    }
  }
  for (int c : set.contacts) {
    const PointOnBody& C = model.contacts[c];
    if (J) pointJacobian(model, data, C, Ja);
    putPoint(pointPosition(data, C), &Ja, Jdotv ? pointBiasAcceleration(data, C) : Vec3<S>::Zero());
  }
}

}  // namespace dircon::multibody

// Specialisations instantiated once, in instantiations_{double,ad}.cpp (instantiations.h).
#include "multibody/instantiations.h"
namespace dircon::multibody {
DIRCON_MULTIBODY_CONSTRAINTS_INSTANTIATIONS(extern, double)
DIRCON_MULTIBODY_CONSTRAINTS_INSTANTIATIONS(extern, AD)
}  // namespace dircon::multibody
