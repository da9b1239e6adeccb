#pragma once
// The paper's problems as users run them: the configs in experiments/, parsed
// as `dircon run` parses them (experiment::loadTrajectoryProblem).
#include <string>

#include "experiment/trajectory_config.h"

namespace dircon::testing {

/// experiments/<name>.yaml at `tier`.
inline experiment::TrajectoryProblem paperProblem(const std::string& name, const std::string& tier = "quick") {
  return experiment::loadTrajectoryProblem(std::string(DIRCON_SOURCE_DIR) + "/experiments/" + name + ".yaml", tier);
}

/// The planar walk of experiments/planar_biped_walk.yaml, quick tier.
inline experiment::TrajectoryProblem planarWalk() { return paperProblem("planar_biped_walk"); }

}  // namespace dircon::testing
