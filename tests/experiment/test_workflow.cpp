// A researcher's workflow (issue 11) and the up-front validation of issue 9:
// robots by path and along a search path, results next to a config outside
// the repository, provenance (config hash, git state, build commit, robot
// hashes), table schemas, baseline directions, empty baselines, duplicate
// JSON keys, distinct list values, per-command help and `dircon list`.
#include <cstdlib>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "experiment/baseline.h"
#include "experiment/cli.h"
#include "experiment/files.h"
#include "experiment/memory_budget.h"
#include "experiment/provenance.h"
#include "experiment/runner.h"
#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;
using nlohmann::json;

namespace {
const std::string kSuiteRobots = DIRCON_ROBOTS_DIR;

/// Copies the suite's pendulum to <dir>/<name>/ (a user's own robot).
fs::path copyPendulum(const fs::path& dir, const std::string& name) {
  const fs::path to = dir / name;
  fs::create_directories(to);
  for (const auto& f : {"model.yaml", "pendulum.urdf"}) fs::copy_file(fs::path(kSuiteRobots) / "pendulum" / f, to / f);
  return to;
}

/// Sets an environment variable for the scope of the object.
struct EnvVar {
  EnvVar(const char* name, const std::string& value) : name_(name) { ::setenv(name, value.c_str(), 1); }
  ~EnvVar() { ::unsetenv(name_); }
  const char* name_;
};

int cli(const std::vector<std::string>& args, std::string* out_text, std::string* err_text = nullptr) {
  const Registry reg = toyRegistry();
  std::ostringstream out, err;
  const int rc = runCli(args, reg, out, err);
  *out_text = out.str();
  if (err_text) *err_text = err.str();
  return rc;
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }
}  // namespace

// ------------------------------------------------------------- robots ----

TEST(Robots, ADirectoryPathIsRelativeToTheConfigFile) {
  ScratchDir dir;
  copyPendulum(dir.path(), "my_robot");
  fs::create_directories(dir.path() / "exp");
  const fs::path cfg = dir.write("exp/x.yaml", toyConfig("", "    systems: [../my_robot]\n"));
  const Config c = ExperimentFile::load(cfg.string(), kSuiteRobots).tier("quick");
  c.validate(toySchema(), "toy");
  EXPECT_EQ(c.getRobots("systems"), std::vector<std::string>{"../my_robot"});
  const ResolvedRobot r = c.resolveRobot("../my_robot");
  EXPECT_EQ(r.name, "my_robot");
  EXPECT_EQ(fs::path(r.dir), fs::canonical(dir.path() / "my_robot"));
  EXPECT_EQ(c.robotModelFile("../my_robot"), (fs::canonical(dir.path() / "my_robot") / "model.yaml").string());
  // A plain name is not a path; the error points at the directory next to the config.
  fs::create_directories(dir.path() / "exp2");
  copyPendulum(dir.path() / "exp2", "mine");
  const fs::path cfg2 = dir.write("exp2/y.yaml", toyConfig("", "    systems: [mine]\n"));
  expectThrowWith([&] { ExperimentFile::load(cfg2.string(), kSuiteRobots).tier("quick").validate(toySchema(), "toy"); },
                  {"tiers.quick.systems[0]: unknown robot 'mine'", kSuiteRobots, "write './mine'"});
}

TEST(Robots, NamesAreLookedUpAlongTheSearchPathInOrder) {
  ScratchDir dir;
  copyPendulum(dir.path() / "first", "pendulum");  // shadows the suite's pendulum
  copyPendulum(dir.path() / "second", "only_here");
  const RobotSearchPath path(std::vector<std::string>{(dir.path() / "first").string(), (dir.path() / "second").string(),
                                                      kSuiteRobots});
  const Config c = ExperimentFile::parse(toyConfig("", "    systems: [pendulum, only_here, acrobot]\n"), "x.yaml", path)
                       .tier("quick");
  c.validate(toySchema(), "toy");
  c.getRobots("systems");
  EXPECT_EQ(fs::path(c.resolveRobot("pendulum").dir), fs::canonical(dir.path() / "first" / "pendulum"));
  EXPECT_EQ(fs::path(c.resolveRobot("only_here").dir), fs::canonical(dir.path() / "second" / "only_here"));
  EXPECT_EQ(fs::path(c.resolveRobot("acrobot").dir), fs::canonical(fs::path(kSuiteRobots) / "acrobot"));
  EXPECT_EQ(c.robotsResolved().size(), 3u);
  // The runner's search path: --robots, then $DIRCON_ROBOTS (':'-separated), then the suite's.
  const EnvVar env("DIRCON_ROBOTS", (dir.path() / "second").string() + ":" + (dir.path() / "first").string());
  const RobotSearchPath runner = robotSearchPath({"/cli/dir"});
  EXPECT_EQ(runner.dirs, (std::vector<std::string>{"/cli/dir", (dir.path() / "second").string(),
                                                   (dir.path() / "first").string(), defaultRobotsDir()}));
}

