#pragma once
// Random start perturbations on a contact mode's constraint manifold (the
// basin sweep of issue 19): a direction δx drawn uniformly on the unit
// sphere of the tangent plane null F(x₀), F = [J 0; J̇ J] of the mode's held
// contacts (paper eq. 23), scaled to the size asked for, then taken back
// onto the manifold: q by Gauss–Newton on φ(q) = φ(q₀) (minimum-norm steps),
// v projected onto null J(q). So the simulator starts on the mode exactly
// (no penetration, no drifting contact) and ‖x − x₀‖ = size to first order.
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "multibody/model.h"

namespace dircon::experiment {

/// Throws ArgumentError naming the argument for size ≤ 0 or not finite, a
/// state of the wrong size, an unknown contact, or a manifold projection
/// that does not converge (to 1e-12 m in 20 iterations).
Eigen::VectorXd perturbOnManifold(const multibody::Model& model, const std::vector<std::string>& contacts,
                                  const Eigen::VectorXd& x0, double size, std::mt19937_64& rng);

}  // namespace dircon::experiment
