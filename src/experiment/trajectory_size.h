#pragma once
// Size budgets of the trajectory-optimisation experiment, checked by
// parseTrajectoryProblem before any transcription is built: `knots: 1e8`,
// `seeds: 1e9` or `facets: 2147483647` are refused naming the key instead
// of ending in std::bad_alloc (experiments/README.md, "Config format").
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "transcription/transcription.h"
#include "multibody/model.h"

namespace dircon::experiment {

struct TrajectoryProblem;

/// Seeds per method: each is a full solve, and the sub-runs' specs and
/// results are held in memory. 10000 is 500 times the largest full tier.
inline constexpr int kMaxSeeds = 10000;
/// Facets N_d of a polyhedral friction cone: the inscribed polyhedron is
/// within 1 − cos(π/N_d) of the cone, 0.12 % at 64 (use `model: cone` for
/// the exact cone).
inline constexpr int kMaxFacets = 64;

/// The mode whose knots make the NLP too large, and why.
struct NlpSizeExcess {
  std::size_t mode = 0;  ///< the mode with the most variables
  std::string what;
};

/// Estimates each mode's NLP variables and Jacobian (dense per-knot blocks
/// over two knots, values and indices) and returns why the problem is too
/// large, if it is: more variables than Ipopt's int index allows, or an
/// estimate above kMaxRunBytes (memory_budget.h) for one sub-run.
std::optional<NlpSizeExcess> nlpSizeExcess(const TrajectoryProblem& p);
/// The same for `modes` of `model` (e.g. every mode at refinement.max_knots).
std::optional<NlpSizeExcess> nlpSizeExcess(const multibody::Model& model, const std::vector<transcription::ModeSpec>& modes);

}  // namespace dircon::experiment
