#pragma once
// Normal-equation helpers on the independent rows J_r of a constraint
// Jacobian (kkt.h: independentRows), for full row rank J_r: the IDA
// reference's projection onto the manifold and its map from the least-norm
// force to the forces on the integrated rows.
#include <Eigen/Core>

namespace dircon::multibody {

/// x = J_rᵀ (J_r J_rᵀ)⁻¹ e, the least-norm x with J_r x = e, for J_r (r x n)
/// of full row rank, by the normal equations (LDLT): the Gauss-Newton step
/// back onto φ_r = φ_r0, or the velocity change that restores J_r v = 0.
/// (leastNormSolution of kkt.h covers any rank.) Throws ArgumentError if e
/// has not r rows.
Eigen::VectorXd leastNormStep(const Eigen::MatrixXd& Jr, const Eigen::VectorXd& e);

/// T = J J_rᵀ (J_r J_rᵀ)⁻¹ (d x r) with J = T J_r, for the r independent
/// rows J_r of J (d x n), by LDLT; T is the identity on those rows up to
/// round-off. λ_r = Tᵀλ is the force on the rows J_r with J_rᵀλ_r = Jᵀλ.
/// Throws ArgumentError if J_r has not J's columns.
Eigen::MatrixXd rowDependence(const Eigen::MatrixXd& J, const Eigen::MatrixXd& Jr);

}  // namespace dircon::multibody
