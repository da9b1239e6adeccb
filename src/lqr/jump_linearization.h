#pragma once
// The linearised transition between two consecutive modes of a hybrid plan,
// for the jump Riccati update of the equality-constrained TVLQR (paper
// §III-A.2, eqs. 15–16, and the last paragraph of §III-B: "the LQR solution
// from an individual mode can be projected through hybrid transitions using
// a linearization of the instantaneous impact dynamics, via the jump Riccati
// equation").
//
// Transition at t_s from mode j − 1 (active set C⁻; x⁻ = (q⁻, v⁻), the end
// of its state spline; u⁻ its input there) into mode j (set C⁺; x⁺ the start
// of its spline; u⁺). n = nq = nv, state dimension 2n.
//
// Reset map Δ (eqs. 15–16). If C⁺ adds contacts (an impact):
//   q⁺ = q⁻,   H(q⁻)(v⁺ − v⁻) = J⁺(q⁻)ᵀΛ,   J⁺(q⁻) v⁺ = 0
//   ⇒ v⁺ = Π(q⁻) v⁻,   Π = I − H⁻¹J_rᵀ (J_r H⁻¹ J_rᵀ)⁻¹ J_r   (n x n),
// J⁺ the rows of every constraint of mode j (loops, new and old contacts),
// J_r their independent rows. Π is the H-orthogonal projector onto null J⁺:
// it does not depend on which independent rows are taken, and Λ (not unique
// when J⁺ is rank-deficient) is never formed. If C⁺ only releases contacts,
// Δ is the identity (no impulse).
//   Π_x = ∂Δ/∂x⁻ = [I, 0; ∂(Π v⁻)/∂q⁻, Π]   (2n x 2n),
// by forward-mode AD through the project's one impact map
// (multibody::impactMapJacobian, multibody/impact_map.h), which solves the
// KKT system of multibody::solveKkt (H = L Lᵀ, Z = L⁻¹J_rᵀ,
// ZᵀZ = J_r H⁻¹ J_rᵀ).
//
// Guard: the switch happens where g(x, t) = g_s, the level of g at the plan's
// switch (x⁻, t_s):
//   impact:  g = the mean terrain gap (multibody::Terrain, normal +z) of the
//            contacts C⁺ \ C⁻, g(q) = (1/k) Σ (p_z,i(q) − h(p_x,i, p_y,i));
//            g_s ≈ 0 (checked per contact), ∂g/∂x = [(1/k) Σ ∂p_z,i/∂q, 0]
//            (h is piecewise constant), ∂g/∂t = 0. Several contacts touching
//            at once (a flat foot, two box corners) share one impact time,
//            that of their mean gap.
//   release, ReleaseGuard::kNormalForce: g = the mean normal force of the
//            released contacts C⁻ \ C⁺ in mode j − 1's constrained dynamics,
//            λ_n(x, u₀⁻(t)) (least-norm λ), g_s its plan value (0 for a
//            physical lift-off); ∂g/∂x = ∂λ_n/∂x, ∂g/∂t = ∂λ_n/∂u · u̇₀⁻ (the
//            slope of the first-order hold on the mode's last interval).
//   release, ReleaseGuard::kTime: the switch happens at t_s whatever the
//            state; no time sensitivity (Π̄ = Π_x = I).
//
// Time sensitivity (the saltation matrix). A perturbation δ of x⁻ at t_s
// reaches the guard at t_s + δτ, ∇g (δ + f⁻ δτ) + g_t δτ = 0 to first
// order, so δτ = −∇g δ / (∇g f⁻ + g_t). Through Δ there and back to t_s
// along mode j:  δx⁺ = Π_x (δ + f⁻ δτ) − f⁺ δτ = Π̄ δ,
//   Π̄ = Π_x + (f⁺ − Π_x f⁻) ∇g / (∇g f⁻ + g_t)   (2n x 2n),
// with f⁻ = (v⁻, v̇ of mode j − 1 at (x⁻, u⁻)) and f⁺ = (v⁺, v̇ of mode j at
// (x⁺, u⁺)), both the constrained dynamics (eqs. 2, 5) of their mode.
//
// The jump Riccati update (hybrid_tvlqr.h): with S⁺ the post-transition
// cost-to-go matrix at t_s, x̃⁺ᵀS⁺x̃⁺ = x̃⁻ᵀ(Π̄ᵀS⁺Π̄)x̃⁻ + O(|x̃⁻|³), so
//   S⁻ = Π̄ᵀ S⁺ Π̄,   and in mode j − 1's reduced coordinates (y = P⁻x̃,
//   eqs. 19–22) S_y⁻ = P⁻ Π̄ᵀ S⁺ Π̄ P⁻ᵀ.
// S⁺ = P⁺ᵀS_y⁺P⁺ sees only the part of Π̄δ in mode j's tangent plane: the
// first-order post-impact state meets the guard and J⁺v = 0 but not, for
// instance, the planned touchdown point along the ground, to which the
// cost-to-go gives no weight (paper §VI).
#include <string>
#include <vector>

