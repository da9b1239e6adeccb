#pragma once
// The `refinement:` key of the trajectory-optimisation config (issue 18;
// experiments/README.md), kept apart from trajectory_config.cpp:
//
//   refinement:           error-driven mesh refinement with continuation
//     position_tol: 1e-3  [m|rad]      largest per-segment estimate of a mode
//     velocity_tol: 1e-2  [m/s|rad/s]  (transcription/mesh_refinement.h)
//     max_rounds: 3       refinement rounds after the coarse solve (1 .. kMaxRefinementRounds)
//     max_knots: 121      K of any mode at most: >= every mode's `knots`, and every
//                         mode at max_knots within the size budget (trajectory_size.h)
//
// Absent: no refinement (one solve per sub-run, as before). Every key is
// required when `refinement` is given; allowed in tiers like any other key.
#include <optional>

#include "transcription/mesh_refinement.h"
#include "experiment/config.h"

namespace dircon::experiment {

struct TrajectoryProblem;

/// Refinement rounds after the coarse solve, at most: each is a full solve,
/// and the smallest growth (1.5x the segments) reaches 58x the coarse mesh in 10.
inline constexpr int kMaxRefinementRounds = 10;

/// The schema entry of `refinement`.
ParamSpec refinementParamSpec();

/// `refinement:` of `cfg` (none if absent), checked against the modes and the
/// size budget of `p` (p.modes and p.model parsed); InputError naming the key.
std::optional<transcription::RefinementOptions> parseRefinement(const Config& cfg, const TrajectoryProblem& p);

}  // namespace dircon::experiment
