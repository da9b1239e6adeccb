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

/// Adds x_0 of the first mode = M x_end of the last mode, every row except
/// the position rows of `forward_coordinates` (e.g. {"base_x"}); a
/// LinearTerm labelled "periodicity", recorded in the transcription
/// (Transcription::periodicity) for the post-solve check (manifold_check.h:
/// every row within 1e-6, else SolverStatus::kNotPeriodic).
///
/// When the contact sets at the ends mirror each other (a walking cycle
/// from double support to double support), φ's normal rows and ψ = J v at
/// x_0 follow from periodicity and φ, ψ at x_end (exactly, on flat ground:
/// the mirrored, translated pose of a foot on the ground is on the ground),
/// and imposing both gives 4 + 6 linearly dependent rows on the planar
/// biped. Those rows at x_0 are the ones left out (Problem::keepConstraintRows):
/// kept are the x_0 rows of the equality bindings on x_0, x_end and their
/// contact anchors that stay independent (multibody::independentRowsBeyond,
/// multibody/kkt.h) of all periodicity rows and the end bindings not on x_0,
/// judged at the periodic pair x_end = (q_nominal of the last mode, 0),
/// x_0 = M x_end. The anchor-defining tangential rows stay.
///
/// Leaving out periodicity rows instead (as before, issue 18) is exact only
/// to first order at that pose: the feet-on-ground rows at x_0 have a
/// second solution (the rear leg's other IK branch, foot x free), and a
/// cadence-bounded walk was found on it, every imposed row satisfied, with
/// its end state not the mirror of its start (src/transcription/README.md).
void addPeriodicity(Transcription& tr, const MirrorMap& mirror, const std::vector<std::string>& forward_coordinates);

}  // namespace dircon::transcription
