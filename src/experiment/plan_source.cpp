#include "experiment/plan_source.h"

#include "common/error.h"
#include "common/json_file.h"
#include "experiment/runner.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {

const std::string* stringKey(const nlohmann::json& doc, const char* key) {
  return doc.is_object() && doc.contains(key) && doc[key].is_string() ? doc[key].get_ptr<const std::string*>()
                                                                       : nullptr;
}

/// The terrain of the run that wrote a trajectory file written before the
/// terrain was stored: its provenance.json's config, read as `dircon run` read it.
PlanTerrain terrainOfProvenance(const fs::path& trajectory, const std::vector<std::string>& robots) {
  const fs::path file = trajectory.parent_path() / "provenance.json";
  const std::string none = trajectory.string() + " stores no terrain (written before it was stored)";
  if (!fs::is_regular_file(file))
    return {multibody::Terrain::flat(0.0), "default flat ground at z = 0: " + none + " and no " + file.string()};
  const nlohmann::json prov = readJsonFile(file, "the provenance of a results directory");
  const std::string *kind = stringKey(prov, "experiment"), *text = stringKey(prov, "config_text"),
                    *tier = stringKey(prov, "tier"), *name = stringKey(prov, "config_file");
  if (!kind || !text || !tier)
    throw InputError(file.string() + ": experiment, config_text, tier: expected strings (a provenance file)");
  const std::string config = name ? *name : file.string() + ":config_text";
  if (*kind != "trajectory_optimization")
    return {multibody::Terrain::flat(0.0), "flat ground at z = 0, where " + *kind + " plans land: " + none};
  const ExperimentFile f = ExperimentFile::parse(*text, config, robotSearchPath(robots));
  return {parseTrajectoryProblem(f.tier(*tier)).options.terrain,
          "the config of " + file.string() + " (" + config + ", tier " + *tier + "), read by the config loader: " +
              none};
}

}  // namespace

std::string modelFileOfTrajectory(const fs::path& file, const std::vector<std::string>& robots) {
  const nlohmann::json doc = readJsonFile(file, "trajectory file");
  const std::string* name = doc.is_object() && doc.contains("robot") ? stringKey(doc["robot"], "name") : nullptr;
  if (!name) throw InputError(file.string() + ": robot.name: missing (not a trajectory file?)");
  for (const auto& dir : robotSearchPath(robots).dirs) {
    const fs::path model = fs::path(dir) / *name / "model.yaml";
    if (fs::is_regular_file(model)) return model.string();
  }
  throw InputError(file.string() + ": robot.name: no robot '" + *name + "' on the search path (use --robots DIR)");
}

PlanTerrain planTerrain(const fs::path& trajectory, const TrajectoryProblem* config_problem,
                        const std::vector<std::string>& robots) {
  const auto stored = trajectory::trajectoryTerrain(readJsonFile(trajectory, "trajectory file"), trajectory);
  if (stored) return {*stored, "stored in " + trajectory.string()};
  if (config_problem) return {config_problem->options.terrain, "the --config (" + trajectory.string() + " stores none)"};
  return terrainOfProvenance(trajectory, robots);
}

}  // namespace dircon::experiment