TEST(Robots, AUserDirectoryOutsideTheRepositoryRunsWithResultsInIt) {
  ScratchDir dir;
  copyPendulum(dir.path() / "lab_robots", "lab_pendulum");
  copyPendulum(dir.path(), "arm");
  const fs::path cfg = dir.write("study.yaml", toyConfig("", "    systems: [./arm, lab_pendulum]\n"));
  std::string out, err;
  ASSERT_EQ(cli({"run", cfg.string(), "--robots", (dir.path() / "nothing_here_is_a_dir").string()}, &out, &err), 1);
  EXPECT_TRUE(contains(err, "--robots")) << err;
  ASSERT_EQ(cli({"run", cfg.string(), "--robots", (dir.path() / "lab_robots").string(), "--robots", kSuiteRobots},
                &out, &err),
            0)
      << err;
  const fs::path results = dir.path() / "results" / "study";  // next to the config, not the suite's results/
  // Only the suite's own experiments/ write to the suite's results/ by default (not, say, a build directory).
  const std::string src = DIRCON_SOURCE_DIR;
  EXPECT_EQ(defaultResultsDir(src + "/experiments/convergence_order.yaml"), defaultResultsDir());
  EXPECT_EQ(fs::path(defaultResultsDir(src + "/build/scratch/x.yaml")), fs::weakly_canonical(src) / "build/scratch/results");
  ASSERT_TRUE(fs::is_regular_file(results / "metrics.json")) << out;
  const json p = readJsonFile(results / "provenance.json", "provenance");
  const json arm = p.at("robots").at("./arm");
  EXPECT_EQ(fs::path(arm.at("path").get<std::string>()), fs::canonical(dir.path() / "arm"));
  const std::string model = readTextFile(dir.path() / "arm" / "model.yaml", "model");
  const std::string urdf = readTextFile(dir.path() / "arm" / "pendulum.urdf", "urdf");
  EXPECT_EQ(arm.at("files").at("model.yaml"), sha256Hex(model));
  EXPECT_EQ(arm.at("files").at("pendulum.urdf"), sha256Hex(urdf));
  EXPECT_EQ(arm.at("model_sha256"), sha256Hex(std::string("model.yaml") + '\0' + model + '\0' + "pendulum.urdf" + '\0' +
                                              urdf + '\0'));
  EXPECT_EQ(fs::path(p.at("robots").at("lab_pendulum").at("path").get<std::string>()),
            fs::canonical(dir.path() / "lab_robots" / "lab_pendulum"));
  // The metric labels use the robot's name, not the path.
  EXPECT_TRUE(readJsonFile(results / "metrics.json", "m").contains("arm.dircon.error.N=4"));
  // The config is outside any git checkout: provenance and `dircon check` say so.
  EXPECT_EQ(p.at("config_sha256"), sha256Hex(toyConfig("", "    systems: [./arm, lab_pendulum]\n")));
  EXPECT_FALSE(p.at("config_git").at("tracked").get<bool>());
  const auto why = p.at("modified_tree").get<std::vector<std::string>>();
  EXPECT_NE(std::find(why.begin(), why.end(), "the config file is not tracked by git"), why.end()) << p["modified_tree"];
  EXPECT_TRUE(contains(out, "note: run from a modified tree: the config file is not tracked by git")) << out;
}

// --------------------------------------------------------- provenance ----

