#pragma once
// `dircon kinematics <trajectory.json> --out FILE`: the stored plan, its
// robot (robot.name on the search path, or the --config's) and its terrain
// (experiment/plan_source.h) through trajectory::planKinematics, written as
// one JSON file for paper_figures/ (format: src/trajectory/README.md, "Plan
// kinematics").
#include <iosfwd>

#include "experiment/cli.h"

namespace dircon::experiment {

/// Writes the export atomically (nothing half-written); returns 0. Bad input
/// (the file, the robot, the config, --samples beyond the budget) throws
/// InputError or ArgumentError naming it before anything is written.
int kinematicsCommand(const KinematicsCliRequest& r, std::ostream& out);

}  // namespace dircon::experiment
