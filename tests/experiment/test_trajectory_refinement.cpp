// Mesh refinement in the trajectory-optimisation experiment (issue 18;
// experiment/trajectory_refinement.h, `refinement:` in the config): the
// rounds of a sub-run with the real estimator (transcription/error_estimate.h), the
// stored plan on the final mesh, a failed round failing the sub-run, and the
// metrics of the best plan's rounds. The problem solves in a fraction of a
// second: robots/pendulum swung up from hanging at rest to upright at rest
// in 2 s at minimum effort, coarse mesh K = 6.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "common/error.h"
#include "config_text.h"
#include "transcription/error_estimate.h"
#include "experiment/config.h"
#include "experiment/trajectory_config.h"
#include "experiment/trajectory_subrun.h"

namespace dircon::experiment {
namespace {

namespace tr = transcription;

const std::string kSwingUp = R"(experiment: trajectory_optimization
params:
  robot: pendulum
  terrain: {kind: flat, z0: -2.0}   # below the bob (1 m arm)
  methods: [dircon]
  modes:
    - {name: swing, contacts: [], knots: 6, h: 0.4}
  costs: {effort: {weight: 1.0}}
  initial_state: {at_rest: true, q: {pivot: 0.0}}
  final_state: {at_rest: true, q: {pivot: 3.141592653589793}}
  initial_guess: {input_amplitude: 1.0}
  seeds: 1
  solver: {tol: 1.0e-10, constr_viol_tol: 1.0e-10, max_iter: 1000, max_cpu_time: 3600.0, limited_memory_max_history: 20}
  open_loop: {rtol: 1.0e-10}
  refinement: {position_tol: 1.0e-5, velocity_tol: 1.0e-4, max_rounds: 4, max_knots: 100}
tiers: {quick: {}, full: {}}
)";

using testing::replaced;

TrajectoryProblem parseQuick(const std::string& text) {
  const ExperimentFile f = ExperimentFile::parse(text, "/tmp/swing_up.yaml", RobotSearchPath(DIRCON_ROBOTS_DIR));
  const Config cfg = f.tier("quick");
  cfg.validate(trajectoryOptimizationSchema(), "experiment 'trajectory_optimization'");
  return parseTrajectoryProblem(cfg);
}

SubRunResult solve(const TrajectoryProblem& p) {
  return subRunFromJson(toJson(solveSubRun(p, {tr::Method::kDircon, 0, 11})));  // as from a worker
}

TEST(TrajectoryRefinement, TheRoundsRefineUntilTheEstimateMeetsTheTolerancesAndTheFinalPlanIsTheResult) {
  const TrajectoryProblem p = parseQuick(kSwingUp);
  ASSERT_TRUE(p.refinement);
  EXPECT_EQ(p.refinement->max_rounds, 4);
  const SubRunResult r = solve(p);
  ASSERT_TRUE(r.success) << r.status << "\n" << r.log;
  ASSERT_TRUE(r.refinement);
  EXPECT_EQ(r.refinement->status, "tolerances_met") << r.log;
  const auto& rounds = r.refinement->rounds;
  ASSERT_GE(rounds.size(), 2u) << r.log;
  EXPECT_EQ(rounds[0].knots, std::vector<int>{6});
  EXPECT_GT(rounds[0].max_position_estimate, 1e-5);
  EXPECT_EQ(r.knots, rounds.back().knots);
  EXPECT_GT(r.knots[0], 6);
  int iterations = 0;
  for (const auto& round : rounds) {
    iterations += round.iterations;
    ASSERT_TRUE(round.max_replay_deviation) << "open_loop is configured";
  }
  EXPECT_EQ(r.iterations, iterations);  // summed over the rounds
  EXPECT_EQ(r.cost, rounds.back().cost);
  // The stored plan is the final mesh's, and it meets the tolerances.
  const trajectory::Trajectory plan = subRunPlan(p, r);
  EXPECT_EQ(plan.mode(0).knot_times.size(), r.knots[0]);
  SubRunResult coarse_mesh = r;
  coarse_mesh.knots.clear();  // z is not of the config's mesh: refused, not read out of bounds
  EXPECT_THROW(subRunPlan(p, coarse_mesh), ArgumentError);
  EXPECT_NEAR(plan.endTime(), 2.0, 1e-12);
  const trajectory::SegmentError worst = tr::maxSegmentError(tr::estimateSegmentErrors(p.model, plan));
  EXPECT_LE(worst.position, 1e-5);
  EXPECT_LE(worst.velocity, 1e-4);
  // The IDA segment replay agrees that the refined plan is more accurate.
  EXPECT_LT(*rounds.back().max_replay_deviation, 0.01 * *rounds[0].max_replay_deviation);
  // Without `refinement`: one solve on the config's mesh, nothing recorded.
  const std::string plain = replaced(kSwingUp, "  refinement: {", "  # refinement: {");
  const SubRunResult one = solve(parseQuick(plain));
  EXPECT_TRUE(one.success) << one.status;
  EXPECT_FALSE(one.refinement);
  EXPECT_TRUE(one.knots.empty());
  EXPECT_EQ(one.iterations, rounds[0].iterations);  // the same coarse solve from the same seed
}

TEST(TrajectoryRefinement, MaxRoundsAndTheKnotCapStopTheRoundsWithThePlanOfTheLast) {
  const SubRunResult r = solve(parseQuick(replaced(kSwingUp, "max_rounds: 4, max_knots: 100", "max_rounds: 1, max_knots: 100")));
  ASSERT_TRUE(r.success && r.refinement) << r.status;
  EXPECT_EQ(r.refinement->status, "max_rounds");
  EXPECT_EQ(r.refinement->rounds.size(), 2u);
  EXPECT_EQ(r.knots, r.refinement->rounds[1].knots);
  const SubRunResult cap = solve(parseQuick(replaced(kSwingUp, "max_knots: 100", "max_knots: 9")));
  ASSERT_TRUE(cap.success && cap.refinement) << cap.status;
  EXPECT_EQ(cap.refinement->status, "knot_cap");
  EXPECT_EQ(cap.knots, std::vector<int>{9});
}

// A round that fails is the sub-run's failure, never hidden behind the
// coarse plan: here the refined rounds get too few iterations (the coarse
// solve from the seed needs fewer than the cap, the first refined one more).
TEST(TrajectoryRefinement, AFailedRoundFailsTheSubRun) {
  const TrajectoryProblem p = parseQuick(replaced(kSwingUp, "knots: 6, h: 0.4", "knots: 2, h: 2.0"));
  const SubRunResult ok = solve(p);
  ASSERT_TRUE(ok.success && ok.refinement) << ok.status << "\n" << ok.log;
  ASSERT_GE(ok.refinement->rounds.size(), 2u);
  const int coarse = ok.refinement->rounds[0].iterations, refined = ok.refinement->rounds[1].iterations;
  ASSERT_LT(coarse + 2, refined) << "the test needs a refined round that takes longer than the coarse one";
  const std::string cap = "max_iter: " + std::to_string(coarse + 1) + ",";
  const SubRunResult r = solve(parseQuick(replaced(replaced(kSwingUp, "knots: 6, h: 0.4", "knots: 2, h: 2.0"),
                                                   "max_iter: 1000,", cap)));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "refinement round 1: max_iterations") << r.log;
  EXPECT_EQ(r.z.size(), 0);  // no plan travels back: not the coarse one either
  EXPECT_FALSE(r.audit);
  ASSERT_TRUE(r.refinement);
  EXPECT_EQ(r.refinement->status, "solve_failed");
  ASSERT_EQ(r.refinement->rounds.size(), 2u);
  EXPECT_TRUE(r.refinement->rounds[0].success);
  EXPECT_FALSE(r.refinement->rounds[1].success);
}