TEST(Provenance, BuildCommitConfigGitStateAndModifiedTreeReasons) {
  const json b = buildCommit();
  EXPECT_TRUE(std::regex_match(b.at("commit").get<std::string>(), std::regex("[0-9a-f]{40}"))) << b;
  EXPECT_TRUE(b.at("dirty").is_boolean()) << b;
  const json tracked = fileGitState(std::string(DIRCON_SOURCE_DIR) + "/experiments/convergence_order.yaml");
  EXPECT_TRUE(tracked.at("tracked").get<bool>()) << tracked;
  EXPECT_TRUE(tracked.at("unmodified").is_boolean()) << tracked;
  ScratchDir dir;
  EXPECT_FALSE(fileGitState(dir.write("a.yaml", "x: 1\n").string()).at("tracked").get<bool>());
  EXPECT_EQ(sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");  // FIPS 180-2 B.1
  const std::string c1(40, 'a'), c2(40, 'b');
  const json clean = {{"git", {{"commit", c1}, {"dirty", false}}},
                      {"build", {{"commit", c1}, {"dirty", false}}},
                      {"config_git", {{"tracked", true}, {"unmodified", true}}}};
  EXPECT_TRUE(modifiedTreeReasons(clean).empty());
  json dirty = clean;
  dirty["git"]["dirty"] = true;
  dirty["build"]["commit"] = c2;
  dirty["config_git"]["unmodified"] = false;
  const auto why = modifiedTreeReasons(dirty);
  ASSERT_EQ(why.size(), 3u);
  EXPECT_TRUE(contains(why[0], "modified at run time"));
  EXPECT_TRUE(contains(why[1], "built at commit bbbbbbbbbbbb but ran in a tree at aaaaaaaaaaaa"));
  EXPECT_TRUE(contains(why[2], "uncommitted changes"));
  EXPECT_TRUE(modifiedTreeReasons(json::object()).empty());  // an older record without the fields
}

// ------------------------------------------------------------ schemas ----

TEST(Schema, TheSchemaFileMatchesTheCsvHeaderAndCarriesUnits) {
  ScratchDir dir;
  std::ostringstream out;
  RunOptions o;
  o.config_path = dir.write("toy_run.yaml", toyConfig()).string();
  const RunSummary s = runExperiment(o, toyRegistry(), out);
  const json schema = readJsonFile(s.results_dir / "sweep.schema.json", "schema");
  const std::string csv = readTextFile(s.results_dir / "sweep.csv", "csv");
  std::string header;
  for (const auto& c : schema.at("columns")) header += (header.empty() ? "" : ",") + c.at("name").get<std::string>();
  EXPECT_EQ(csv.substr(0, csv.find('\n')), header);
  EXPECT_EQ(schema.at("columns").at(3), (json{{"name", "h"}, {"unit", "s"}, {"meaning", "knot spacing 1/N"}}));
  EXPECT_EQ(schema.at("table"), "sweep");
  // Declaring a table twice, or a column twice, is a registration error.
  Registry r;
  expectThrowWith<dircon::ArgumentError>(
      [&] { r.add(Experiment{"x", {}, toyRun, {{"t", {{"a", "", ""}}, ""}, {"t", {{"b", "", ""}}, ""}}}); },
      {"declares table 't' twice"});
  expectThrowWith<dircon::ArgumentError>([&] { r.add(Experiment{"y", {}, toyRun, {{"t", {{"a", "", ""}, {"a", "", ""}}, ""}}}); },
                                         {"duplicate column 'a'"});
}

// ---------------------------------------------------------- baselines ----

TEST(Baseline, ADirectionTurnsAnImprovementIntoANoteAndARegressionStillFails) {
  Baseline b{"toy", "quick", {}, std::nullopt};
  b.metrics["err"] = {1.0, 0.1, 0.0, Direction::kLowerIsBetter};
  b.metrics["order"] = {4.0, 0.1, 0.0, Direction::kHigherIsBetter};
  b.metrics["two"] = {1.0, 0.1, 0.0};
  const auto check = [&](double err, double order, double two) {
    return checkAgainstBaseline(RunResults{"toy", "quick", {{"err", err}, {"order", order}, {"two", two}}, {}, std::nullopt}, b);
  };
  const CheckReport better = check(0.5, 4.5, 1.05);
  EXPECT_TRUE(better.passed()) << better.text();
  EXPECT_EQ(better.improvedCount(), 2u);
  EXPECT_TRUE(contains(better.text(), "IMPROVED")) << better.text();
  EXPECT_TRUE(contains(better.text(), "improved (lower_is_better), update the baseline")) << better.text();
  EXPECT_FALSE(check(1.5, 4.0, 1.0).passed());  // lower is better, and it got higher
  EXPECT_FALSE(check(1.0, 3.5, 1.0).passed());  // higher is better, and it got lower
  EXPECT_FALSE(check(1.0, 4.0, 0.5).passed());  // two-sided: any change beyond the tolerance fails
  ScratchDir dir;
  const fs::path file = dir.path() / "b.json";
  writeBaseline(b, file);
  const Baseline back = readBaseline(file);
  EXPECT_EQ(back.metrics.at("err").direction, Direction::kLowerIsBetter);
  EXPECT_EQ(back.metrics.at("order").direction, Direction::kHigherIsBetter);
  EXPECT_EQ(back.metrics.at("two").direction, Direction::kTwoSided);
  EXPECT_FALSE(readJsonFile(file, "b")["metrics"]["two"].contains("direction"));  // the default is not written
  // makeBaseline keeps the direction of an existing metric.
  const Baseline remade = makeBaseline(RunResults{"toy", "quick", {{"err", 0.5}}, {}, std::nullopt}, back, 1e-12, 1e-6);
  EXPECT_EQ(remade.metrics.at("err").direction, Direction::kLowerIsBetter);
  const fs::path bad = dir.write("bad.json", R"({"experiment": "toy", "tier": "quick",
      "metrics": {"a": {"value": 1, "abs_tol": 0, "rel_tol": 0, "direction": "up"}}})");
  expectThrowWith([&] { readBaseline(bad); }, {"bad.json: metrics.a.direction: expected one of two_sided"});
}

