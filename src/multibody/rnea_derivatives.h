#pragma once
// Analytic first derivatives of inverse dynamics, ∂τ/∂q and ∂τ/∂v, by a
// recursion in world-frame spatial algebra (equivalent to Carpentier &
// Mansard, "Analytical derivatives of rigid body dynamics algorithms",
// RSS 2018, specialised to this code base: every body b hangs on one 1-DOF
// joint with world-frame motion subspace S_b (a 6-vector), nq = nv, q̇ = v).
//
// τ here is the full left-hand side of the paper's §II-A dynamics at a given
// acceleration a, including the passive joint forces:
//   τ(q, v, a) = ID(q, v, a) − τ_p(q, v) = H(q) a + C(q, v),
//   τ_p = −K (q − q_rest) − D v,  so ∂(−τ_p)/∂q = K, ∂(−τ_p)/∂v = D (diagonal).
//
// Notation (all in W, at the world origin): λ(j) the parent of body j, j ⪯ k
// "j is on the path from the root to k", V_k, A_k the spatial velocity and
// acceleration of k (A_0 = −g: gravity as base acceleration), I_k its
// inertia, f_k = I_k A_k + V_k ×* I_k V_k, F_j = Σ_{k⪰j} f_k the force
// transmitted by joint j, τ_j = S_jᵀ F_j. Ic_j = Σ_{k⪰j} I_k.
//
// Derivation. A change of q_j moves the subtree of j rigidly with twist S_j,
// so for every k ⪰ j: ∂S_k/∂q_j = S_j × S_k, ∂I_k/∂q_j = S_j×* I_k − I_k S_j×,
// and (from V_k = Σ_{i⪯k} S_i v_i, A_k = A_0 + Σ_{i⪯k} S_i a_i + (V_i × S_i) v_i,
// using the Jacobi identity)
//   ∂V_k/∂q_j = S_j × V_k − W_j,                       W_j = S_j × V_λ(j),
//   ∂A_k/∂q_j = S_j × A_k − Y_j − W_j × V_k,           Y_j = S_j × A_λ(j) − W_j × V_λ(j).
// The parts "S_j × (·)" are the rigid transport of the subtree; transported
// forces give S_j×* f_k, and S_kᵀ F_k is invariant under transport. What is
// left is linear in Y_j and W_j:
//   Σ_{k⪰i} ∂f_k/∂q_j = S_j×* F_i − Ic_i Y_j − Bc_i W_j          (i ⪰ j),
//   Bc_i = Σ_{k⪰i} B_k,   B_k = (V_k×*) I_k − I_k (V_k×) + ((I_k V_k)×̄*),
// where (f×̄*) is the matrix of W ↦ W ×* f. Similarly ∂V_k/∂v_j = S_j and
// ∂A_k/∂v_j = S_j × V_k + Z_j with Z_j = 2 V_j × S_j, so
//   Σ_{k⪰i} ∂f_k/∂v_j = Ic_i Z_j + Bc_i S_j.
// Hence, with ∂τ_i/∂(·)_j = 0 unless i ⪯ j or j ⪯ i:
//   j ⪯ i:  ∂τ_i/∂q_j = −S_iᵀ (Ic_i Y_j + Bc_i W_j),   ∂τ_i/∂v_j = S_iᵀ (Ic_i Z_j + Bc_i S_j);
//   i ≺ j:  ∂τ_i/∂q_j =  S_iᵀ D_j,  D_j = S_j×* F_j − Ic_j Y_j − Bc_j W_j,
//           ∂τ_i/∂v_j =  S_iᵀ E_j,  E_j = Ic_j Z_j + Bc_j S_j.
// One forward pass (FK, RNEA), one backward pass (F, Ic, Bc) and, per pair
// (i, j) on a common path, two 6-vector dot products: O(n · depth).
#include <vector>

#include "multibody/dynamics.h"

namespace dircon::multibody {

using Mat6d = Eigen::Matrix<double, 6, 6>;
using Vec6d = Vec6<double>;

/// Workspace and result of the analytic inverse-dynamics derivatives.
struct RneaDerivativeData {
  explicit RneaDerivativeData(const Model& model);
  std::vector<Mat6d> Bc_W;    ///< Bc_b (composite, see the file comment)
  std::vector<Vec6d> IcS_W;   ///< Ic_b S_b
  std::vector<Vec6d> BcTS_W;  ///< Bc_bᵀ S_b
  std::vector<Vec6d> W_W, Y_W, Z_W, D_W, E_W;  ///< per joint (see the file comment)
  Eigen::MatrixXd dtau_dq;  ///< ∂τ/∂q, nv x nq (with the spring stiffness K on the diagonal)
  Eigen::MatrixXd dtau_dv;  ///< ∂τ/∂v, nv x nv (with the damping D on the diagonal)
};

/// ∂τ/∂q and ∂τ/∂v of τ = ID(q, v, a) − τ_p(q, v) into rd, from a `data`
/// that already holds forwardKinematics(q, v), massMatrix (the composite
/// inertias Ic_W) and inverseDynamics(a) (A_W, composite F_W), all at the
/// same (q, v, a).
void inverseDynamicsDerivativesFromData(const Model& model, const Data<double>& data, RneaDerivativeData& rd);

/// Runs forwardKinematics(q, v), massMatrix and inverseDynamics(a) on `data`
/// (so data.H = H(q) and data.tau = ID(q, v, a) afterwards), then
/// inverseDynamicsDerivativesFromData. q: nq, v, a: nv.
void inverseDynamicsDerivatives(const Model& model, Data<double>& data, RneaDerivativeData& rd,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& a);

}  // namespace dircon::multibody
