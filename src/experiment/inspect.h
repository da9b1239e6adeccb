#pragma once
// `dircon inspect <model.yaml | robot.urdf | robot-dir>`: what a model file
// or a bare URDF loads to (DOF, coordinates with their limits, bodies, total
// mass, contacts, loops and mimic couplings, inertia repairs, every loader
// warning), before anything runs.
#include <iosfwd>
#include <string>

namespace dircon::experiment {

/// Prints the summary of `path` to `out`: a model file (YAML), a robot
/// directory (its model.yaml) or a URDF (*.urdf, loaded with a fixed base
/// and no model-file options). Throws InputError naming the file if it does
/// not load.
void inspectModel(const std::string& path, std::ostream& out);

}  // namespace dircon::experiment
