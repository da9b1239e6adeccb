#pragma once
// The paper's initial guess (§V: "seeded with a constant nominal pose for the
// states and white noise for the inputs").
#include <cstdint>
#include <iosfwd>

#include "transcription/transcription.h"
#include "trajectory/trajectory.h"

namespace dircon::transcription {

/// Sets the initial guess of every mode: x_k = (q_nom, 0) at every knot
/// (q_nom: the mode's q_nominal, else the home pose, inside the joint limits),
/// u_k ~ N(0, input_sigma²) per input, independently (white noise), clipped
/// to the variable bounds, drawn from std::mt19937_64(seed) with the portable
/// normal of common/random.h (the same numbers everywhere); forces, γ̄ and
/// impulses at 0. Pinned variables (fixState, fixInput) keep their values.
/// Writes "initial guess seed <seed>" to `log` unless it is null. Throws
/// ArgumentError if input_sigma is negative or not finite.
void seedNominalGuess(Transcription& tr, std::uint64_t seed, double input_sigma, std::ostream* log);

/// seedNominalGuess, then the states replaced by a key-frame guess through
/// the nominal poses: mode j's nominal pose is the key frame at its start
/// (its touchdowns touch there) and mode j+1's at its end (the last mode
/// holds its own), joined by a smoothstep in time,
///   q_k = q_j + s(τ_k) (q_{j+1} − q_j),  v_k = s'(τ_k) (q_{j+1} − q_j) / T_j,
///   τ_k = k / (K_j − 1),  s(τ) = 3τ² − 2τ³,  T_j = (K_j − 1) h_j (h's guess),
/// so the guess is at rest at every key frame and its velocities are the
/// derivative of its positions. Clipped to the bounds; pinned variables
/// (e.g. a fixed first state) keep their values.
void seedKeyframeGuess(Transcription& tr, std::uint64_t seed, double input_sigma, std::ostream* log);

/// Seeds `tr` from another plan of the same mode sequence (e.g. DIRCON's
/// solution as the start of a backward-Euler solve of the same gait): mode j
/// of `tr` gets mode j of `plan`, sampled at K_j equally spaced knots over
/// the plan's span of that mode,
///   x_k = x_plan(t_k), u_k = u_plan(t_k) + w_k, λ_k = λ_plan(t_k),
///   t_k = t_start,j + k (t_end,j − t_start,j)/(K_j − 1),
/// a free time step h_j = (t_end,j − t_start,j)/(K_j − 1), each anchor at
/// the plan's contact position of the first knot of its mode, each impulse
/// Λ of the plan, λ̄ from λ_k (setForceGuess), γ̄ = 0; w_k ~ N(0,
/// input_sigma²) per input, drawn from std::mt19937_64(seed) as in
/// seedNominalGuess (input_sigma = 0: the plan itself). Every value is
/// clipped to its bounds; pinned variables keep their values. The plan's
/// own knots need not coincide with those of `tr` (it is sampled), but its
/// modes must be those of `tr`: ArgumentError naming the mode if their
/// count, names or contact sets (force rows) differ, or the plan is of
/// another robot (Trajectory::checkModel).
void seedFromPlan(Transcription& tr, const trajectory::Trajectory& plan, std::uint64_t seed, double input_sigma,
                  std::ostream* log);

}  // namespace dircon::transcription
