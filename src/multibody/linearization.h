#pragma once
// Linearisation of the constrained dynamics about a point of a plan, for the
// equality-constrained LQR (paper §III-B, eqs. 18, 23), with the constraint
// rows pinned per mode.
//
// State x = (q, v) (2n), input u (m). The constrained dynamics (eqs. 2, 5)
//   q̇ = v,   H v̇ + C = B u + Jᵀλ,   J v̇ + J̇v = 0
// linearised about (q₀, v₀, u₀):
//   A = [0, I; ∂v̇/∂q, ∂v̇/∂v] (2n x 2n),   B = [0; ∂v̇/∂u] (2n x m),
// with the derivatives of constrainedForwardDynamicsDerivativesAnalytic
// (v̇ is unique at constant rank, so A and B do not depend on which
// independent rows are chosen).
//
// The manifold φ = 0, ψ = J v = 0 linearised (eq. 23), on the r pinned
// independent rows J_r of J (d x n, often rank-deficient):
//   F = [J_r, 0; ∂(J_r v)/∂q, J_r]  (2r x 2n),
// full row rank 2r because J_r is (block triangular). ∂(J v)/∂q at fixed v
// (d x n) is the block the paper writes dJ/dt: the rows of J are gradients
// of φ and q̇ = v, so ∂(J v)/∂q = J̇ as a matrix. The rows are chosen once
// per mode (pinIndependentRows), never per call: re-picking them where the
// pivot order changes along a plan would make F(t), and the null-space basis
// P(t) integrated from it, jump.
#include <vector>

#include "multibody/derivatives.h"

namespace dircon::multibody {

/// The independent rows of a mode's constraint set, chosen once.
struct PinnedRows {
  std::vector<int> rows;  ///< r indices into the d rows of φ, ascending
  int d = 0;              ///< constraintRows(set)
  int rank() const { return static_cast<int>(rows.size()); }
};

/// independentRows (kkt.h) of J(q_nominal). Throws ArgumentError naming
/// 'q_nominal' for a wrong size or a non-finite entry, or if a non-empty set
/// has rank 0 there.
PinnedRows pinIndependentRows(const Model& model, const ConstraintSet& set, const Eigen::VectorXd& q_nominal);

struct ConstrainedLinearization {
  Eigen::VectorXd vdot;    ///< n
  Eigen::VectorXd lambda;  ///< d, least-norm
  Eigen::MatrixXd A;       ///< 2n x 2n
  Eigen::MatrixXd B;       ///< 2n x m
  Eigen::MatrixXd J;       ///< d x n, every row
  Eigen::MatrixXd dJv_dq;  ///< d x n, ∂(J v)/∂q at fixed v, every row
  Eigen::MatrixXd F;       ///< 2r x 2n, eq. (23) on the pinned rows
};

/// F of eq. (23) on the pinned rows at (q, v) (2r x 2n); also J and ∂(J v)/∂q
/// of every row if the pointers are non-null. Throws ArgumentError for wrong
/// sizes or non-finite q, v, or if `pinned` is not of this set (d differs).
void manifoldLinearization(const Model& model, Data<double>& data, const ConstraintSet& set,
                           const PinnedRows& pinned, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           Eigen::MatrixXd& F, Eigen::MatrixXd* J = nullptr, Eigen::MatrixXd* dJv_dq = nullptr);

/// A, B, F, J, ∂(J v)/∂q at (q, v, u). Throws ArgumentError as above, and if
/// the rank of J at q differs from the pinned rank (the mode's rank changed:
/// the pinned rows no longer span the constraints).
void linearizeConstrainedDynamics(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                  const PinnedRows& pinned, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& u, ConstrainedLinearization& out);

}  // namespace dircon::multibody