#include "multibody/dynamics.h"
#include "multibody/terrain.h"
#include "trajectory/trajectory.h"

namespace dircon::lqr {

/// The guard of a release (a transition that adds no contact).
enum class ReleaseGuard {
  kNormalForce,  ///< the released contacts' mean normal force reaches its plan value
  kTime,         ///< the switch happens at the planned time (no time sensitivity)
};

struct JumpOptions {
  multibody::Terrain terrain = multibody::Terrain::flat();  ///< the impact guards' terrain
  ReleaseGuard release_guard = ReleaseGuard::kNormalForce;
  /// |gap| [m] each touching contact may have at the plan's impact state;
  /// more means the plan is not of this terrain.
  double guard_tolerance = 1e-6;
  /// max |x⁺ − Δ(x⁻)| allowed, relative to max(1, |x⁻|∞): the plan's jump
  /// must be the impact map (eqs. 15–16) or, for a release, continuous.
  double jump_tolerance = 1e-6;
  /// |∇g f⁻ + g_t| below this (m/s for an impact, N/s for a release) is a
  /// grazing switch: no impact time sensitivity exists. An impact also needs
  /// the contacts to approach (∇g f⁻ < 0).
  double grazing_tolerance = 1e-6;

  /// Throws ArgumentError naming the field (prefixed by `where`) for a
  /// non-finite or non-positive tolerance or a non-finite terrain.
  void check(const char* where) const;
};

enum class TransitionKind {
  kImpact,   ///< C⁺ adds contacts: Δ is the impact map
  kRelease,  ///< C⁺ ⊂ C⁻: Δ is the identity
};

/// The linearised transition from mode `to − 1` into mode `to` (file comment).
struct JumpLinearization {
  int from = 0, to = 1;
  TransitionKind kind = TransitionKind::kImpact;
  bool time_sensitivity = true;       ///< false for ReleaseGuard::kTime
  std::vector<std::string> guard_contacts;  ///< the touching (impact) or released contacts
  double t = 0.0;                     ///< t_s
  Eigen::VectorXd x_minus, x_plus;    ///< the plan's states (2n)
  Eigen::VectorXd u_minus, u_plus;    ///< the plan's inputs (m)
  Eigen::VectorXd f_minus, f_plus;    ///< ẋ of each mode's constrained dynamics (2n)
  Eigen::MatrixXd Pi_x;               ///< ∂Δ/∂x⁻ (2n x 2n)
  Eigen::RowVectorXd guard_gradient;  ///< ∇g = ∂g/∂x (2n); empty without time sensitivity
  double guard_time_derivative = 0.0; ///< g_t
  double guard_rate = 0.0;            ///< ∇g f⁻ + g_t, dg/dt along mode j − 1
  double guard_value = 0.0;           ///< g_s
  Eigen::MatrixXd Pi_bar;             ///< Π̄ (2n x 2n)
  double jump_residual = 0.0;         ///< max |x⁺ − Δ(x⁻)|
};

/// Linearises the transition into mode `to` (1 ≤ to < numModes) of `plan`.
/// Throws ArgumentError naming the argument, the modes and the contacts for:
/// a plan of another robot; `to` out of range; a transition that changes no
/// contact (no guard); an impact whose contacts are off the terrain at x⁻
/// (|gap| > guard_tolerance: a plan for another terrain) or move away from
/// it, or a grazing switch; a model without a world-z constraint axis (no
/// normal row); a plan whose jump is not Δ (jump_tolerance); bad options.
JumpLinearization linearizeJump(const multibody::Model& model, const trajectory::Trajectory& plan, int to,
                                const JumpOptions& options = {});

}  // namespace dircon::lqr
