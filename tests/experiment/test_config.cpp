// Config validation: every bad input names the file and the key path.
#include "experiment/config.h"

#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;
using dircon::InputError;

namespace {
const std::string kRobots = DIRCON_ROBOTS_DIR;

ExperimentFile parse(const std::string& text) { return ExperimentFile::parse(text, "experiments/x.yaml", kRobots); }

/// Validates every tier of `text` against the toy schema (what the runner does).
void validateAll(const std::string& text) {
  const ExperimentFile f = parse(text);
  for (const auto& t : f.tierNames()) f.tier(t).validate(toySchema(), "experiment 'toy'");
}
}  // namespace

TEST(Config, TierOverridesParamsAndMergesNestedMappings) {
  const ExperimentFile f = parse(toyConfig());
  EXPECT_EQ(f.kind(), "toy");
  EXPECT_EQ(f.name(), "x");
  ASSERT_TRUE(f.hasSeed());
  EXPECT_EQ(f.seed(), 42u);
  const Config quick = f.tier("quick");
  quick.validate(toySchema(), "toy");
  EXPECT_EQ(quick.getInts("N"), (std::vector<int>{4, 8}));  // from tiers.quick
  EXPECT_DOUBLE_EQ(quick.getDouble("amplitude"), 2.0);     // from params
  const Config full = f.tier("full");
  EXPECT_EQ(full.getInts("N"), (std::vector<int>{4, 8, 16}));
  // tiers.full.solver.tol overrides, params.solver.verbose is kept.
  EXPECT_DOUBLE_EQ(full.child("solver").getDouble("tol"), 1e-10);
  EXPECT_FALSE(full.child("solver").getBool("verbose"));
  EXPECT_DOUBLE_EQ(quick.child("solver").getDouble("tol"), 1e-8);
}

TEST(Config, UnknownKeyInTierNamesPathAndSuggestion) {
  expectThrowWith([] { validateAll(toyConfig("", "    Nn: [4, 8]\n")); },
                  {"experiments/x.yaml: tiers.quick.Nn: unknown key for experiment 'toy'", "did you mean 'N'?"});
  expectThrowWith([] { validateAll(toyConfig("  solver_tol: 3\n")); }, {"experiments/x.yaml: params.solver_tol: unknown key"});
  // Nested mapping keys are checked against the nested schema.
  expectThrowWith([] { validateAll(toyConfig("", "    solver: {tolerance: 1}\n")); },
                  {"experiments/x.yaml: tiers.quick.solver.tolerance: unknown key"});
}

TEST(Config, UnknownTopLevelKeyAndMissingPieces) {
  expectThrowWith([] { parse("experiment: toy\nparam: {}\ntiers: {quick: {}, full: {}}\n"); },
                  {"experiments/x.yaml: param: unknown top-level key", "did you mean 'params'?"});
  expectThrowWith([] { parse("params: {}\ntiers: {quick: {}, full: {}}\n"); },
                  {"experiments/x.yaml: experiment: missing required key"});
  expectThrowWith([] { parse("experiment: toy\ntiers: {quick: {}}\n"); }, {"experiments/x.yaml: tiers: missing tier 'full'"});
  expectThrowWith([] { parse("experiment: toy\ntiers: {quick: {}, full: {}}\nseed: -3\n"); },
                  {"experiments/x.yaml: seed: expected a non-negative integer"});
  expectThrowWith([] { parse("experiment: toy\n  bad: indentation: here\n"); }, {"experiments/x.yaml: malformed YAML"});
  expectThrowWith([] { parse("experiment: toy\nparams: {N: 1, N: 2}\ntiers: {quick: {}, full: {}}\n"); },
                  {"experiments/x.yaml: params.N: duplicate key"});
  // A required key absent from params and from the tier.
  expectThrowWith([] { validateAll("experiment: toy\nparams: {amplitude: 1, systems: [pendulum], method: dircon}\n"
                                   "tiers: {quick: {N: [2]}, full: {}}\n"); },
                  {"experiments/x.yaml: params.N: missing required key (set it under params or tiers.full)"});
}

TEST(Config, NonFiniteNumbersAreRejected) {
  expectThrowWith([] { validateAll(toyConfig("", "    amplitude: .nan\n")); },
                  {"experiments/x.yaml: tiers.quick.amplitude: expected a finite positive number, got '.nan'"});
  expectThrowWith([] { validateAll(toyConfig("", "    solver: {tol: .inf}\n")); },
                  {"experiments/x.yaml: tiers.quick.solver.tol: expected a finite positive number"});
  // Getters check too, without a schema.
  const Config c = parse(toyConfig("", "    amplitude: -.inf\n")).tier("quick");
  expectThrowWith([&] { c.getDouble("amplitude"); }, {"tiers.quick.amplitude: expected a finite number, got '-.inf'"});
}

