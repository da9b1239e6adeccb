#pragma once
// Chain-rule building blocks for the analytic Jacobians of the dynamics terms
// (collocation defects, acceleration constraints, acceleration cost). They
// replace one forward-mode AD pass over all of a term's local variables by
//   * multibody::forwardDynamicsDerivatives at each point where f̄ is needed
//     (∂f̄/∂u = H⁻¹B, ∂f̄/∂λ = H⁻¹Jᵀ, ∂f̄/∂(q,v) = −H⁻¹ ∂ID/∂(q,v) by
//     implicit differentiation), and
//   * small AD passes over q or (q, v) only for the kinematic quantities
//     J(q)ᵀγ and J̇v + J a + 2a ψ + a² φ,
// composed through the Hermite–Simpson interpolation (paper eqs. 6, 8).
// The templated eval<S>() of each term stays the reference for the values and
// for the AD Jacobian (AutoDiffTerm::evaluateAutodiff).
#include <Eigen/Core>

#include "multibody/derivatives.h"

namespace dircon::transcription {

/// f̄ at one knot and D = ∂f̄/∂(q, v, u, λ) (nv x (2n + m + d)), columns in
/// the knot-variable order of the transcription.
struct KnotDynamics {
  Eigen::VectorXd vdot;  ///< nv
  Eigen::MatrixXd D;     ///< nv x (2n + m + d)
};

/// KnotDynamics at z_knot = (q, v, u, λ).
void knotDynamics(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                  const multibody::ConstraintSet& set, const Eigen::Ref<const Eigen::VectorXd>& z_knot,
                  KnotDynamics& out);

/// Remembers the last two knots by their exact variable values: consecutive
/// defect bindings share knot k+1 / k, so each knot's f̄ derivatives are
/// computed once per sweep. Any change of a value is a miss (no tolerance).
/// Least recently used is evicted, so the entry returned by one get() stays
/// valid across the next get().
class KnotDynamicsCache {
 public:
  const KnotDynamics& get(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                          const multibody::ConstraintSet& set, const Eigen::Ref<const Eigen::VectorXd>& z_knot);

 private:
  struct Slot {
    Eigen::VectorXd key;
    KnotDynamics value;
    bool valid = false;
  };
  Slot slots_[2];
  int next_ = 0;
};

/// G = ∂(J(q)ᵀγ)/∂q (nv x nq) at fixed γ (d), one AD pass over q; also J(q) (d x nv).
void jacobianTransposeProductDerivative(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                                        const multibody::ConstraintSet& set, const Eigen::VectorXd& q,
                                        const Eigen::VectorXd& gamma, Eigen::MatrixXd& G, Eigen::MatrixXd& J);

/// The constraint-acceleration residual at fixed a = v̇ (all d rows),
///   r(q, v) = J̇v + J a + 2α J v + α² φ   (eq. 5, Baumgarte-stabilised if α > 0),
/// its derivative R = ∂r/∂(q, v) (d x 2n) from one AD pass over (q, v), and J(q).
void accelerationResidualDerivative(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                                    const multibody::ConstraintSet& set, const Eigen::VectorXd& q,
                                    const Eigen::VectorXd& v, const Eigen::VectorXd& a, double alpha,
                                    Eigen::MatrixXd& R, Eigen::MatrixXd& J);

/// The Hermite–Simpson segment of collocation_defect.h and its derivatives
/// with respect to the segment's local variables z (nz columns: x_k, u_k, λ_k,
/// x_{k+1}, u_{k+1}, λ_{k+1}, then slack, then h if free):
///   ẋ_i = [v_i; f̄_i],  ∂ẋ_i/∂(x_i,u_i,λ_i) = [0 I 0 0; D_i]
///   x_c = ½(x_k + x_{k+1}) + h/8 (ẋ_k − ẋ_{k+1}),  ∂x_c/∂h = (ẋ_k − ẋ_{k+1})/8
///   ẋ_s = 3/(2h)(x_{k+1} − x_k) − ¼(ẋ_k + ẋ_{k+1}),  ∂ẋ_s/∂h = −3/(2h²)(x_{k+1} − x_k)
///   u_c = ½(u_k + u_{k+1})
/// and the midpoint dynamics f̄_c = f̄(x_c, u_c, λ̄) with λ̄ at column 2K:
///   ∂f̄_c/∂z = D_c,x ∂x_c/∂z + D_c,u ∂u_c/∂z + D_c,λ ∂λ̄/∂z.
struct HermiteSegmentJacobian {
  Eigen::VectorXd x_c, xdot_s, u_c, fbar_c;  ///< 2n, 2n, m, n
  Eigen::MatrixXd dx_c, dxdot_s, dfbar_c;    ///< 2n x nz, 2n x nz, n x nz
  KnotDynamics mid;                           ///< f̄ and D at the collocation point
};

/// `h_col` is the column of h in z, or −1 for a fixed step `h`.
void hermiteSegmentJacobian(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                            const multibody::ConstraintSet& set, KnotDynamicsCache& cache, const Eigen::VectorXd& z,
                            double h, int h_col, HermiteSegmentJacobian& out);

}  // namespace dircon::transcription
