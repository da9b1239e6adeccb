#pragma once
// Analytic q- and v-derivatives of the constraint kinematics of an active set
// (paper eqs. 3-5): ∂(J(q)ᵀλ)/∂q, ∂(J(q) w)/∂q (w = v gives ∂ψ/∂q, eq. 4) and
// ∂(J a + J̇v)/∂(q, v) at fixed a (the constraint acceleration α, eq. 5).
//
// For a point C on body b at world position p, the column of joint j ⪯ b of
// J_C is J_j = pv(S_j, p), with pv(M, p) = M_lin + M_ang × p the velocity at p
// of the twist M. Moving q_j moves the subtree of j rigidly with twist S_j
// (see rnea_derivatives.h), which gives, with ω_j = S_j,ang:
//   ∂J_i/∂q_j = ω_j × J_i  (j ⪯ i ⪯ b),   ∂J_i/∂q_j = ω_i × J_j  (i ≺ j ⪯ b).
// Hence, for a fixed world force f at C,
//   ∂(J_Cᵀ f)_i/∂q_j = ω_a · (J_d × f),   a, d the ancestor and descendant of {i, j}
// (symmetric: it is the Hessian of f·p_C(q)); for a fixed w with body twists
// V^w_k = Σ_{i⪯k} S_i w_i,
//   ∂(J_C w)/∂q_j = ω_j × pv(V^w_b − V^w_λ(j), p) + ω^w_λ(j) × J_j;
// and for the acceleration of C at fixed a, a_C = pv(A_b − A_0, p) + ω_b × ṗ
// with ṗ = pv(V_b, p) and A from RNEA at a:
//   ∂a_C/∂q_j = pv(∂A, p) + ω̇_b × J_j + ∂ω × ṗ + ω_b × (pv(∂V, p) + ω_b × J_j),
//     ∂V = S_j × (V_b − V_λ(j)),  ∂A = S_j × (A_b − A_λ(j)) − (S_j × V_λ(j)) × (V_b − V_λ(j));
//   ∂a_C/∂v_j = pv(S_j × V_b + 2 V_j × S_j, p) + ω_j × ṗ + ω_b × J_j.
// Rows follow constraintKinematics: point rows pick the model's constraint
// axes; a point-to-point loop is the difference of its two points; a distance
// loop φ = ½(|r|² − L²), r = p_A − anchor, has J = rᵀJ_A, Jw = rᵀ J_A w,
// α = rᵀ a_A + |ṙ|², differentiated by the product rule.
#include "multibody/constraints.h"

namespace dircon::multibody {

/// ∂(J(q)ᵀλ)/∂q at fixed λ (d = constraintRows(set)), nv x nq, into `out`.
/// Needs forwardKinematics(q).
void constraintForceDerivative(const Model& model, const Data<double>& data, const ConstraintSet& set,
                               const Eigen::VectorXd& lambda, Eigen::MatrixXd& out);

/// ∂(J(q) w)/∂q at fixed w (nv), d x nq, into `out`. Needs forwardKinematics(q).
void constraintVelocityDerivative(const Model& model, const Data<double>& data, const ConstraintSet& set,
                                  const Eigen::VectorXd& w, Eigen::MatrixXd& out);

/// ∂(J a + J̇v)/∂q and ∂/∂v (d x nq, d x nv) at the fixed a of the last
/// inverseDynamics(a) call on `data` (which must follow forwardKinematics(q, v)).
void constraintAccelerationDerivatives(const Model& model, const Data<double>& data, const ConstraintSet& set,
                                       Eigen::MatrixXd& dalpha_dq, Eigen::MatrixXd& dalpha_dv);

}  // namespace dircon::multibody
