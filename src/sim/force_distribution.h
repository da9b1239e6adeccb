#pragma once
// The choice among the contact forces of a redundant set (src/sim/README.md).
//
// With rank-deficient held rows (four corners of a flat foot: 12 rows of
// rank 6), the forces Λ on the held rows are fixed only up to the null space
// of Wᵀ: every Λ = Λ₀ + N z (N an orthonormal basis of null(Wᵀ)) gives the
// same generalized force Wᵀ Λ, hence the same motion. integration::solveHeld
// returns the least-norm Λ₀ (Λ₀ ⊥ null(Wᵀ)), which may put a lightly loaded
// corner outside its cone (or pull) although another distribution with the
// same net wrench has every corner inside. The simulator's forces are
//   Λ₀                      if every sticking contact is in its cone and no
//                           sliding contact pulls (tolerance tol), else
//   Λ₀ + N z*,  z* = argmin ‖z‖² (= the least-norm admissible Λ) subject to
//     λ_n ≥ 0 (sticking and sliding contacts) and, for a sticking contact,
//     the friction polygon of kFrictionFacets facets inscribed in the cone:
//     d_kᵀ λ_t ≤ μ cos(π / K) λ_n, d_k = (cos 2πk/K, sin 2πk/K) (planar: ±x,
//     |λ_x| ≤ μ λ_n exactly),
//   solved by the dense QP of src/qp (strictly convex: the choice is unique
//   and deterministic). If that QP has no solution Λ₀ is returned and the
//   caller's cone test fails as before (a slip or lift-off is then real, up
//   to the polygon's 1 - cos(π/K) = 1.9 % under-approximation of the cone).
#include <Eigen/Core>

#include "integration/ida_stepper.h"
#include "multibody/data.h"
#include "multibody/model.h"

namespace dircon::sim {

constexpr int kFrictionFacets = 16;

/// The forces λ (the set's d rows, as integration::modeDynamics and
/// integration::fullForces give them) of `mode` chosen as above. Needs
/// multibody::forwardKinematics at the configuration of λ in `data`.
Eigen::VectorXd admissibleForces(const multibody::Model& model, multibody::Data<double>& data,
                                 const integration::StepperMode& mode, double mu, const Eigen::VectorXd& lambda,
                                 double tol);

}  // namespace dircon::sim
