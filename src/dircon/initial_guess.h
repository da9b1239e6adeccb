#pragma once
// The paper's initial guess (§V: "seeded with a constant nominal pose for the
// states and white noise for the inputs").
#include <cstdint>
#include <iosfwd>

#include "dircon/transcription.h"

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

}  // namespace dircon::transcription
