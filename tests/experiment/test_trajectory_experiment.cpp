// The trajectory-optimisation experiment (experiment/trajectory_config.h):
// bad configs are refused naming the key, before any solve; the sub-runs'
// results do not depend on the worker count.
#include <gtest/gtest.h>

#include <limits>
#include <string>
#include <tuple>

#include "common/error.h"
#include "config_text.h"
#include "transcription/initial_guess.h"
#include "transcription/plan_trajectory.h"
#include "trajectory/trajectory_file.h"
#include "experiment/registry.h"
#include "experiment/speed_sweep.h"
#include "experiment/trajectory_config.h"
#include "experiment/trajectory_subrun.h"
#include "experiment/worker_pool.h"

namespace dircon::experiment {
namespace {

/// A tiny box drop (flight, landing on the foot, standing), 2 seeds.
const std::string kBase = R"(experiment: trajectory_optimization
params:
  robot: box_with_leg
  methods: [dircon]
  modes:
    - {name: flight, contacts: [], knots: 4, h: 0.08, h_bounds: [0.01, 0.2], q_nominal: {base_z: 0.5}}
    - {name: stand, contacts: [foot], knots: 3, h: 0.05, friction: {foot: {mu: 0.8, model: cone}}}
  costs: {effort: {weight: 1.0}, force_regularization: 1.0e-6}
  forward_coordinate: base_x
  initial_state: {at_rest: true, q: {base_x: 0.0, base_z: 0.8, base_pitch: 0.0, hip: 0.0}}
  final_state: {at_rest: true}
  initial_guess: {input_amplitude: 5.0}
  seeds: 2
  solver: {tol: 1.0e-8, constr_viol_tol: 1.0e-9, max_iter: 300, max_cpu_time: 3600.0, limited_memory_max_history: 20}
tiers: {quick: {}, full: {}}
)";

using testing::replaced;

Config quickTier(const std::string& text) {
  static const ExperimentFile* keep = nullptr;  // the tier's Config refers to the parsed file's nodes
  delete keep;
  keep = new ExperimentFile(ExperimentFile::parse(text, "/tmp/tiny.yaml", RobotSearchPath(DIRCON_ROBOTS_DIR)));
  return keep->tier("quick");
}

TrajectoryProblem parse(const std::string& text) {
  const Config cfg = quickTier(text);
  cfg.validate(trajectoryOptimizationSchema(), "experiment 'trajectory_optimization'");
  return parseTrajectoryProblem(cfg);
}

/// The parse fails with an InputError whose text contains every `part`.
void expectRefused(const std::string& text, std::initializer_list<const char*> parts) {
  try {
    parse(text);
    ADD_FAILURE() << "accepted; wanted an error containing '" << *parts.begin() << "'";
  } catch (const InputError& e) {
    for (const char* part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(TrajectoryConfig, TheBaseConfigParses) {
  const TrajectoryProblem p = parse(kBase);
  ASSERT_EQ(p.modes.size(), 2u);
  EXPECT_TRUE(p.modes[0].free_time_step);
  EXPECT_DOUBLE_EQ(p.modes[0].h_max, 0.2);
  EXPECT_EQ(p.modes[1].friction.at("foot").mu, 0.8);
  EXPECT_EQ(p.initial.q.size(), 4u);
  EXPECT_TRUE(p.final.at_rest);
  EXPECT_EQ(p.forward_coordinate, "base_x");
  EXPECT_EQ(p.modes.front().start_rest, transcription::Rest::kAtRest);
  EXPECT_EQ(p.modes.back().end_rest, transcription::Rest::kAtRest);
  const TrajectoryProblem st = parse(replaced(kBase, "final_state: {at_rest: true}", "final_state: {static: true}"));
  EXPECT_EQ(st.modes.back().end_rest, transcription::Rest::kStatic);
  expectRefused(replaced(kBase, "final_state: {at_rest: true}", "final_state: {at_rest: true, static: true}"),
                {"params.final_state.static", "drop at_rest"});
  EXPECT_FALSE(p.variable_scaling);
  const TrajectoryProblem q = parse(replaced(kBase, "max_cpu_time: 3600.0,", "max_cpu_time: 3600.0, variable_scaling: {forces: 0.017, inputs: 0.02},"));
  ASSERT_TRUE(q.variable_scaling);
  EXPECT_EQ(q.variable_scaling->first, 0.017);
}

TEST(TrajectoryConfig, ModeOverridesReplaceFieldsAndMergeMappings) {
  const TrajectoryProblem p = parse(replaced(kBase, "tiers: {quick: {}", "tiers: {quick: {mode_overrides: "
                                             "{flight: {knots: 6, q_nominal: {hip: 0.1}}}}"));
  EXPECT_EQ(p.modes[0].num_knots, 6);
  EXPECT_DOUBLE_EQ(p.modes[0].q_nominal(3), 0.1);  // hip from the override
  EXPECT_DOUBLE_EQ(p.modes[0].q_nominal(1), 0.5);  // base_z from the entry
  expectRefused(replaced(kBase, "tiers: {quick: {}", "tiers: {quick: {mode_overrides: {fly: {knots: 6}}}"),
                {"tiers.quick.mode_overrides.fly", "no mode named 'fly'"});
}

TEST(TrajectoryConfig, BadInputNamesTheKey) {
  expectRefused(replaced(kBase, "contacts: [foot]", "contacts: [hand]"),
                {"params.modes[1].contacts[0]", "no contact 'hand'"});
  expectRefused(replaced(kBase, "q_nominal: {base_z: 0.5}", "q_nominal: {base_y: 0.5}"),
                {"params.modes[0].q_nominal.base_y", "no coordinate 'base_y'"});
  expectRefused(replaced(kBase, "h_bounds: [0.01, 0.2]", "h_bounds: [0.2, 0.01]"),
                {"params.modes[0].h_bounds", "min 0.2", "> max"});
  expectRefused(replaced(kBase, "h_bounds: [0.01, 0.2]", "duration_bounds: [0.5, 0.3]"),
                {"params.modes[0].duration_bounds", "> max"});
  expectRefused(replaced(kBase, "h_bounds: [0.01, 0.2]", "h_bounds: [0.1, 0.2]"), {"params.modes[0].h", "outside"});
  expectRefused(replaced(kBase, "knots: 3", "knots: 1"), {"params.modes[1].knots", "at least 2"});
  // The nominal pose inside the terrain.
  expectRefused(replaced(kBase, "q_nominal: {base_z: 0.5}", "q_nominal: {base_z: 0.4}"),
                {"params.modes[0].q_nominal", "foot", "below the terrain"});
  // A jump into a mode whose contact does not touch the terrain at its nominal pose (the Transcription's check).
  expectRefused(replaced(kBase, "knots: 3, h: 0.05,", "knots: 3, h: 0.05, q_nominal: {base_z: 0.6},"),
                {"params.modes[1]", "touches down", "above"});
  expectRefused(replaced(kBase, "friction: {foot:", "friction: {corner_front:"),
                {"params.modes[1].friction.corner_front", "not active"});
  expectRefused(replaced(kBase, "model: cone", "model: pyramid"), {"friction.foot.model", "cone, polyhedron"});
  expectRefused(replaced(kBase, "  forward_coordinate: base_x\n", "  min_average_speed: 0.5\n"),
                {"params.min_average_speed", "needs forward_coordinate"});
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  periodic: {mirror: model, forward_coordinates: [base_x]}\n"),
                {"params.periodic.mirror", "no mirror map"});
  expectRefused(replaced(kBase, "max_cpu_time: 3600.0,", "max_cpu_time: 3600.0, variable_scaling: {forces: 0.01},"),
                {"params.solver.variable_scaling.inputs", "missing required key"});
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  total_duration_bounds: [2.0, 1.0]\n"),
                {"params.total_duration_bounds", "> max"});
}

// speed_sweep (experiment/speed_sweep.h): strictly ascending positive speeds, a
// forward coordinate, at most kMaxSweepSpeeds; refused by key before any solve.
TEST(TrajectoryConfig, SpeedSweepIsAscendingPositiveAndNeedsAForwardCoordinate) {
  const auto with = [](const std::string& list) { return replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  speed_sweep: " + list + "\n"); };
  EXPECT_TRUE(parse(kBase).speed_sweep.empty());
  EXPECT_EQ(parse(with("[0.1, 0.25]")).speed_sweep, (std::vector<double>{0.1, 0.25}));
  expectRefused(with("[]"), {"params.speed_sweep", "non-empty"});
  expectRefused(with("[0.2, 0.1]"), {"params.speed_sweep[1]", "strictly ascending"});
  expectRefused(with("[0.1, 0.1]"), {"params.speed_sweep[1]", "strictly ascending"});
  expectRefused(with("[0.0, 0.1]"), {"params.speed_sweep[0]"});
  expectRefused(with("[0.1, .nan]"), {"params.speed_sweep[1]"});
  std::string many = "[";
  for (int i = 1; i <= kMaxSweepSpeeds + 1; ++i) many += (i > 1 ? ", " : "") + std::to_string(0.01 * i);
  expectRefused(with(many + "]"), {"params.speed_sweep", "at most"});
  expectRefused(replaced(with("[0.1, 0.2]"), "  forward_coordinate: base_x\n", ""),
                {"params.speed_sweep", "needs forward_coordinate"});
}

// Sizes beyond the budgets (trajectory_size.h) are refused naming the key,
// before any transcription is built (before: std::bad_alloc or killed).
TEST(TrajectoryConfig, SizesBeyondTheBudgetNameTheKey) {
  expectRefused(replaced(kBase, "knots: 3", "knots: 10000000"),
                {"params.modes[1].knots", "one sub-run would need about", "lower the knots (mode 'stand'"});
  expectRefused(replaced(kBase, "knots: 4", "knots: 100000000"),
                {"params.modes[0].knots", "238 GiB", "lower the knots (mode 'flight'"});
  expectRefused(replaced(kBase, "knots: 4", "knots: 1000000000"),
                {"params.modes[0].knots", "more than Ipopt's int index allows", "mode 'flight'"});
  expectRefused(replaced(kBase, "seeds: 2", "seeds: 1000000000"), {"params.seeds", "at most 10000 per method"});
  expectRefused(replaced(kBase, "model: cone", "model: polyhedron, facets: 2147483647"),
                {"params.modes[1].friction.foot.facets", "at most 64"});
  expectRefused(replaced(kBase, "initial_state: {at_rest: true, q: {base_x: 0.0, base_z: 0.8, base_pitch: 0.0, hip: 0.0}}",
                         "initial_state: {from_trajectory: {file: /dev/zero, time: 0.1}}"),
                {"params.initial_state.from_trajectory.file", "/dev/zero", "larger than the input budget"});
}

// Issue 23: values the parse used to accept without a word.
TEST(TrajectoryConfig, StateValuesBeyondTheLimitsAreRefusedByKey) {
  const std::string hip0 = "base_pitch: 0.0, hip: 0.0}}";
  // The fixed first state outside the hip's joint limits [-2, 2] (backward Euler "solved" from there).
  expectRefused(replaced(kBase, hip0, "base_pitch: 0.0, hip: 3.0}}"),
                {"params.initial_state.q.hip", "3 is outside the joint limits [-2, 2]", "box_with_leg"});
  expectRefused(replaced(kBase, "final_state: {at_rest: true}", "final_state: {at_rest: true, q: {hip: -2.5}}"),
                {"params.final_state.q.hip", "outside the joint limits"});
  // Without joint limits the same value is the user's choice.
  EXPECT_EQ(parse(replaced(replaced(kBase, hip0, "base_pitch: 0.0, hip: 3.0}}"), "  seeds: 2\n",
                           "  seeds: 2\n  limits: {joints: false}\n"))
                .initial.q.at(3),
            3.0);
  expectRefused(replaced(kBase, "q_nominal: {base_z: 0.5}", "q_nominal: {base_z: 0.5, hip: 2.5}"),
                {"params.modes[0].q_nominal.hip", "outside the joint limits [-2, 2]"});
  // A finite but absurd value overflowed the dynamics to NaN.
  expectRefused(replaced(kBase, "q: {base_x: 0.0,", "q: {base_x: 1.0e300,"),
                {"params.initial_state.q.base_x", "1e+300 is beyond +-1e+06"});
  expectRefused(replaced(kBase, "final_state: {at_rest: true}", "final_state: {v: {base_x: 1.0e300}}"),
                {"params.final_state.v.base_x", "beyond"});
  expectRefused(replaced(kBase, "q_nominal: {base_z: 0.5}", "q_nominal: {base_z: 0.5, base_x: -1.0e300}"),
                {"params.modes[0].q_nominal.base_x", "beyond"});
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  coordinate_bounds: {base_x: [1.0e300, 2.0e300]}\n"),
                {"params.coordinate_bounds.base_x", "beyond"});
}

TEST(TrajectoryConfig, NegativeClearanceAndUnreachableTotalDurationAreRefused) {
  expectRefused(replaced(kBase, "q_nominal: {base_z: 0.5}}", "q_nominal: {base_z: 0.5}, clearance: {foot: -0.01}}"),
                {"params.modes[0].clearance.foot", "non-negative"});
  // flight: 3 steps in [0.01, 0.2] s, stand: 2 fixed steps of 0.05 s: the plan lasts 0.13 .. 0.7 s.
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  total_duration_bounds: [0.05, 0.12]\n"),
                {"params.total_duration_bounds", "cannot be met", "[0.130000, 0.700000]"});
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  total_duration_bounds: [0.8, 1.0]\n"),
                {"params.total_duration_bounds", "cannot be met"});
  EXPECT_TRUE(parse(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  total_duration_bounds: [0.05, 0.13]\n")).total_duration);
}

/// validateTiers with the trajectory experiment's check (its registration's).
void validateEveryTier(const std::string& text) {
  const ExperimentFile f = ExperimentFile::parse(text, "/tmp/tiny.yaml", RobotSearchPath(DIRCON_ROBOTS_DIR));
  const Experiment e{"trajectory_optimization", trajectoryOptimizationSchema(),
                     [](const Config&, RunContext&) { FAIL() << "validation ran the experiment"; },
                     {},
                     [](const Config& cfg) { parseTrajectoryProblem(cfg); }};
  validateTiers(f, e);
}

// Issue 23: a quick run (and `dircon list`) validates tiers.full as a full
// run would, the model-dependent checks included.
TEST(TrajectoryConfig, EveryTierIsCheckedAsItsRunWouldCheckIt) {
  validateEveryTier(kBase);
  const auto refusedInFull = [](const std::string& full, std::initializer_list<const char*> parts) {
    const std::string text = replaced(kBase, "tiers: {quick: {}, full: {}}", "tiers: {quick: {}, full: " + full + "}");
    EXPECT_NO_THROW(parse(text)) << "the quick tier alone is fine";
    try {
      validateEveryTier(text);
      ADD_FAILURE() << "accepted tiers.full = " << full;
    } catch (const InputError& e) {
      for (const char* part : parts) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refusedInFull("{mode_overrides: {stand: {contacts: [hand]}}}",
                {"tiers.full.mode_overrides.stand.contacts[0]", "no contact 'hand'"});
  refusedInFull("{mode_overrides: {fly: {knots: 5}}}", {"tiers.full.mode_overrides.fly", "no mode named 'fly'"});
  refusedInFull("{mode_overrides: {flight: {h_bounds: [0.04, 0.02]}}}",
                {"tiers.full.mode_overrides.flight.h_bounds", "> max"});
  refusedInFull("{coordinate_bounds: {knee: [0.0, 1.0]}}", {"tiers.full.coordinate_bounds.knee", "no coordinate 'knee'"});
  refusedInFull("{costs: {effort: {weight: 0.0}, force_regularization: 0.0}}", {"costs", "nothing to optimise"});
}

TEST(TrajectoryConfig, CoordinateBoundsAtEveryKnotAndStateBoundsAtTheEnds) {
  const std::string text = replaced(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  coordinate_bounds: {hip: [-0.5, 0.4]}\n"),
                                    "final_state: {at_rest: true}",
                                    "final_state: {at_rest: true, q_bounds: {base_pitch: [-0.2, 0.1]}}");
  const TrajectoryProblem p = parse(text);
  ASSERT_EQ(p.coordinate_bounds.size(), 1u);
  ASSERT_EQ(p.final.q_bounds.size(), 1u);
  const auto T = buildTranscription(p, transcription::Method::kDircon);
  const int hip = p.model.jointIndex("hip"), pitch = p.model.jointIndex("base_pitch");
  for (int j = 0; j < T->numModes(); ++j)
    for (int k = j == 0 ? 1 : 0; k < T->layout(j).K; ++k) {  // (the first knot's hip is fixed at 0)
      EXPECT_EQ(T->problem().variableLower()(T->layout(j).x[k] + hip), -0.5);
      EXPECT_EQ(T->problem().variableUpper()(T->layout(j).x[k] + hip), 0.4);
    }
  const transcription::ModeLayout& L = T->layout(1);
  EXPECT_EQ(T->problem().variableLower()(L.x[L.K - 1] + pitch), -0.2);
  EXPECT_EQ(T->problem().variableUpper()(L.x[L.K - 1] + pitch), 0.1);
  EXPECT_EQ(T->problem().variableUpper()(L.x[0] + pitch), std::numeric_limits<double>::infinity());
  // Bad input names the key.
  expectRefused(replaced(text, "hip: [-0.5, 0.4]", "hip: [0.5, 0.4]"), {"params.coordinate_bounds.hip", "> max"});
  expectRefused(replaced(text, "hip: [-0.5, 0.4]", "hip: [0.5]"), {"params.coordinate_bounds.hip", "[min, max]"});
  expectRefused(replaced(text, "hip: [-0.5, 0.4]", "knee: [-0.5, 0.4]"),
                {"params.coordinate_bounds.knee", "no coordinate 'knee'"});
  expectRefused(replaced(text, "base_pitch: [-0.2, 0.1]", "base_pitch: [0.3, 0.1]"),
                {"params.final_state.q_bounds.base_pitch", "> max"});
  // A bound that misses the fixed initial value hip = 0.
  expectRefused(replaced(text, "hip: [-0.5, 0.4]", "hip: [0.1, 0.4]"), {"params.coordinate_bounds", "'hip'"});
  expectRefused(replaced(text, "final_state: {at_rest: true, q_bounds:", "final_state: {at_rest: true, q: {base_pitch: 0.0}, q_bounds:"),
                {"params.final_state.q_bounds.base_pitch", "also fixed by q"});
}

TEST(TrajectoryConfig, PoseNominalFixesEveryCoordinateAtTheModesNominalPose) {
  const std::string kInitial = "initial_state: {at_rest: true, q: {base_x: 0.0, base_z: 0.8, base_pitch: 0.0, hip: 0.0}}";
  const std::string text = replaced(replaced(kBase, kInitial, "initial_state: {at_rest: true, pose: nominal}"),
                                    "final_state: {at_rest: true}", "final_state: {at_rest: true, pose: nominal}");
  const TrajectoryProblem p = parse(text);
  const int nq = p.model.nq();
  ASSERT_EQ(static_cast<int>(p.initial.q.size()), nq);
  ASSERT_EQ(static_cast<int>(p.final.q.size()), nq);
  for (int i = 0; i < nq; ++i) {
    EXPECT_EQ(p.initial.q.at(i), p.modes.front().q_nominal(i)) << p.model.coordinateNames()[i];
    EXPECT_EQ(p.final.q.at(i), p.modes.back().q_nominal(i)) << p.model.coordinateNames()[i];
  }
  EXPECT_EQ(p.initial.q.at(p.model.jointIndex("base_z")), 0.5);  // flight's q_nominal, not the home pose
  // At rest the whole state (q_nominal, 0), handed to the transcription as its fixed first state.
  ASSERT_TRUE(p.initial.x.has_value());
  EXPECT_EQ(p.initial.x->head(nq), p.modes.front().q_nominal);
  EXPECT_TRUE(p.initial.x->tail(nq).isZero(0.0));
  EXPECT_FALSE(parse(replaced(text, "initial_state: {at_rest: true, pose: nominal}", "initial_state: {pose: nominal}"))
                   .initial.x.has_value());  // v free: q only
  // The first knot's q is fixed there, every coordinate (lower = upper bound).
  const auto T = buildTranscription(p, transcription::Method::kDircon);
  const int x0 = T->layout(0).x[0];
  for (int i = 0; i < nq; ++i) {
    EXPECT_EQ(T->problem().variableLower()(x0 + i), p.modes.front().q_nominal(i));
    EXPECT_EQ(T->problem().variableUpper()(x0 + i), p.modes.front().q_nominal(i));
  }
  // Refused combinations name the key.
  expectRefused(replaced(text, "initial_state: {at_rest: true, pose: nominal}",
                         "initial_state: {at_rest: true, pose: nominal, q: {hip: 0.1}}"),
                {"params.initial_state.q.hip", "pose: nominal already fixes every coordinate"});
  expectRefused(replaced(text, "final_state: {at_rest: true, pose: nominal}",
                         "final_state: {at_rest: true, pose: nominal, q_bounds: {base_pitch: [-0.2, 0.1]}}"),
                {"params.final_state.q_bounds.base_pitch", "also fixed by q or pose"});
  expectRefused(replaced(text, "initial_state: {at_rest: true, pose: nominal}",
                         "initial_state: {pose: nominal, from_trajectory: {file: /dev/null, time: 0.0}}"),
                {"params.initial_state.from_trajectory", "pose: nominal already fixes q"});
  expectRefused(replaced(text, "pose: nominal}", "pose: home}"), {"params.initial_state.pose", "home"});
}

TEST(TrajectoryConfig, SchemaErrorsComeFromTheRunnersValidation) {
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  terrain: {kind: step, step_x: 1.0}\n"),
                {"params.terrain.kind", "step_height"});
  expectRefused(replaced(kBase, "seeds: 2", "seeds: 0"), {"params.seeds", "positive integer"});
  expectRefused(replaced(kBase, "methods: [dircon]", "methods: [rk4]"), {"params.methods[0]", "rk4"});
  expectRefused(replaced(kBase, "knots: 4, h: 0.08", "knots: 4, hh: 0.08"), {"params.modes[0].hh", "unknown key"});
  const std::string empty = replaced(replaced(kBase, "    - {name: flight, contacts: [], knots: 4, h: 0.08, h_bounds: "
                                                     "[0.01, 0.2], q_nominal: {base_z: 0.5}}\n", ""),
                                     "    - {name: stand, contacts: [foot], knots: 3, h: 0.05, friction: {foot: {mu: "
                                     "0.8, model: cone}}}\n", "");
  expectRefused(replaced(empty, "  modes:\n", "  modes: []\n"), {"params.modes", "non-empty"});
  expectRefused(replaced(kBase, "name: stand", "name: flight"), {"params.modes[1]", "duplicate entry 'flight'"});
  expectRefused(replaced(kBase, "costs: {effort: {weight: 1.0}, force_regularization: 1.0e-6}", "costs: {}"),
                {"params.costs", "nothing to optimise"});
}

TEST(TrajectoryConfig, InitialStateFromAnotherPlansTrajectoryFile) {
  // A plan of the robot (here the seeded guess of the base problem), saved as a trajectory file.
  const TrajectoryProblem base = parse(kBase);
  auto T = buildTranscription(base, base.methods[0]);
  transcription::seedNominalGuess(*T, 3, 1.0, nullptr);
  const trajectory::Trajectory plan = transcription::planTrajectory(*T, T->problem().initialGuess());
  const std::string file = "/tmp/trajexp_test_" + std::to_string(::getpid()) + ".trajectory.json";
  trajectory::saveTrajectory(file, plan, base.model_file);
  const std::string from = "initial_state: {from_trajectory: {file: " + file + ", time: 0.1}, q: {base_x: 0.25}}";
  const std::string text = replaced(kBase, "initial_state: {at_rest: true, q: {base_x: 0.0, base_z: 0.8, base_pitch: 0.0, hip: 0.0}}", from);
  const TrajectoryProblem p = parse(text);
  ASSERT_TRUE(p.initial.x.has_value());
  EXPECT_EQ(*p.initial.x, plan.state(0.1));
  EXPECT_EQ(p.initial.q.at(0), 0.25);  // overrides base_x of that state
  auto Tp = buildTranscription(p, p.methods[0]);
  const int x0 = Tp->layout(0).x[0];
  EXPECT_EQ(Tp->problem().variableLower()(x0), 0.25);
  EXPECT_EQ(Tp->problem().variableUpper()(x0 + 1), plan.state(0.1)(1));
  expectRefused(replaced(text, "time: 0.1", "time: 5.0"), {"params.initial_state.from_trajectory.time", "outside"});
  expectRefused(replaced(text, "q: {base_x: 0.25}", "at_rest: true"), {"params.initial_state.from_trajectory", "at_rest"});
  std::remove(file.c_str());
  expectRefused(text, {"params.initial_state.from_trajectory.file", "cannot"});
}

TEST(TrajectoryConfig, FromMethodSeedsAMethodFromAnotherMethodsPlan) {
  const std::string two = replaced(kBase, "methods: [dircon]", "methods: [dircon, backward_euler]");
  const std::string text = replaced(two, "initial_guess: {input_amplitude: 5.0}",
                                    "initial_guess: {input_amplitude: 5.0, from_method: {backward_euler: dircon}}");
  const TrajectoryProblem p = parse(text);
  ASSERT_EQ(p.seed_from_method.size(), 1u);
  EXPECT_EQ(p.seed_from_method.at(transcription::Method::kBackwardEuler), transcription::Method::kDircon);
  EXPECT_TRUE(parse(two).seed_from_method.empty());
  const std::string key = "params.initial_guess.from_method.";
  for (const auto& [map, entry, what] :
       {std::tuple{"{backward_euler: naive_hs}", "backward_euler", "'naive_hs' is not in methods"},
        {"{backward_euler: rk4}", "backward_euler", "rk4"},
        {"{backward_euler: backward_euler}", "backward_euler", "its own plan"},
        {"{backward_euler: dircon, dircon: backward_euler}", "dircon", "itself seeded from a plan"}})
    expectRefused(replaced(text, "{backward_euler: dircon}", map), {(key + entry).c_str(), what});

  // A sub-run of backward Euler starts from DIRCON's solved plan.
  const SubRunResult d = solveSubRun(p, {transcription::Method::kDircon, 0, 3});
  ASSERT_TRUE(d.success) << d.status;
  const trajectory::Trajectory plan = subRunPlan(p, subRunFromJson(toJson(d)));
  TrajectoryProblem stop = parse(replaced(text, "max_iter: 300", "max_iter: 1"));
  const SubRunResult r = solveSubRun(stop, {transcription::Method::kBackwardEuler, 0, 5}, &plan);
  EXPECT_NE(r.log.find("initial guess from a plan, input noise seed 5"), std::string::npos) << r.log;
  EXPECT_EQ(r.iterations, 1);
}

TEST(TrajectoryConfig, InitialGuessStatesChoosesTheKeyframeGuess) {
  EXPECT_FALSE(parse(kBase).keyframe_guess);  // default: each mode's nominal pose (§V)
  const std::string nominal = replaced(kBase, "initial_guess: {input_amplitude: 5.0}",
                                       "initial_guess: {input_amplitude: 5.0, states: nominal}");
  EXPECT_FALSE(parse(nominal).keyframe_guess);
  const std::string text = replaced(nominal, "states: nominal", "states: keyframes");
  TrajectoryProblem p = parse(text);
  EXPECT_TRUE(p.keyframe_guess);
  expectRefused(replaced(nominal, "states: nominal", "states: spline"), {"params.initial_guess.states", "spline"});
  // A sub-run seeds from the key frames (transcription::seedKeyframeGuess), and says so.
  p.ipopt.max_iter = 1;
  const SubRunResult r = solveSubRun(p, {transcription::Method::kDircon, 0, 3});
  EXPECT_NE(r.log.find("initial guess states: key frames at the nominal poses"), std::string::npos) << r.log;
}

TEST(TrajectorySubRuns, ResultsDoNotDependOnTheWorkerCount) {
  const TrajectoryProblem p = parse(kBase);
  std::vector<SubRunSpec> specs;
  for (int i = 0; i < 2; ++i) specs.push_back({p.methods[0], i, subRunSeed(1, p.methods[0], i)});
  EXPECT_NE(specs[0].seed, specs[1].seed);
  const auto task = [&](int i) { return toJson(solveSubRun(p, specs[i])).dump(); };
  const auto one = runTasks(2, 1, task), two = runTasks(2, 2, task);
  for (int i = 0; i < 2; ++i) {
    ASSERT_TRUE(one[i].ok) << one[i].error;
    ASSERT_TRUE(two[i].ok) << two[i].error;
    const SubRunResult a = subRunFromJson(nlohmann::json::parse(one[i].output));
    const SubRunResult b = subRunFromJson(nlohmann::json::parse(two[i].output));
    EXPECT_TRUE(a.success) << a.status << ": " << a.message;
    EXPECT_EQ(a.spec.seed, b.spec.seed);
    EXPECT_EQ(a.status, b.status);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_EQ(a.cost, b.cost);  // the same computation, bit for bit
    EXPECT_EQ(a.z, b.z);
    // Known answer: the drop of 0.3 m takes sqrt(2 * 0.3 / g) (Hermite–Simpson is exact on the parabola).
    const double flight = a.duration - 2 * 0.05;
    EXPECT_NEAR(flight, std::sqrt(2 * 0.3 / 9.81), 1e-6);
  }
}

TEST(TrajectorySubRuns, AFailedSolveIsRecordedWithItsStatusAndNoResult) {
  const TrajectoryProblem p = parse(replaced(kBase, "max_iter: 300", "max_iter: 2"));
  const SubRunResult r = subRunFromJson(toJson(solveSubRun(p, {p.methods[0], 0, 7})));
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status, "max_iterations");
  EXPECT_EQ(r.ipopt_status, "max_iterations");
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.z.size(), 0);  // no solution travels back, so none can be saved or measured
  EXPECT_FALSE(r.cot);
  EXPECT_NE(r.log.find("FAILED"), std::string::npos) << r.log;
}

// The between-knot audit of a solved plan: recorded with every solved
// sub-run; with `enforce` a check beyond its tolerance is a failure named
// audit_failed:<check> (here every tolerance 0: the standing foot's round-off
// drift of ~1e-16 m/s is already beyond it), without it only reported.
TEST(TrajectorySubRuns, APlanFailingTheAuditIsAFailureWhenEnforced) {
  const std::string strict = replaced(kBase, "  seeds: 2\n",
                                      "  seeds: 2\n  audit: {tolerances: {penetration: 0, joint_limits: 0, "
                                      "coordinate_bounds: 0, velocity_limits: 0, friction: 0, stance_drift: 0}}\n");
  const TrajectoryProblem p = parse(strict);
  EXPECT_TRUE(p.audit.enforce);
  EXPECT_EQ(p.audit.samples_per_segment, 40);
  const SubRunResult r = subRunFromJson(toJson(solveSubRun(p, {p.methods[0], 0, 7})));
  ASSERT_TRUE(r.audit);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.status.rfind("audit_failed:", 0), 0u) << r.status;
  EXPECT_EQ(r.z.size(), 0);
  EXPECT_NE(r.log.find("between-knot audit"), std::string::npos) << r.log;
  const TrajectoryProblem lax = parse(replaced(strict, "audit: {", "audit: {enforce: false, "));
  const SubRunResult ok = subRunFromJson(toJson(solveSubRun(lax, {lax.methods[0], 0, 7})));
  EXPECT_TRUE(ok.success) << ok.status;
  ASSERT_TRUE(ok.audit);
  EXPECT_FALSE(ok.audit->ok());
  EXPECT_EQ(ok.audit->samples, r.audit->samples);
  // The defaults: enforced, and the box drop passes them.
  const SubRunResult plain = solveSubRun(parse(kBase), {p.methods[0], 0, 7});
  EXPECT_TRUE(plain.success) << plain.status;
  ASSERT_TRUE(plain.audit);
  EXPECT_TRUE(plain.audit->ok());
  expectRefused(replaced(kBase, "  seeds: 2\n", "  seeds: 2\n  audit: {samples_per_segment: 20000}\n"),
                {"audit.samples_per_segment", "10000"});
}

TEST(TrajectorySubRuns, AFailingTaskIsAnOutcomeNotAnException) {
  const auto task = [](int i) -> std::string {
    if (i == 1) throw std::runtime_error("task 1 failed");
    return "r" + std::to_string(i);
  };
  for (int workers : {1, 2}) {
    int calls = 0;
    const auto out = runTasks(3, workers, task, [&](int, const TaskOutcome&, int done) { calls = done; });
    EXPECT_EQ(calls, 3);
    EXPECT_TRUE(out[0].ok);
    EXPECT_EQ(out[0].output, "r0");
    EXPECT_FALSE(out[1].ok);
    EXPECT_EQ(out[1].error, "task 1 failed");
    EXPECT_EQ(out[2].output, "r2");
  }
}

}  // namespace
}  // namespace dircon::experiment