TEST(Baseline, AnEmptyBaselineIsNeitherWrittenNorCheckedAgainst) {
  ScratchDir dir;
  expectThrowWith([&] { makeBaseline(RunResults{"toy", "quick", {}, {}, std::nullopt}, std::nullopt, 0, 0); },
                  {"the run (experiment 'toy', tier 'quick') has no metrics; refusing to write an empty baseline"});
  const fs::path empty = dir.write("e.json", R"({"experiment": "toy", "tier": "quick", "metrics": {}})");
  expectThrowWith([&] { readBaseline(empty); }, {"e.json: metrics: no metrics"});
  const CheckReport rep = checkAgainstBaseline(RunResults{"toy", "quick", {{"a", 1}}, {}, std::nullopt}, Baseline{"toy", "quick", {}, std::nullopt});
  EXPECT_FALSE(rep.passed());
  EXPECT_TRUE(contains(rep.text(), "the baseline has no metrics")) << rep.text();
}

TEST(Json, DuplicateKeysAreErrorsWithTheirPath) {
  ScratchDir dir;
  expectThrowWith([&] { readJsonFile(dir.write("a.json", R"({"x": 1, "y": 2, "x": 3})"), "a"); }, {"a.json: x: duplicate key"});
  expectThrowWith([&] { readJsonFile(dir.write("b.json", R"({"m": {"p": 1, "q": {"r": 1}, "p": 2}})"), "b"); },
                  {"b.json: m.p: duplicate key"});
  EXPECT_NO_THROW(readJsonFile(dir.write("c.json", R"({"m": {"p": 1}, "n": {"p": 1}, "l": [{"p": 1}, {"p": 2}]})"), "c"));
  // A results directory's metrics.json is read through it.
  const fs::path run = dir.path() / "run";
  fs::create_directories(run);
  std::ofstream(run / "metrics.json") << R"({"a.b": 1, "a.b": 2})";
  std::ofstream(run / "provenance.json") << R"({"experiment": "toy", "tier": "quick"})";
  expectThrowWith([&] { readResults(run); }, {"metrics.json: a.b: duplicate key"});
}

// ------------------------------------------------- list validation ----

