#pragma once
// f̄ (eq. 2) at the two knots of one segment, from the segment's local
// variables z = (q0, v0, u0, λ0, q1, v1, u1, λ1 [, h]), each knot
// K = 2n + m + d long: shared by the terms that need both knots'
// accelerations (the acceleration cost, the midpoint-velocity guard).
#include <utility>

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

}  // namespace dircon::transcription