TEST(TrajectoryRefinement, TheBestPlansRoundsAreMetricsAndEverySubRunsRoundsATable) {
  const TrajectoryProblem p = parseQuick(kSwingUp);
  const SubRunResult r = solve(p);
  ASSERT_TRUE(r.success && r.refinement) << r.status;
  const auto dir = std::filesystem::temp_directory_path() / "dircon_test_trajectory_refinement";
  std::filesystem::create_directories(dir);
  std::ostringstream out;
  RunContext ctx("n", "quick", 1, dir, out, {refinementTableSpec()});
  Table& table = ctx.table("refinement");
  addRefinementRows(table, "dircon", 0, *r.refinement);
  recordRefinementMetrics(ctx, "dircon", *r.refinement, p.modes);
  const auto& m = ctx.metrics();
  const size_t last = r.refinement->rounds.size() - 1;
  EXPECT_EQ(m.at("dircon.refinement.rounds"), static_cast<double>(last));
  EXPECT_EQ(m.at("dircon.refinement.round0.knots.swing"), 6.0);
  EXPECT_EQ(m.at("dircon.refinement.round" + std::to_string(last) + ".knots.swing"), r.knots[0]);
  EXPECT_EQ(m.at("dircon.refinement.round0.iterations"), r.refinement->rounds[0].iterations);
  EXPECT_EQ(m.at("dircon.refinement.cost_change"), r.refinement->rounds[last].cost - r.refinement->rounds[0].cost);
  EXPECT_EQ(m.at("dircon.refinement.tolerances_met"), 1.0);
  for (const char* field : {"cost", "cpu_seconds", "max_position_estimate", "max_velocity_estimate", "max_replay_deviation"})
    EXPECT_TRUE(m.count("dircon.refinement.round0." + std::string(field))) << field;
  const std::string csv = table.csv();
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(last + 2)) << csv;  // header + one row per round
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace dircon::experiment
