#pragma once
// Periodic gaits: the state at the start of a cycle equals the mirrored
// state at its end, up to a forward translation (a left step followed by a
// right step is one stride's half, mirrored).
//   q_0,i = s_i q_end,π(i)   for every coordinate except the forward one(s)
//   v_0,i = s_i v_end,π(i)   for every coordinate
// with the mirror map M = (π, s) (multibody/mirror.h): π a permutation of the
// coordinates (which joints swap, left <-> right) and s_i = ±1 (which flip
// sign), an involution.
#include <string>
#include <vector>

#include "transcription/transcription.h"
#include "multibody/mirror.h"

namespace dircon::transcription {

/// The robot's mirror map: multibody/mirror.h, declared in the model file
/// (`mirror:`, Model::mirror) or built in code with MirrorMap::fromNames.
using multibody::MirrorMap;

/// Adds x_0 of the first mode = M x_end of the last mode, except the
/// position rows of `forward_coordinates` (e.g. {"base_x"}); a LinearTerm
/// labelled "periodicity".
///
/// Rows implied by constraints already on the two end states are left out,
/// so that the equality Jacobian keeps full row rank: when the contact sets
/// at the ends mirror each other (a walking cycle from double support to
/// double support), φ's normal rows and ψ = J v at x_0 follow from
/// periodicity and φ, ψ at x_end, and imposing every periodicity row as well
/// gives 4 + 6 linearly dependent rows on the planar biped. Kept: the rows
/// of [I  −M] independent (multibody::independentRowsBeyond, multibody/kkt.h) of the equality
/// bindings on x_0, x_end and their contact anchors only, judged at the
/// periodic pair x_end = (q_nominal of the last mode, 0), x_0 = M x_end.
void addPeriodicity(Transcription& tr, const MirrorMap& mirror, const std::vector<std::string>& forward_coordinates);

}  // namespace dircon::transcription