TEST(Config, RepeatedValuesAndBadMetricNamesAreFoundUpFront) {
  const Schema schema = {
      ParamSpec("N", ParamType::kInts).positive().nonEmpty().distinct(),
      ParamSpec("methods", ParamType::kStrings).distinct().metricName(),
      ParamSpec("systems", ParamType::kMapList)
          .nonEmpty()
          .distinctBy({"name", "robot"})
          .withFields({ParamSpec("name", ParamType::kString).optional().metricName(),
                       ParamSpec("robot", ParamType::kRobot).metricName()}),
  };
  const auto validate = [&](const std::string& params) {
    ExperimentFile::parse("experiment: toy\nparams:\n" + params + "tiers: {quick: {}, full: {}}\n", "x.yaml", kSuiteRobots)
        .tier("quick")
        .validate(schema, "toy");
  };
  const std::string sys = "  systems: [{robot: pendulum}, {robot: acrobot}]\n";
  EXPECT_NO_THROW(validate("  N: [1, 2]\n  methods: [a, b]\n" + sys));
  expectThrowWith([&] { validate("  N: [1, 2, 1]\n  methods: [a]\n" + sys); }, {"x.yaml: params.N[2]: duplicate value 1 (also at [0])"});
  expectThrowWith([&] { validate("  N: []\n  methods: [a]\n" + sys); }, {"params.N: expected a non-empty list"});
  expectThrowWith([&] { validate("  N: [1]\n  methods: [a, a]\n" + sys); }, {"params.methods[1]: duplicate value 'a'"});
  expectThrowWith([&] { validate("  N: [1]\n  methods: [a b]\n" + sys); }, {"params.methods[0]: 'a b' is not usable in a metric name"});
  expectThrowWith([&] { validate("  N: [1]\n  methods: [a]\n  systems: []\n"); }, {"params.systems: expected a non-empty list"});
  expectThrowWith([&] { validate("  N: [1]\n  methods: [a]\n  systems: [{robot: pendulum}, {robot: pendulum}]\n"); },
                  {"params.systems[1]: duplicate entry 'pendulum' (also at [0]); give each a distinct 'name'"});
  EXPECT_NO_THROW(validate("  N: [1]\n  methods: [a]\n  systems: [{robot: pendulum}, {name: p2, robot: pendulum}]\n"));
  expectThrowWith([&] { validate("  N: [1]\n  methods: [a]\n  systems: [{name: my pendulum, robot: pendulum}]\n"); },
                  {"params.systems[0].name: 'my pendulum' is not usable in a metric name"});
}

// ---------------------------------------------------------------- CLI ----

TEST(Cli, EveryCommandHasHelpListingItsOptions) {
  const std::map<std::string, std::vector<std::string>> options = {{"run", {"--tier", "--out", "--seed", "--robots"}},
                                                                   {"check", {"--baseline"}},
                                                                   {"baseline", {"--out", "--abs-tol", "--rel-tol"}},
                                                                   {"list", {"--results", "--baselines"}}};
  for (const auto& [command, opts] : options) {
    for (const auto& args : {std::vector<std::string>{command, "--help"}, std::vector<std::string>{command, "-h"},
                             std::vector<std::string>{"help", command}}) {
      std::string out;
      EXPECT_EQ(cli(args, &out), 0) << command;
      EXPECT_TRUE(contains(out, "usage: dircon " + command)) << out;
      for (const auto& o : opts) EXPECT_TRUE(contains(out, o)) << command << " help lacks " << o << ":\n" << out;
    }
  }
  std::string out, err;
  EXPECT_EQ(cli({"run", "x.yaml", "--seed", "1", "--seed", "2"}, &out, &err), 2);
  EXPECT_TRUE(contains(err, "option --seed given twice")) << err;
  EXPECT_TRUE(contains(err, "usage: dircon run")) << err;  // the command's own help follows a usage error
}

