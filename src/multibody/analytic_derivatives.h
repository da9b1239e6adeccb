#pragma once
// Analytic derivatives of the explicit and the constrained forward dynamics
// (paper eqs. 2, 5), from the analytic inverse-dynamics derivatives
// (rnea_derivatives.h) and constraint-kinematics derivatives
// (constraint_derivatives.h); no autodiff. Same outputs as the autodiff
// functions of derivatives.h, which stay the reference implementation
// (tests/multibody/test_analytic_derivatives.cpp compares the two to 1e-10).
//
// ∂f̄ (f̄ = H⁻¹(Bu + Jᵀλ − C), eq. 2): differentiating H f̄ + C − Bu − Jᵀλ = 0
// at fixed a = f̄ with τ(q, v, a) = H a + C (rnea_derivatives.h),
//   ∂f̄/∂q = −H⁻¹ (∂τ/∂q|_{a=f̄} − ∂(Jᵀλ)/∂q),   ∂f̄/∂v = −H⁻¹ ∂τ/∂v|_{a=f̄},
//   ∂f̄/∂u = H⁻¹ B,   ∂f̄/∂λ = H⁻¹ Jᵀ,
// all four from one Cholesky factorisation of H and one multi-column solve.
#include "multibody/constraint_derivatives.h"
#include "multibody/derivatives.h"

namespace dircon::multibody {

/// f̄ and ∂f̄/∂(q, v, u, λ), analytic; same arguments and outputs as
/// forwardDynamicsDerivatives. Leaves ws.d at (q, v) with H and ID(f̄).
void forwardDynamicsDerivativesAnalytic(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                        const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                                        const Eigen::VectorXd& lambda, ForwardDynamicsDerivatives& out);

/// Constrained forward dynamics (v̇, least-norm λ) and derivatives w.r.t.
/// q, v, u; same outputs as constrainedForwardDynamicsDerivatives, by the same
/// implicit differentiation of H v̇ + C − Bu − Jᵀλ = 0, J v̇ + J̇v = 0 on the
/// independent rows J_r (derivatives.cpp), with the q, v derivatives of
/// τ(q, v, v̇), Jᵀλ, J v̇ + J̇v and J w formed analytically, and the linear
/// algebra on the half-solves X = L⁻¹R1, Z = L⁻¹J_rᵀ of H = L Lᵀ:
///   (ZᵀZ) dμ = R2 − Zᵀ X,   dv̇ = L⁻ᵀ (X + Z dμ),
///   dλ = T (TᵀT)⁻¹ dμ + (1 − P Jᵀ) ∂(J w)/∂q   (dλ = dμ at full rank).
void constrainedForwardDynamicsDerivativesAnalytic(const Model& model, DerivativeWorkspace& ws,
                                                   const ConstraintSet& set, const Eigen::VectorXd& q,
                                                   const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                                                   ConstrainedDynamicsDerivatives& out);

/// Everything DIRCON's dynamics terms need at one point z = (q, v, u, λ)
/// (the fields of dircon::transcription::KnotDynamics, same layout):
struct DynamicsPointDerivatives {
  Eigen::VectorXd vdot;         ///< f̄ (nv)
  Eigen::MatrixXd D;            ///< ∂f̄/∂(q, v, u, λ), nv x (2nv + nu + d)
  Eigen::MatrixXd J;            ///< J(q), d x nv
  Eigen::MatrixXd dalpha_dx;    ///< ∂(J̇v + J a)/∂(q, v) at fixed a = f̄, d x 2nv (0 rows without rates)
  Eigen::MatrixXd dpsi_dq;      ///< ∂(J v)/∂q at fixed v, d x nq (0 rows without rates)
  Eigen::MatrixXd dJTgamma_dq;  ///< ∂(J(q)ᵀγ)/∂q, nv x nq (zero when γ is null or d = 0)
};

/// DynamicsPointDerivatives at z = (q, v, u, λ) (2nv + nu + d); `gamma` (d)
/// may be null; without `rates`, dalpha_dx and dpsi_dq are left with 0 rows.
void dynamicsPointDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                              const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::VectorXd* gamma, bool rates,
                              DynamicsPointDerivatives& out);

}  // namespace dircon::multibody
