#include "experiment/kinematics_command.h"

#include <optional>
#include <ostream>

#include "common/text_file.h"
#include "experiment/plan_source.h"
#include "trajectory/model_hash.h"
#include "trajectory/plan_kinematics.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {

int kinematicsCommand(const KinematicsCliRequest& r, std::ostream& out) {
  const AuditRequest& plan_file = r.plan;
  std::optional<TrajectoryProblem> problem;
  if (plan_file.config) problem = loadTrajectoryProblem(*plan_file.config, plan_file.tier, plan_file.robots);
  const std::string model_file =
      problem ? problem->model_file : modelFileOfTrajectory(plan_file.trajectory, plan_file.robots);
  const multibody::Model model = problem ? problem->model : multibody::loadModel(model_file);
  const trajectory::Trajectory plan = trajectory::loadTrajectory(plan_file.trajectory, model_file);
  const PlanTerrain terrain = planTerrain(plan_file.trajectory, problem ? &*problem : nullptr, plan_file.robots);
  trajectory::KinematicsRequest request;
  request.samples_per_mode = r.samples_per_mode;
  request.terrain = terrain.terrain;
  request.terrain_source = terrain.source;
  request.model_sha256 = trajectory::hashModelFiles(model_file).sha256;
  request.trajectory_file = plan_file.trajectory;
  const nlohmann::json doc = trajectory::planKinematics(model, plan, request);
  writeTextFileAtomic(r.out, doc.dump() + "\n", "the kinematics file");
  out << "dircon kinematics: " << doc["samples"]["t"].size() << " samples of " << plan.numModes() << " mode(s) of "
      << plan_file.trajectory << " to " << r.out << "; terrain " << terrain.terrain.describe() << " ("
      << terrain.source << ")\n";
  return 0;
}

}  // namespace dircon::experiment