TEST(Cli, ListShowsKindsConfigsAndStoredResultsWithTheirVerdict) {
  ScratchDir dir;
  const fs::path configs = dir.path() / "study";
  fs::create_directories(configs);
  const fs::path cfg = dir.write("study/toy_run.yaml", toyConfig());
  dir.write("study/broken.yaml", "experiment: toy\n");
  dir.write("study/typo.yaml", toyConfig("  amplitud: 1\n"));
  std::string out, err;
  ASSERT_EQ(cli({"run", cfg.string()}, &out, &err), 0) << err;
  const fs::path results = configs / "results";
  ASSERT_EQ(cli({"baseline", (results / "toy_run").string(), "--out", (results / "baselines" / "toy_run.quick.json").string()},
                &out, &err),
            0)
      << err;
  ASSERT_EQ(cli({"list", configs.string()}, &out, &err), 0) << err;
  for (const std::string& want : std::vector<std::string>{"experiment kinds", "  toy\n", "amplitude (positive number)", "table sweep.csv",
                                  "h [s]: knot spacing 1/N", "configs in " + configs.string(),
                                  "toy_run.yaml: experiment toy, tiers quick, full", "broken.yaml: INVALID", "typo.yaml: INVALID: ", "params.amplitud: unknown key",
                                  "results in " + results.string(), "toy_run: toy, tier quick",
                                  "baseline: PASS (toy_run.quick.json: 4/4 within tolerance)",
                                  "modified tree: the config file is not tracked by git"})
    EXPECT_TRUE(contains(out, want)) << "missing '" << want << "' in:\n" << out;
  // `dircon check` says the run is not from a committed state (a note, not a failure).
  ASSERT_EQ(cli({"check", (results / "toy_run").string(), "--baseline", (results / "baselines" / "toy_run.quick.json").string()},
                &out, &err),
            0)
      << err;
  EXPECT_TRUE(contains(out, "note: run from a modified tree: the config file is not tracked by git")) << out;
  // A changed result fails its baseline in the listing too.
  json m = readJsonFile(results / "toy_run" / "metrics.json", "m");
  m["toy.random"] = m["toy.random"].get<double>() + 1;
  std::ofstream(results / "toy_run" / "metrics.json") << m.dump();
  ASSERT_EQ(cli({"list", configs.string()}, &out, &err), 0) << err;
  EXPECT_TRUE(contains(out, "baseline: FAIL (toy_run.quick.json: 3/4")) << out;
}

// ------------------------------------------------------ memory budget ----

TEST(MemoryBudget, SizesBeyondTheBoundSayHowMuchTheyWouldNeed) {
  EXPECT_EQ(formatBytes(800), "800 B");
  EXPECT_EQ(formatBytes(1.5 * 1024 * 1024), "1.5 MiB");
  EXPECT_EQ(formatBytes(kMaxRunBytes), "4 GiB");
  MemoryEstimate small;
  small.add("table", 1000, 8);
  EXPECT_EQ(small.excess(), "");
  MemoryEstimate big;
  big.add("reference", 2.0 * 2147483649.0 * 6, 8);  // counts beyond int, summed in double
  big.add("nlp", 1e9, 16);
  EXPECT_DOUBLE_EQ(big.bytes(), 2.0 * 2147483649.0 * 6 * 8 + 16e9);
  const std::string why = big.excess();
  EXPECT_TRUE(contains(why, "would need about 207 GiB (reference 192 GiB, nlp 14.9 GiB), more than the bound of 4 GiB"))
      << why;
}

namespace {

// `inertia_repair: balance` changes the model: provenance records the mode,
// every repaired link with its principal moments, and the load warnings.
TEST(Provenance, RecordsTheInertiaRepairAndTheLoadWarningsOfARobot) {
  const std::string dir = std::string(DIRCON_SOURCE_DIR) + "/tests/multibody/urdf_patterns";
  const json r = robotProvenance({"talos", dir, dir + "/talos_reduced_pattern.yaml"});
  EXPECT_EQ(r.at("inertia_repair").at("mode"), "balance");
  const json links = r.at("inertia_repair").at("links");
  ASSERT_EQ(links.size(), 2u) << r.dump();
  EXPECT_EQ(links[0].at("link"), "gripper_left_inner_double_link");
  EXPECT_NEAR(links[0].at("moments_before")[2].get<double>(), 2.32e-4, 1e-18);
  EXPECT_NEAR(links[0].at("moments_after")[2].get<double>(), 2.32e-4 - 6.4e-6 / 3, 1e-15);
  ASSERT_EQ(r.at("load_warnings").size(), 2u);
  EXPECT_TRUE(contains(r["load_warnings"][0].get<std::string>(), "inertia_repair: balance")) << r.dump();
  const json plain = robotProvenance({"pendulum", kSuiteRobots + "/pendulum", kSuiteRobots + "/pendulum/model.yaml"});
  EXPECT_EQ(plain.at("inertia_repair").at("mode"), "none");
  EXPECT_TRUE(plain.at("inertia_repair").at("links").empty());
  EXPECT_TRUE(plain.at("load_warnings").empty());
}

}  // namespace
