#pragma once
// A transcription's decision vector as a plan (trajectory/trajectory.h), for
// the reference replay, the figures and the equality-constrained LQR.
#include "transcription/transcription.h"
#include "trajectory/trajectory.h"

namespace dircon::transcription {

/// The plan of z (solved, or a guess) for every mode of `tr`:
///   state: cubic Hermite through the knots x_k with slopes ẋ_k = (v_k,
///     f̄(x_k, u_k, λ_k)) (eq. 2) and, for the Hermite–Simpson methods
///     (DIRCON, naive and Baumgarte HS), through the collocation points
///     (t_k + h/2, x_c, ẋ_s(t_c)) of eq. (8) — the same cubic per segment as
///     the transcription's spline; backward Euler: the knots only;
///   input: first-order hold through u_k;
///   force: λ_k at the knots and the collocation-point force λ̄_k where the
///     method has one (DIRCON, naive and Baumgarte HS), linear between.
///   impulse: Λ of the jump into mode j (Transcription::impulse), empty
///     without an impact.
/// Mode 0 starts at t = 0 and mode j at the end of mode j − 1.
/// Throws ArgumentError unless z has tr's numVariables() entries.
trajectory::Trajectory planTrajectory(const Transcription& tr, const Eigen::VectorXd& z);

}  // namespace dircon::transcription
