#pragma once
// The inelastic impact map of a constraint set (paper eq. 16), the one
// solve of it: the reference (hybrid convergence, open-loop check of plans),
// the simulator's plastic impacts (sim/contact.cpp), the jump linearisation
// (lqr/jump_linearization.cpp) and the test of the NLP's impact residual
// (transcription::ImpactMap, which imposes the same equations as a residual)
// call it.
//
// At x⁻ = (q, v⁻), onto the set C active after the impact, with an optional
// external generalized impulse τ_ext (a push; none for a touchdown):
//   q⁺ = q,   H(q)(v⁺ − v⁻) = τ_ext + J(q)ᵀΛ,   J(q) v⁺ = 0,
// solved as the KKT system of kkt.h (solveKkt) for the velocity jump
// Δv = v⁺ − v⁻:
//   H Δv = τ_ext + JᵀΛ,   J Δv = −J v⁻,
// on the independent rows J_r of J; Λ is the least-norm impulse over all d
// rows (not unique when J is rank-deficient). Without τ_ext this is
//   v⁺ = Π(q) v⁻,   Π = I − H⁻¹J_rᵀ (J_r H⁻¹ J_rᵀ)⁻¹ J_r,
// the H-orthogonal projector onto null J (independent of which rows are
// taken). Templated on the scalar: Π_x = ∂(q⁺, v⁺)/∂(q⁻, v⁻) is forward AD
// through the same code (impactMapJacobian). An empty set leaves v⁻ as it
// is (plus H⁻¹τ_ext).
#include <Eigen/Core>

#include "multibody/constraints.h"
#include "multibody/data.h"
#include "multibody/dynamics.h"
#include "multibody/kkt.h"
#include "multibody/model.h"

namespace dircon::multibody {

/// v⁺ and the impulse of one impact.
template <class S>
struct ImpactMapResult {
  VecX<S> v_plus;   ///< nv
  VecX<S> impulse;  ///< Λ, the set's d rows (least norm)
  int rank = 0;     ///< rank of J
};

/// The impact map at (q, v_minus) onto `set` (file comment); `tau_ext` (nv)
/// may be null. Overwrites `data` (kinematics at q, H). Throws ArgumentError
/// on a wrong size of q, v_minus or tau_ext.
template <class S, class DQ, class DV>
ImpactMapResult<S> impactMap(const Model& model, Data<S>& data, const ConstraintSet& set,
                             const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& v_minus,
                             const VecX<S>* tau_ext = nullptr) {
  checkSize("impactMap", "q", q.size(), model.nq());
  checkSize("impactMap", "v_minus", v_minus.size(), model.nv());
  if (tau_ext) checkSize("impactMap", "tau_ext", tau_ext->size(), model.nv());
  forwardKinematics(model, data, q);
  const MatX<S>& H = massMatrix(model, data);
  KktFactors<S> factors;
  constraintKinematics<S>(model, data, set, nullptr, &factors.J, nullptr);
  const VecX<S> v = v_minus;
  const VecX<S> f = tau_ext ? *tau_ext : VecX<S>::Zero(model.nv());
  const VecX<S> b = -(factors.J * v);
  KktSolution<S> jump = solveKkt<S>(H, f, b, factors);
  ImpactMapResult<S> out;
  out.v_plus = v + jump.x;
  out.impulse = std::move(jump.force);
  out.rank = jump.rank;
  return out;
}

/// The reset map Δ(x⁻) = (q, v⁺) (2 nq) at x⁻ = (q, v⁻) and its Jacobian
/// Π_x = ∂Δ/∂x⁻ = [I, 0; ∂v⁺/∂q, Π] (2n x 2n) by forward AD through
/// impactMap<AD>. Throws ArgumentError if x_minus has not 2 nq entries.
void impactMapJacobian(const Model& model, const ConstraintSet& set, const Eigen::VectorXd& x_minus,
                       Eigen::VectorXd* x_plus, Eigen::MatrixXd& Pi_x);

}  // namespace dircon::multibody
