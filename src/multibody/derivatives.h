#pragma once
// Exact first derivatives of the dynamics, from forward-mode autodiff
// through the same templated code that gives the values.
#include <memory>

#include "multibody/dynamics.h"
#include "multibody/rnea_derivatives.h"

namespace dircon::multibody {

/// Reusable workspace: one Data<double>, one Data<AD>, and the workspace of
/// the analytic derivatives (analytic_derivatives.h).
struct DerivativeWorkspace {
  explicit DerivativeWorkspace(const Model& model) : d(model), ad(model), rnea(model) {}
  Data<double> d;
  Data<AD> ad;
  RneaDerivativeData rnea;
  KktFactors<double> factors;  ///< of the last constrained value pass
};

/// v̇ = f̄(q, v, u, λ) (eq. 2) and its partial derivatives.
struct ForwardDynamicsDerivatives {
  Eigen::VectorXd vdot;       ///< nv
  Eigen::MatrixXd dvdot_dq;   ///< nv x nq
  Eigen::MatrixXd dvdot_dv;   ///< nv x nv
  Eigen::MatrixXd dvdot_du;   ///< nv x nu  (= H⁻¹B)
  Eigen::MatrixXd dvdot_dlambda;  ///< nv x d (= H⁻¹Jᵀ)
};

/// Computes f̄ and its derivatives. The q and v derivatives come from the
/// identity H(q) f̄ + C(q,v) - Bu - J(q)ᵀλ = 0 differentiated at fixed
/// a = f̄:  ∂f̄/∂(q,v) = -H⁻¹ ∂/∂(q,v)[ID(q, v, a) - τ_p - Jᵀλ], with the
/// bracket from one autodiff pass of inverse dynamics over (q, v) only.
void forwardDynamicsDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                                const Eigen::VectorXd& lambda, ForwardDynamicsDerivatives& out);

/// Constrained forward dynamics (v̇, least-norm λ) and derivatives w.r.t. q, v, u.
/// Values from the double constrainedForwardDynamics; derivatives by implicit
/// differentiation of H v̇ + C − Bu − Jᵀλ = 0, J v̇ + J̇v = 0 (eqs. 2, 5) on the
/// independent rows J_r, with one autodiff pass over (q, v) only (u enters
/// linearly) and, for rank-deficient J, the derivative of λ = (Jᵀ)⁺ Jᵀλ at
/// constant rank (see derivatives.cpp). Valid where the rank of J is locally
/// constant.
struct ConstrainedDynamicsDerivatives {
  Eigen::VectorXd vdot, lambda;
  int rank = 0;
  Eigen::MatrixXd dvdot_dq, dvdot_dv, dvdot_du;
  Eigen::MatrixXd dlambda_dq, dlambda_dv, dlambda_du;
};

void constrainedForwardDynamicsDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                           const Eigen::VectorXd& u, ConstrainedDynamicsDerivatives& out);

/// The value pass both constrained-dynamics derivatives (autodiff here,
/// analytic in analytic_derivatives.h) start from: checks the arguments
/// (errors name `where`), runs constrainedForwardDynamics and stores v̇, λ and
/// the rank in `out`. Leaves ws.d with the kinematics at (q, v) and H, and
/// ws.factors with the factorisation of H, J and its independent rows.
void constrainedDynamicsValues(const char* where, const Model& model, DerivativeWorkspace& ws,
                               const ConstraintSet& set, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& u, ConstrainedDynamicsDerivatives& out);

}  // namespace dircon::multibody
