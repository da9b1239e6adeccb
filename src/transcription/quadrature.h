#pragma once
// The quadrature of the running costs.

namespace dircon::transcription {

/// The running-cost quadrature over one segment [t_k, t_k + h] (paper eqs.
/// 7/9 write h Σ_k ℓ(x_k, u_k); weighting both end knots fully makes the
/// cost first order, so every running cost here uses a consistent rule):
///   Hermite–Simpson transcriptions: Simpson,   h/6 (ℓ_k + 4 ℓ_c + ℓ_{k+1}),
///     with ℓ_c at the collocation point (u_c = ½(u_k + u_{k+1}), the
///     first-order hold; λ̄_k; v̇_s(t_c)): exact for uᵀRu under the
///     first-order hold, fourth order in general, matching Hermite–Simpson.
///   Backward Euler: trapezoid, h/2 (ℓ_k + ℓ_{k+1}), second order.
struct Quadrature {
  double w0 = 1.0 / 6.0, wc = 4.0 / 6.0, w1 = 1.0 / 6.0;  ///< weights of ℓ_k, ℓ_c, ℓ_{k+1}, times h
  static Quadrature simpson() { return {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0}; }
  static Quadrature trapezoid() { return {0.5, 0.0, 0.5}; }
};

}  // namespace dircon::transcription
