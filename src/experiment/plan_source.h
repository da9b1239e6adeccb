#pragma once
// Where a stored plan's robot and terrain come from, for the commands that
// read a trajectory file without re-solving (`dircon audit`, `dircon
// kinematics`): the robot the file names on the search path, a
// trajectory_optimization config given on the command line, and the terrain
// the plan was made on.
#include <filesystem>
#include <string>
#include <vector>

#include "experiment/trajectory_config.h"
#include "multibody/terrain.h"

namespace dircon::experiment {

// loadTrajectoryProblem(config, tier, robots): trajectory_config.h.

/// The model file of the robot a trajectory file names (robot.name), on the
/// search path; InputError naming the file and the key.
std::string modelFileOfTrajectory(const std::filesystem::path& file, const std::vector<std::string>& robots);

struct PlanTerrain {
  multibody::Terrain terrain;
  std::string source;  ///< where it came from, in words
};

/// The terrain of a stored plan, first found of: the trajectory file's
/// `terrain`; the terrain of `config_problem` (a --config); for a file
/// written before the terrain was stored, the config that made it, named by
/// provenance.json beside it (its config_text at its tier, read by the
/// config loader, for a trajectory_optimization run); flat ground at z = 0
/// (every other experiment's plans land on z = 0: box_drop's and the
/// convergence experiment's hybrid systems), with `source` saying which.
/// InputError naming the file and key for a malformed terrain or provenance.
PlanTerrain planTerrain(const std::filesystem::path& trajectory, const TrajectoryProblem* config_problem,
                        const std::vector<std::string>& robots);

}  // namespace dircon::experiment
