// Where a stored plan's terrain comes from (experiment/plan_source.h): the
// trajectory file's own terrain first; for a file written before it was
// stored, a --config's, else the config of the provenance.json beside it,
// read by the config loader at the provenance's tier (not guessed from keys);
// flat ground at z = 0 for another experiment's plan; a malformed provenance
// refused naming the file.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "experiment/plan_source.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {
namespace {
namespace fs = std::filesystem;

/// The climb's terrain in params, another in the quick tier, which the provenance names.
const std::string kConfig = R"(experiment: trajectory_optimization
params:
  robot: box_with_leg
  methods: [dircon]
  terrain: {kind: step, step_x: 0.35, step_height: 0.3}
  modes:
    - {name: flight, contacts: [], knots: 4, h: 0.08, h_bounds: [0.01, 0.2], q_nominal: {base_z: 0.5}}
    - {name: stand, contacts: [foot], knots: 3, h: 0.05}
  costs: {effort: {weight: 1.0}}
  initial_state: {at_rest: true, q: {base_x: 0.0, base_z: 0.8, base_pitch: 0.0, hip: 0.0}}
  final_state: {at_rest: true}
  initial_guess: {input_amplitude: 5.0}
  seeds: 1
  solver: {tol: 1.0e-8, constr_viol_tol: 1.0e-9, max_iter: 300, max_cpu_time: 3600.0}
tiers: {quick: {terrain: {kind: step, step_x: 0.5, step_height: 0.2}}, full: {}}
)";

struct Dir {
  fs::path path = fs::path(::testing::TempDir()) / ("dircon_plan_source_" + std::to_string(::getpid()));
  Dir() { fs::create_directories(path); }
  ~Dir() { fs::remove_all(path); }
};

trajectory::Trajectory boxPlan() {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(3, 0.0, 0.1);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(8, 3);
  x.row(1).setConstant(0.5);
  std::vector<trajectory::Mode> modes{{"flight", {}, trajectory::CubicHermiteSpline(t, x, Eigen::MatrixXd::Zero(8, 3)),
                                       trajectory::FirstOrderHold(t, Eigen::MatrixXd::Zero(1, 3)),
                                       trajectory::FirstOrderHold(t, Eigen::MatrixXd(0, 3)), t}};
  return trajectory::Trajectory("box_with_leg", 4, 1, modes);
}

void writeProvenance(const fs::path& dir, const std::string& experiment, const std::string& tier) {
  const nlohmann::json prov = {{"experiment", experiment}, {"config_text", kConfig}, {"tier", tier},
                               {"config_file", "experiments/tiny.yaml"}};
  std::ofstream(dir / "provenance.json") << prov.dump();
}

const std::string kModel = std::string(DIRCON_ROBOTS_DIR) + "/box_with_leg/model.yaml";

TEST(PlanSource, AnOldFilesTerrainIsTheConfigOfItsProvenanceAtItsTier) {
  Dir dir;
  const fs::path file = dir.path / "old.trajectory.json";
  trajectory::saveTrajectory(file, boxPlan(), kModel);  // no terrain stored
  writeProvenance(dir.path, "trajectory_optimization", "quick");
  const PlanTerrain quick = planTerrain(file, nullptr, {DIRCON_ROBOTS_DIR});
  EXPECT_EQ(quick.terrain.kind, multibody::Terrain::Kind::kStep);
  EXPECT_EQ(quick.terrain.step_x, 0.5);  // the tier's, merged over params
  EXPECT_EQ(quick.terrain.step_height, 0.2);
  EXPECT_NE(quick.source.find("provenance.json"), std::string::npos) << quick.source;
  EXPECT_NE(quick.source.find("tier quick"), std::string::npos) << quick.source;
  writeProvenance(dir.path, "trajectory_optimization", "full");
  EXPECT_EQ(planTerrain(file, nullptr, {DIRCON_ROBOTS_DIR}).terrain.step_x, 0.35);
  writeProvenance(dir.path, "convergence_order", "full");
  const PlanTerrain other = planTerrain(file, nullptr, {DIRCON_ROBOTS_DIR});
  EXPECT_EQ(other.terrain.kind, multibody::Terrain::Kind::kFlat);
  EXPECT_EQ(other.terrain.z0, 0.0);
  EXPECT_NE(other.source.find("convergence_order"), std::string::npos) << other.source;
  std::ofstream(dir.path / "provenance.json") << R"({"experiment": 3})";
  try {
    planTerrain(file, nullptr, {DIRCON_ROBOTS_DIR});
    ADD_FAILURE() << "a malformed provenance was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("provenance.json"), std::string::npos) << e.what();
  }
}

TEST(PlanSource, TheStoredTerrainComesFirst) {
  Dir dir;
  const fs::path file = dir.path / "new.trajectory.json";
  trajectory::saveTrajectory(file, boxPlan(), kModel, multibody::Terrain::flat(0.02));
  writeProvenance(dir.path, "trajectory_optimization", "quick");
  const PlanTerrain t = planTerrain(file, nullptr, {DIRCON_ROBOTS_DIR});
  EXPECT_EQ(t.terrain.kind, multibody::Terrain::Kind::kFlat);
  EXPECT_EQ(t.terrain.z0, 0.02);
  EXPECT_EQ(t.source.rfind("stored in", 0), 0u) << t.source;
  EXPECT_EQ(modelFileOfTrajectory(file, {DIRCON_ROBOTS_DIR}), kModel);
}

}  // namespace
}  // namespace dircon::experiment
