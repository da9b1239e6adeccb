#pragma once
// f̄ (eq. 2) at the two knots of one segment, from the segment's local
// variables z = (q0, v0, u0, λ0, q1, v1, u1, λ1 [, h]), each knot
// K = 2n + m + d long: shared by the terms that need both knots'
// accelerations (the acceleration cost, the midpoint-velocity guard).
#include <memory>
#include <utility>

#include "transcription/fast_jacobians.h"
#include "nlp/term.h"
#include "transcription/workspace.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

template <class S, class DataT>
std::pair<multibody::VecX<S>, multibody::VecX<S>> segmentKnotAccelerations(const multibody::Model& model,
                                                                           DataT& data,
                                                                           const multibody::ConstraintSet& set,
                                                                           const multibody::VecX<S>& z, int d) {
  const int n = model.nq(), m = model.nu(), K = 2 * n + m + d;
  multibody::VecX<S> a0 = multibody::forwardDynamics(model, data, set, z.head(n), z.segment(n, n),
                                                     z.segment(2 * n, m), z.segment(2 * n + m, d));
  multibody::VecX<S> a1 = multibody::forwardDynamics(model, data, set, z.segment(K, n), z.segment(K + n, n),
                                                     z.segment(K + 2 * n, m), z.segment(K + 2 * n + m, d));
  return {std::move(a0), std::move(a1)};
}

/// The base of the terms on one segment's two knots that need both knots'
/// f̄: the acceleration cost (costs.h) and the midpoint-velocity guard
/// (collocation_guards.h). Local variables: x_k (2n), u_k (m), λ_k (d),
/// x_{k+1}, u_{k+1}, λ_{k+1} [, h]. `knot_cache` may be shared by the terms
/// of one mode (fast_jacobians.h).
template <class Derived>
class SegmentKnotTerm : public nlp::AutoDiffTerm<Derived> {
 public:
  int knotVars() const { return 2 * model_.nq() + model_.nu() + d_; }
  int vars() const override { return 2 * knotVars() + (free_h_ ? 1 : 0); }

 protected:
  SegmentKnotTerm(const multibody::Model& model, const multibody::ConstraintSet& set, bool free_h, double h,
                  std::shared_ptr<KnotDynamicsCache> knot_cache)
      : model_(model), set_(set), free_h_(free_h), h_(h), ws_(model),
        knots_(knot_cache ? std::move(knot_cache) : std::make_shared<KnotDynamicsCache>()),
        d_(multibody::constraintRows(model, set)) {}
  /// The segment's h: its last local variable if free.
  template <class S>
  S step(const multibody::VecX<S>& z) const {
    return free_h_ ? S(z(2 * knotVars())) : S(h_);
  }
  /// f̄ at both knots, for eval<S>.
  template <class S>
  std::pair<multibody::VecX<S>, multibody::VecX<S>> knotAccelerations(const multibody::VecX<S>& z) const {
    return segmentKnotAccelerations(model_, ws_.get<S>(), set_, z, d_);
  }
  /// Both knots' f̄ and ∂f̄ from the cache, for evaluate().
  std::pair<const KnotDynamics&, const KnotDynamics&> cachedKnots(const Eigen::VectorXd& z) const {
    const int K = knotVars();
    const KnotDynamics& k0 = knots_->get(model_, ws_.deriv, set_, z.head(K));
    const KnotDynamics& k1 = knots_->get(model_, ws_.deriv, set_, z.segment(K, K));
    return {k0, k1};
  }

  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  bool free_h_;
  double h_;
  Workspace ws_;
  std::shared_ptr<KnotDynamicsCache> knots_;
  int d_;
};

}  // namespace dircon::transcription
