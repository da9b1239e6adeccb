#pragma once
// The reference's inelastic impact map (paper eq. 16), for the hybrid
// convergence experiment and the open-loop check of plans: at x⁻ = (q, v⁻),
// onto the constraint set `set` active after the impact,
//   H(q)(v⁺ − v⁻) = J(q)ᵀΛ,   J(q) v⁺ = 0,   q⁺ = q⁻,
// solved on the independent rows of J (reference::heldRows, the rows the
// IDA stepper holds) through the KKT solve of reference::solveHeld; Λ is the
// least-norm impulse over all d rows of the set.
#include <Eigen/Core>

#include "multibody/constraints.h"
#include "multibody/model.h"

namespace dircon::reference {

struct ImpactResult {
  Eigen::VectorXd x_plus;   ///< (q⁻, v⁺), 2 nq
  Eigen::VectorXd impulse;  ///< Λ, d rows of `set`
};

/// Throws ArgumentError if x_minus does not have 2 nq entries.
ImpactResult impactMap(const multibody::Model& model, const multibody::ConstraintSet& set,
                       const Eigen::VectorXd& x_minus);

}  // namespace dircon::reference
