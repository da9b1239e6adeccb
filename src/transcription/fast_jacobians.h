#pragma once
// Chain-rule building blocks for the analytic Jacobians of the dynamics terms
// (collocation defects, acceleration / velocity / position constraints,
// acceleration cost). They replace one forward-mode AD pass over all of a
// term's local variables (2(2n+m+d)+2d+1 directions for a DIRCON segment) by,
// at each point where f̄ is needed, the analytic rigid-body derivatives of
// multibody/analytic_derivatives.h fused with the kinematic quantities the
// terms need (J̇v + J a, J v, J(q)ᵀγ); the per-knot results are shared between
// terms through a cache.
// They are composed through the Hermite–Simpson interpolation (eqs. 6, 8).
// The templated eval<S>() of each term stays the reference for the values and
// for the AD Jacobian (AutoDiffTerm::evaluateAutodiff; tests/transcription/
// test_fast_jacobians.cpp compares the two to 1e-9).
#include <algorithm>
#include <list>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "multibody/analytic_derivatives.h"
#include "multibody/derivatives.h"

namespace dircon::transcription {

/// Everything the dynamics terms need at one point (q, v, u, λ): f̄ (eq. 2),
/// ∂f̄/∂(q, v, u, λ), J, ∂(J̇v + J a)/∂(q, v) at fixed a = f̄ (eq. 5),
/// ∂(J v)/∂q (eq. 4) and ∂(J(q)ᵀγ)/∂q, from the analytic recursive
/// derivatives of multibody/analytic_derivatives.h (one factorisation of H;
/// implicit differentiation of H f̄ + C − Bu − Jᵀλ = 0).
/// (The acceleration residual's Jacobian from these blocks:
/// accelerationResidualJacobian, manifold_constraints.h.)
struct KnotDynamics : multibody::DynamicsPointDerivatives {};

/// KnotDynamics at z_knot = (q, v, u, λ); `gamma` (d) may be null. Without
/// `rates`, dalpha_dx and dpsi_dq are left empty (0 rows), which saves the
/// AD of J̇v where only f̄ (and Jᵀγ) are needed.
void knotDynamics(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                  const multibody::ConstraintSet& set, const Eigen::Ref<const Eigen::VectorXd>& z_knot,
                  const Eigen::VectorXd* gamma, bool rates, KnotDynamics& out);

/// KnotDynamics (without γ) remembered by the exact knot variable values, so
/// that the terms sharing a knot (the two defects around it, its acceleration
/// constraint and cost, its velocity constraint) compute them once per sweep.
/// Any change of a value is a miss (no tolerance). Least recently used is
/// evicted, so the entry returned by one get() stays valid across the next.
///
/// Look-ups are O(1) in the capacity (a hash of the key's bytes, then an
/// exact comparison), so a sweep over N knots costs O(N), not O(N²): the
/// transcription sizes the cache to hold every knot of a mode.
class KnotDynamicsCache {
 public:
  /// `prefix_size` is the length of the prefixes findByPrefix() is asked
  /// for (2n: the state x = (q, v)); other lengths fall back to a scan.
  explicit KnotDynamicsCache(int capacity = 2, int prefix_size = -1);
  const KnotDynamics& get(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                          const multibody::ConstraintSet& set, const Eigen::Ref<const Eigen::VectorXd>& z_knot);
  /// An entry whose knot variables start with `prefix` (e.g. x = (q, v)), or null.
  const KnotDynamics* findByPrefix(const Eigen::Ref<const Eigen::VectorXd>& prefix);

 private:
  struct Slot {
    Eigen::VectorXd key;
    KnotDynamics value;
    bool used = false;
    std::size_t key_hash = 0, prefix_hash = 0;  ///< hashOf(key), hashOf(key.head(prefix_size_))
    std::list<int>::iterator lru;  ///< position in lru_ (front: most recent)
  };
  bool hasPrefix(Eigen::Index key_size) const { return prefix_size_ >= 0 && key_size >= prefix_size_; }
  static std::size_t hashOf(const Eigen::Ref<const Eigen::VectorXd>& v);
  void touch(int slot);
  void forget(int slot);

  std::vector<Slot> slots_;
  std::list<int> lru_;  ///< slot indices, most recently used first
  std::unordered_multimap<std::size_t, int> by_key_, by_prefix_;
  int prefix_size_;
};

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
  KnotDynamics mid;                           ///< everything at the collocation point
};

/// `h_col` is the column of h in z, or −1 for a fixed step `h`; `gamma`
/// (the DIRCON velocity correction γ̄, may be null) is passed to the
/// midpoint KnotDynamics, computed with `rates` (see knotDynamics).
void hermiteSegmentJacobian(const multibody::Model& model, multibody::DerivativeWorkspace& ws,
                            const multibody::ConstraintSet& set, KnotDynamicsCache& cache, const Eigen::VectorXd& z,
                            double h, int h_col, const Eigen::VectorXd* gamma, bool rates,
                            HermiteSegmentJacobian& out);

}  // namespace dircon::transcription
