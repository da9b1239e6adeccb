#pragma once
// Hessian blocks of the collocation defects (collocation_defect.h) by the
// chain rule through the Hermite–Simpson interpolation, from second
// derivatives of the dynamics at each point in the point's own variables
// only (issue 21). The nested AD of AutoDiffTerm::hessian carries the
// segment's 2K + 2d + 1 directions (K = 2n + m + d) through all three f̄ of a
// segment; here each point's map is differentiated twice in its own K (knot)
// or K + d (collocation point) variables, and the interpolation, which is
// affine in (x_k, ẋ_k, x_{k+1}, ẋ_{k+1}) for a fixed h, is composed
// analytically. Design and the derivation: README.md beside this file
// ("Per-point second derivatives").
#include <Eigen/Core>

#include "transcription/collocation_defect.h"
#include "transcription/quadrature.h"
#include "transcription/workspace.h"

namespace dircon::transcription {

/// H = Σ_r c_r ∇²f̄_r(q, v, u, λ) (K x K) at z_knot = (q, v, u, λ), by
/// forward-over-forward AD of f̄ alone; the (u, λ) x (u, λ) block, where f̄ is
/// affine, is not differentiated (it is 0).
void knotDynamicsHessian(const multibody::Model& model, const multibody::ConstraintSet& set, const Workspace& ws,
                         const Eigen::VectorXd& z_knot, const Eigen::VectorXd& c, Eigen::MatrixXd& H);

/// H = ∇²M (K + d x K + d) of the collocation point's
///   M(q, v, u, λ̄, γ̄) = w_fᵀ f̄(q, v, u, λ̄) + w_Jᵀ J(q)ᵀ γ̄
/// at y = (q, v, u, λ̄, γ̄); without γ̄ (y of size K), M = w_fᵀ f̄ and w_J is unused.
void midpointDynamicsHessian(const multibody::Model& model, const multibody::ConstraintSet& set, const Workspace& ws,
                             const Eigen::VectorXd& y, const Eigen::VectorXd& w_f, const Eigen::VectorXd& w_J,
                             Eigen::MatrixXd& H);

/// Σ_r w_r ∇²ḡ_r of a collocation defect on its full slack layout (z = x_k,
/// u_k, λ_k, x_{k+1}, u_{k+1}, λ_{k+1}, λ̄ (d), γ̄ (d, DIRCON), h if h_col ≥ 0;
/// `h` is the step when it is fixed).
void collocationDefectHessian(const multibody::Model& model, const multibody::ConstraintSet& set, const Workspace& ws,
                              DefectKind kind, const Eigen::VectorXd& z, double h, int h_col,
                              const Eigen::VectorXd& w, Eigen::MatrixXd& H);

/// ∇²c of the acceleration cost (costs.h) c = s h (w0 |a0|² + wc |a_c|² + w1 |a1|²),
/// a_c = 3/(2h)(v1 − v0) − ¼(a0 + a1), a_i = f̄(z_i), on z = (z0, z1 [, h at
/// h_col]); s is the cost's weight times the Lagrangian's.
void accelerationCostHessian(const multibody::Model& model, const multibody::ConstraintSet& set, const Workspace& ws,
                             double s, const Quadrature& rule, const Eigen::VectorXd& z, double h, int h_col,
                             Eigen::MatrixXd& H);

/// Σ_r ω_r ∇²v_c,r of the midpoint velocity (collocation_guards.h)
/// v_c = ½(v0 + v1) + h/8 (a0 − a1) on z = (z0, z1 [, h at h_col]), ω (n)
/// the row weights scattered onto the coordinates.
void midpointVelocityHessian(const multibody::Model& model, const multibody::ConstraintSet& set, const Workspace& ws,
                             const Eigen::VectorXd& omega, const Eigen::VectorXd& z, double h, int h_col,
                             Eigen::MatrixXd& H);

}  // namespace dircon::transcription