TEST(Config, WrongTypesNameTheElement) {
  expectThrowWith([] { validateAll(toyConfig("", "    N: [10, 20, -5]\n")); },
                  {"experiments/x.yaml: tiers.quick.N[2]: expected a positive integer, got '-5'"});
  expectThrowWith([] { validateAll(toyConfig("", "    N: [10, 2.5]\n")); },
                  {"experiments/x.yaml: tiers.quick.N[1]: expected a positive integer, got '2.5'"});
  expectThrowWith([] { validateAll(toyConfig("", "    N: 10\n")); },
                  {"tiers.quick.N: expected a list of positive integers, got '10'"});
  // Lists may be empty unless the schema says nonEmpty().
  expectThrowWith([] { validateAll(toyConfig("", "    N: []\n")); },
                  {"tiers.quick.N: expected a non-empty list, got an empty list"});
  EXPECT_NO_THROW(validateAll(toyConfig("  tags: []\n")));
  EXPECT_TRUE(parse(toyConfig("  tags: []\n")).tier("quick").getStrings("tags").empty());
  expectThrowWith([] { validateAll(toyConfig("", "    amplitude: [1, 2]\n")); },
                  {"tiers.quick.amplitude: expected a finite positive number, got a list"});
  expectThrowWith([] { validateAll(toyConfig("", "    amplitude: big\n")); },
                  {"tiers.quick.amplitude: expected a finite positive number, got 'big'"});
  expectThrowWith([] { validateAll(toyConfig("", "    solver: {verbose: maybe}\n")); },
                  {"tiers.quick.solver.verbose: expected true or false, got 'maybe'"});
  expectThrowWith([] { validateAll(toyConfig("", "    method: rk4\n")); },
                  {"tiers.quick.method: expected one of dircon, hermite_simpson; got 'rk4'"});
  expectThrowWith([] { validateAll(toyConfig("", "    solver: 3\n")); }, {"tiers.quick.solver: expected a mapping, got '3'"});
}

TEST(Config, BadTierIsNamed) {
  const ExperimentFile f = parse(toyConfig());
  expectThrowWith([&] { f.tier("medium"); }, {"experiments/x.yaml: tiers: no tier 'medium' (available: quick, full)"});
  // A mistake in a tier not being run is still found by validating every tier.
  expectThrowWith([] { validateAll(toyConfig() + "  paper:\n    N: [0]\n"); },
                  {"tiers.paper.N[0]: expected a positive integer, got '0'"});
}

TEST(Config, UnknownRobotIsNamedWithTheKnownOnes) {
  expectThrowWith([] { validateAll(toyConfig("", "    systems: [pendulum, four_barr]\n")); },
                  {"experiments/x.yaml: tiers.quick.systems[1]: unknown robot 'four_barr'", kRobots, "pendulum"});
  // A value with a '/' is a directory relative to the config file (here experiments/ of the build dir).
  expectThrowWith([] { validateAll(toyConfig("", "    systems: [../no_such_robot]\n")); },
                  {"tiers.quick.systems[0]: unknown robot '../no_such_robot': the directory experiments/../no_such_robot "
                   "(relative to the config file) has no model.yaml"});
  const Config c = parse(toyConfig()).tier("quick");
  // Cross-key checks by the experiment name the source too.
  EXPECT_EQ(c.keyPath("N"), "tiers.quick.N");
  expectThrowWith([&] { c.invalid("N", "[1]", "must be a multiple of 4"); },
                  {"experiments/x.yaml: tiers.quick.N[1]: must be a multiple of 4"});
  EXPECT_EQ(c.getRobots("systems"), std::vector<std::string>{"pendulum"});
  EXPECT_EQ(c.robotModelFile("pendulum"), kRobots + "/pendulum/model.yaml");
}

TEST(Config, KeysNeverReadAreReported) {
  const Config c = parse(toyConfig("  unused_option: hello\n")).tier("quick");
  c.validate(toySchema(), "toy");  // declared, so valid...
  c.getDouble("amplitude");
  c.getInts("N");
  c.getRobots("systems");
  c.getString("method");
  c.child("solver").getDouble("tol");
  // ...but never read: solver.verbose first (keys are checked in sorted order: method, N, solver, ...).
  expectThrowWith([&] { c.checkAllUsed(); }, {"experiments/x.yaml: params.solver.verbose: key was never read"});
  c.child("solver").getBool("verbose");
  expectThrowWith([&] { c.checkAllUsed(); }, {"experiments/x.yaml: params.unused_option: key was never read"});
  c.getString("unused_option");
  EXPECT_NO_THROW(c.checkAllUsed());
}

TEST(Config, ListsOfMappingsKeepElementPaths) {
  const std::string text =
      "experiment: toy\nparams:\n  cases:\n    - {name: a, dt: 0.1}\n    - {name: b, dt: -1}\n"
      "tiers: {quick: {}, full: {}}\n";
  const Schema schema = {ParamSpec("cases", ParamType::kMapList)
                             .withFields({ParamSpec("name", ParamType::kString), ParamSpec("dt", ParamType::kDouble).positive()})};
  const Config c = parse(text).tier("quick");
  expectThrowWith([&] { c.validate(schema, "toy"); }, {"experiments/x.yaml: params.cases[1].dt: expected a finite positive number"});
  const auto cases = c.children("cases");
  ASSERT_EQ(cases.size(), 2u);
  EXPECT_EQ(cases[0].getString("name"), "a");
  EXPECT_DOUBLE_EQ(cases[0].getDouble("dt"), 0.1);
  expectThrowWith([&] { c.checkAllUsed(); }, {"params.cases[1].dt: key was never read"});
}
