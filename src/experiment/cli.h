#pragma once
// The `dircon` command line (see usage()).
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "experiment/registry.h"
#include "trajectory/plan_kinematics.h"

namespace dircon::experiment {

std::string usage();

/// `dircon audit <trajectory.json>`: implemented above this library (by the
/// trajectory-optimisation experiment, experiment/plan_audit.h), which
/// registers it at static initialisation.
struct AuditRequest {
  std::string trajectory;             ///< the trajectory file
  std::optional<std::string> config;  ///< a trajectory_optimization config
  std::string tier = "quick";         ///< of the config
  std::vector<std::string> robots;    ///< --robots directories
  std::optional<int> samples;         ///< samples_per_segment override
};
using AuditHandler = int (*)(const AuditRequest&, std::ostream& out);
/// Sets the handler; returns true (for a static initialiser).
bool registerAuditHandler(AuditHandler handler);

/// `dircon kinematics <trajectory.json>`: what the figures draw
/// (trajectory/plan_kinematics.h), implemented and registered as the audit is
/// (experiment/kinematics_command.h).
struct KinematicsCliRequest {
  AuditRequest plan;        ///< the trajectory, --config, --tier, --robots (samples unused)
  int samples_per_mode = trajectory::kDefaultKinematicsSamplesPerMode;
  std::string out;          ///< the JSON file to write
};
using KinematicsHandler = int (*)(const KinematicsCliRequest&, std::ostream& out);
bool registerKinematicsHandler(KinematicsHandler handler);

/// Runs one command; `args` excludes the program name. Returns the exit
/// status: 0 success, 1 failed check / failed run / bad input, 2 usage error.
int runCli(const std::vector<std::string>& args, const Registry& registry, std::ostream& out, std::ostream& err);

}  // namespace dircon::experiment
