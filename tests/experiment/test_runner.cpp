// Runner: results layout, atomic writing, seeding, provenance, CLI errors.
#include "experiment/runner.h"

#include <dlfcn.h>

#include <filesystem>
#include <regex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "experiment/cli.h"
#include "experiment/files.h"
#include "experiment/provenance.h"
#include "test_util.h"
#include "trajectory/trajectory_file.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;
using nlohmann::json;

namespace {
RunOptions options(const ScratchDir& dir, const fs::path& config, std::string tier = "quick") {
  RunOptions o;
  o.config_path = config.string();
  o.tier = std::move(tier);
  o.out_dir = (dir.path() / "results").string();
  return o;
}


json readJson(const fs::path& p) { return readJsonFile(p, "test file"); }
}  // namespace

TEST(Runner, WritesMetricsTablesFailuresAndLog) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  const RunSummary s = runExperiment(options(dir, dir.write("toy_run.yaml", toyConfig())), reg, out);
  EXPECT_EQ(s.results_dir, dir.path() / "results" / "toy_run");
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{"toy_run"});  // no staging dir left
  EXPECT_EQ(listDir(s.results_dir),
            (std::vector<std::string>{"failures.json", "log.txt", "metrics.json", "provenance.json", "sweep.csv",
                                      "sweep.schema.json"}));
  const json m = readJson(s.results_dir / "metrics.json");
  // error = amplitude h^2 = 2 / 16 for N = 4, exactly representable.
  EXPECT_EQ(m.at("pendulum.dircon.error.N=4").get<double>(), 0.125);
  EXPECT_EQ(m.at("toy.solver.tol").get<double>(), 1e-8);
  EXPECT_FALSE(m.contains("pendulum.dircon.error.N=1000"));  // failed sub-run: not a result
  for (const auto& [k, v] : m.items()) EXPECT_TRUE(v.is_number()) << k;
  const json f = readJson(s.results_dir / "failures.json");
  ASSERT_EQ(f.size(), 1u);
  EXPECT_EQ(f[0]["name"], "pendulum.dircon.error.N=1000");
  EXPECT_EQ(f[0]["reason"], "solver failed");
  const std::string csv = readTextFile(s.results_dir / "sweep.csv", "csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "system,method,N,h,error,status");
  EXPECT_NE(csv.find("pendulum,dircon,4,0.25,0.125,ok\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("pendulum,dircon,1000,0.001,nan,solver failed\n"), std::string::npos) << csv;
  EXPECT_NE(readTextFile(s.results_dir / "log.txt", "log").find("FAILED pendulum.dircon.error.N=1000"), std::string::npos);
  EXPECT_NE(out.str().find("seed 42 (config)"), std::string::npos) << out.str();
  EXPECT_EQ(s.failures, 1u);
}

TEST(Runner, ExperimentThrowingMidwayLeavesNothingAndKeepsOldResults) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  // First a crash with no previous results: nothing at all remains.
  const fs::path crash = dir.write("toy_run.yaml", toyConfig("  throw_midway: true\n"));
  EXPECT_THROW(runExperiment(options(dir, crash), reg, out), std::runtime_error);
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{});
  // Then a good run, then a crash: the good results survive untouched.
  const fs::path good = dir.write("toy_run.yaml", toyConfig());
  const RunSummary s = runExperiment(options(dir, good), reg, out);
  const std::string before = readTextFile(s.results_dir / "metrics.json", "metrics");
  dir.write("toy_run.yaml", toyConfig("  throw_midway: true\n"));
  EXPECT_THROW(runExperiment(options(dir, crash), reg, out), std::runtime_error);
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{"toy_run"});
  EXPECT_EQ(readTextFile(s.results_dir / "metrics.json", "metrics"), before);
  EXPECT_EQ(readJson(s.results_dir / "provenance.json")["config_text"], toyConfig());
}

TEST(Runner, RerunReplacesResultsAtomically) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  const fs::path cfg = dir.write("toy_run.yaml", toyConfig());
  runExperiment(options(dir, cfg, "full"), reg, out);
  const RunSummary s = runExperiment(options(dir, cfg, "full"), reg, out);
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{"toy_run"});
  EXPECT_EQ(readJson(s.results_dir / "provenance.json")["tier"], "full");
  EXPECT_TRUE(readJson(s.results_dir / "metrics.json").contains("pendulum.dircon.error.N=16"));
}

TEST(Runner, AnotherTierNeverReplacesStoredResults) {
  // A quick run into the directory of stored full-tier results is refused
  // before anything runs; the stored results stay as they were.
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  const fs::path cfg = dir.write("toy_run.yaml", toyConfig());
  const RunSummary full = runExperiment(options(dir, cfg, "full"), reg, out);
  const std::string before = readJson(full.results_dir / "provenance.json").dump();
  try {
    runExperiment(options(dir, cfg, "quick"), reg, out);
    FAIL() << "a quick run replaced the full-tier results";
  } catch (const dircon::InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'full' tier"), std::string::npos) << msg;
    EXPECT_NE(msg.find("--out"), std::string::npos) << msg;
  }
  EXPECT_EQ(readJson(full.results_dir / "provenance.json").dump(), before);
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{"toy_run"});
}

namespace {
/// The toy with a check beyond its schema, as the real experiments have
/// (robots, names, bounds across keys): amplitude below 100, every key read.
Registry checkedToyRegistry() {
  Registry r;
  const auto check = [](const Config& cfg) {
    if (cfg.getDouble("amplitude", Sign::kPositive) >= 100) cfg.invalid("amplitude", "", "must be below 100");
    cfg.getInts("N", Sign::kPositive);
    for (const auto& robot : cfg.getRobots("systems")) cfg.robotName(robot);
    cfg.getString("method");
    if (cfg.has("solver")) {
      cfg.child("solver").getDouble("tol");
      cfg.child("solver").getBool("verbose");
    }
    if (cfg.has("throw_midway")) cfg.getBool("throw_midway");
    if (cfg.has("tags")) cfg.getStrings("tags");
  };
  r.add(Experiment{"toy", toySchema(), toyRun, toyTables(), check});
  return r;
}
}  // namespace

// Issue 23: a quick run refuses mistakes in tiers.full that only the
// experiment's own check finds (not the schema), and `dircon list` says so.
TEST(Runner, EveryTierIsCheckedBeforeAnyTierRuns) {
  ScratchDir dir;
  const Registry reg = checkedToyRegistry();
  std::ostringstream out;
  ASSERT_NO_THROW(runExperiment(options(dir, dir.write("good.yaml", toyConfig())), reg, out));
  const fs::path big = dir.write("big.yaml", toyConfig() + "    amplitude: 100.0\n");  // in tiers.full
  expectThrowWith([&] { runExperiment(options(dir, big), reg, out); }, {"big.yaml: tiers.full.amplitude: must be below 100"});
  const fs::path robot = dir.write("robot.yaml", toyConfig() + "    systems: [no_such_robot]\n");
  expectThrowWith([&] { runExperiment(options(dir, robot), reg, out); }, {"tiers.full.systems", "no_such_robot"});
  const fs::path unread = dir.write("unread.yaml", toyConfig() + "    unused_option: x\n");
  expectThrowWith([&] { runExperiment(options(dir, unread), reg, out); }, {"tiers.full.unused_option: key was never read"});
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{"good"});
  // Without the check only the schema is validated: the quick tier runs.
  EXPECT_NO_THROW(runExperiment(options(dir, big), toyRegistry(), out));
  // `dircon list` calls them invalid, with the run's reason.
  std::ostringstream list, err;
  ASSERT_EQ(runCli({"list", dir.path().string(), "--results", (dir.path() / "results").string()}, reg, list, err), 0)
      << err.str();
  for (const std::string& want : std::vector<std::string>{"good.yaml: experiment toy", "big.yaml: INVALID: " + big.string() + ": tiers.full.amplitude",
                                 "robot.yaml: INVALID: ", "unread.yaml: INVALID: "})
    EXPECT_NE(list.str().find(want), std::string::npos) << "missing '" << want << "' in:\n" << list.str();
}

// Issue 23: what a run replaces. Another tier's results, results it cannot
// read (a damaged metrics.json) or a directory not of results only with
// --replace; a regular file never.
TEST(Runner, RefusesToReplaceWhatItCannotReadUnlessTold) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  const fs::path cfg = dir.write("toy_run.yaml", toyConfig());
  const fs::path results = dir.path() / "results" / "toy_run";
  runExperiment(options(dir, cfg, "full"), reg, out);
  std::ofstream(results / "metrics.json") << "{\"pendulum.dircon";  // damaged
  for (const char* tier : {"quick", "full"})
    expectThrowWith([&] { runExperiment(options(dir, cfg, tier), reg, out); },
                    {results.string() + ": cannot be read as a results directory", "metrics.json", "--replace"});
  EXPECT_EQ(readTextFile(results / "metrics.json", "m"), "{\"pendulum.dircon");
  RunOptions forced = options(dir, cfg, "quick");
  forced.replace = true;
  EXPECT_EQ(readJson(runExperiment(forced, reg, out).results_dir / "provenance.json")["tier"], "quick");
  forced.tier = "full";  // another tier's readable results, with --replace
  EXPECT_EQ(readJson(runExperiment(forced, reg, out).results_dir / "provenance.json")["tier"], "full");
  // A directory of something else.
  fs::remove_all(results);
  fs::create_directories(results);
  dir.write("results/toy_run/notes.txt", "mine");
  expectThrowWith([&] { runExperiment(options(dir, cfg), reg, out); }, {"cannot be read as a results directory"});
  // A regular file where the results directory would go, even with --replace.
  fs::remove_all(results);
  dir.write("results/toy_run", "a file");
  forced.tier = "quick";
  for (const RunOptions& o : {options(dir, cfg), forced})
    expectThrowWith([&] { runExperiment(o, reg, out); }, {results.string() + ": is not a results directory but a regular file"});
  EXPECT_EQ(readTextFile(results, "f"), "a file");
  // The flag on the command line takes no value.
  fs::remove(results);
  std::ostringstream o, err;
  const std::string out_dir = (dir.path() / "results").string();
  EXPECT_EQ(runCli({"run", cfg.string(), "--out", out_dir, "--tier", "full"}, reg, o, err), 0) << err.str();
  EXPECT_EQ(runCli({"run", cfg.string(), "--out", out_dir}, reg, o, err), 1);
  EXPECT_EQ(runCli({"run", cfg.string(), "--out", out_dir, "--replace"}, reg, o, err), 0) << err.str();
  EXPECT_EQ(runCli({"run", cfg.string(), "--out", out_dir, "--replace=yes"}, reg, o, err), 2);
  EXPECT_NE(err.str().find("option --replace takes no value"), std::string::npos) << err.str();
}

TEST(Runner, ConfigErrorsAndUnreadKeysWriteNothing) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  const fs::path typo = dir.write("a.yaml", toyConfig() + "  paper:\n    amplitud: 3\n");
  expectThrowWith([&] { runExperiment(options(dir, typo), reg, out); },
                  {typo.string() + ": tiers.paper.amplitud: unknown key for experiment 'toy'"});
  const fs::path unread = dir.write("b.yaml", toyConfig("  unused_option: x\n"));
  expectThrowWith([&] { runExperiment(options(dir, unread), reg, out); }, {"params.unused_option: key was never read"});
  const fs::path kind = dir.write("c.yaml", "experiment: nope\ntiers: {quick: {}, full: {}}\n");
  expectThrowWith([&] { runExperiment(options(dir, kind), reg, out); },
                  {"c.yaml: experiment: unknown experiment kind 'nope' (registered: toy)"});
  expectThrowWith([&] { runExperiment(options(dir, dir.path() / "missing.yaml"), reg, out); },
                  {"missing.yaml: cannot open the experiment file"});
  EXPECT_EQ(listDir(dir.path() / "results"), std::vector<std::string>{});
}

TEST(Runner, NonFiniteResultsAreRejectedUnlessMarkedFailed) {
  ScratchDir dir;
  std::ostringstream out;
  const std::vector<TableSpec> tables = {{"t", {{"x", "m", "a length"}, {"status", "", "ok or why not"}}, ""},
                                         {"u", {{"x", "m", "a length"}}, ""},
                                         {"metrics", {{"y", "1", ""}}, ""}};
  RunContext ctx("n", "quick", 1, dir.path(), out, tables);
  expectThrowWith<dircon::ArgumentError>([&] { ctx.metric("a.b", std::nan("")); }, {"metric 'a.b'", "not finite"});
  expectThrowWith<dircon::ArgumentError>([&] { ctx.metric("bad name", 1); }, {"invalid name"});
  ctx.metric("a.b", 1);
  expectThrowWith<dircon::ArgumentError>([&] { ctx.metric("a.b", 2); }, {"recorded twice"});
  ctx.fail("a.c", "diverged");
  expectThrowWith<dircon::ArgumentError>([&] { ctx.metric("a.c", 2); }, {"already recorded as failed"});
  Table& t = ctx.table("t");
  expectThrowWith<dircon::ArgumentError>([&] { t.addRow({INFINITY, "ok"}); }, {"table 't' row 0: column 'x' is not finite"});
  expectThrowWith<dircon::ArgumentError>([&] { t.addRow({1.0}); }, {"has 1 cells, expected 2"});
  t.addRow({INFINITY, "diverged"});
  EXPECT_EQ(t.rowCount(), 1u);
  Table& u = ctx.table("u");  // no status column: never a NaN
  expectThrowWith<dircon::ArgumentError>([&] { u.addRow({std::nan("")}); }, {"not finite"});
  expectThrowWith<dircon::ArgumentError>([&] { ctx.table("t"); }, {"created twice"});
  expectThrowWith<dircon::ArgumentError>([&] { ctx.table("metrics"); }, {"reserved"});
  expectThrowWith<dircon::ArgumentError>([&] { ctx.table("v"); }, {"table 'v': not declared"});
}

TEST(Runner, SeedComesFromCommandLineThenConfigAndDrivesTheRng) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  const fs::path cfg = dir.write("toy_run.yaml", toyConfig());
  const auto randomOf = [&](std::optional<std::uint64_t> seed) {
    RunOptions o = options(dir, cfg);
    o.seed = seed;
    const RunSummary s = runExperiment(o, reg, out);
    EXPECT_EQ(readJson(s.results_dir / "provenance.json")["seed"].get<std::uint64_t>(), seed ? *seed : 42u);
    return readJson(s.results_dir / "metrics.json")["toy.random"].get<double>();
  };
  const double config_seed = randomOf(std::nullopt);
  const double seed7 = randomOf(7);
  std::cout << "seeds used: 42 (config), 7 (command line)\n";
  std::mt19937_64 rng42(42);
  EXPECT_EQ(config_seed, std::uniform_real_distribution<double>(0, 1)(rng42));
  EXPECT_EQ(seed7, randomOf(7));
  EXPECT_NE(seed7, config_seed);
  EXPECT_NE(out.str().find("seed 7 (command line)"), std::string::npos);
}

TEST(Provenance, HasEveryField) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out;
  RunOptions o = options(dir, dir.write("toy_run.yaml", toyConfig()));
  o.invocation = "dircon run toy_run.yaml";
  const json p = readJson(runExperiment(o, reg, out).results_dir / "provenance.json");
  EXPECT_EQ(p["experiment"], "toy");
  EXPECT_EQ(p["name"], "toy_run");
  EXPECT_EQ(p["tier"], "quick");
  EXPECT_EQ(p["seed"], 42);
  EXPECT_EQ(p["config_text"], toyConfig());
  EXPECT_EQ(p["invocation"], "dircon run toy_run.yaml");
  EXPECT_EQ(p["failures"], 1);
  EXPECT_GE(p["wall_time_s"].get<double>(), 0.0);
  EXPECT_TRUE(std::regex_match(p["date_utc"].get<std::string>(), std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")));
  // The suite is built from a git checkout.
  EXPECT_TRUE(std::regex_match(p["git"]["commit"].get<std::string>(), std::regex("[0-9a-f]{40}"))) << p["git"];
  EXPECT_TRUE(p["git"]["dirty"].is_boolean());
  EXPECT_FALSE(p["build"]["compiler"]["id"].get<std::string>().empty());
  EXPECT_FALSE(p["build"]["compiler"]["version"].get<std::string>().empty());
  EXPECT_FALSE(p["build"]["build_type"].get<std::string>().empty());
  const std::regex version(R"(\d+\.\d+(\.\d+)?.*)");
  for (const char* dep : {"eigen", "ipopt", "sundials", "simbody", "urdfdom", "yaml-cpp", "nlohmann_json"})
    EXPECT_TRUE(p["dependencies"].contains(dep) && std::regex_match(p["dependencies"][dep].get<std::string>(), version))
        << dep << ": " << p["dependencies"];
  EXPECT_FALSE(p["machine"]["hostname"].get<std::string>().empty());
  EXPECT_NE(p["machine"]["cpu_model"].get<std::string>(), "");
  EXPECT_GE(p["machine"]["cores"].get<int>(), 1);
  for (const char* kind : {"blas", "lapack", "mumps"})
    EXPECT_TRUE(p["linear_algebra"].contains(kind) && p["linear_algebra"][kind].is_array()) << p["linear_algebra"];
  std::cout << p["dependencies"].dump() << "\n" << p["linear_algebra"].dump() << "\n" << p["machine"].dump() << "\n";
}

// The libraries Ipopt's speed depends on, as the loader mapped them: this
// framework test does not link Ipopt, so it loads the system's BLAS and
// LAPACK (whichever Debian's alternatives select) itself.
TEST(Provenance, NamesTheLoadedBlasAndLapack) {
  for (const char* soname : {"libblas.so.3", "liblapack.so.3"})
    ASSERT_NE(::dlopen(soname, RTLD_NOW | RTLD_GLOBAL), nullptr) << soname << ": " << ::dlerror();
  const nlohmann::json libs = linearAlgebraLibraries();
  std::cout << libs.dump() << "\n";
  for (const char* kind : {"blas", "lapack"}) {
    ASSERT_FALSE(libs[kind].empty()) << kind << ": " << libs;
    for (const auto& path : libs[kind]) {
      EXPECT_TRUE(std::filesystem::exists(path.get<std::string>())) << kind << ": " << path;
      EXPECT_NE(std::filesystem::path(path.get<std::string>()).filename().string().find(
                    std::string(kind) == "blas" ? "blas" : "lapack"),
                std::string::npos)
          << kind << ": " << path;
    }
  }
  EXPECT_TRUE(libs["mumps"].is_array());
}

TEST(Cli, UsageErrorsAreClear) {
  const Registry reg = toyRegistry();
  const auto run = [&](const std::vector<std::string>& args, std::string* err_text) {
    std::ostringstream out, err;
    const int rc = runCli(args, reg, out, err);
    *err_text = err.str();
    return rc;
  };
  std::string err;
  EXPECT_EQ(run({"run", "x.yaml", "--bogus", "3"}, &err), 2);
  EXPECT_NE(err.find("dircon run: unknown option '--bogus'"), std::string::npos) << err;
  EXPECT_NE(err.find("usage:"), std::string::npos);
  EXPECT_EQ(run({"run", "x.yaml", "--seed", "-4"}, &err), 2);
  EXPECT_NE(err.find("--seed: expected a non-negative integer, got '-4'"), std::string::npos) << err;
  EXPECT_EQ(run({"run", "x.yaml", "--tier"}, &err), 2);
  EXPECT_NE(err.find("option --tier needs a value"), std::string::npos) << err;
  EXPECT_EQ(run({"run"}, &err), 2);
  EXPECT_NE(err.find("missing <config.yaml>"), std::string::npos) << err;
  EXPECT_EQ(run({"check", "dir"}, &err), 2);
  EXPECT_NE(err.find("missing required option --baseline"), std::string::npos) << err;
  EXPECT_EQ(run({"frobnicate"}, &err), 2);
  EXPECT_NE(err.find("unknown command 'frobnicate'"), std::string::npos) << err;
  EXPECT_EQ(run({"baseline", "d", "--out", "b.json", "--rel-tol", "nan"}, &err), 2);
  EXPECT_NE(err.find("--rel-tol: expected a finite non-negative number"), std::string::npos) << err;
  // Input errors (not usage errors) exit 1 with the message, no usage text.
  EXPECT_EQ(run({"run", "/nonexistent/x.yaml"}, &err), 1);
  EXPECT_NE(err.find("/nonexistent/x.yaml: cannot open the experiment file"), std::string::npos) << err;
  EXPECT_EQ(err.find("usage:"), std::string::npos);
}

// The trajectory-file hook: a plan saved beside the metrics loads back, for
// that robot only; a name is saved once.
TEST(Runner, SaveTrajectoryWritesAFileBesideTheMetrics) {
  ScratchDir dir;
  std::ostringstream out;
  RunContext ctx("n", "quick", 1, dir.path(), out);
  const std::string model_file = std::string(DIRCON_ROBOTS_DIR) + "/acrobot/model.yaml";
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(3, 0.0, 1.0);
  std::vector<dircon::trajectory::Mode> modes{
      {"swing", {}, dircon::trajectory::CubicHermiteSpline(t, Eigen::MatrixXd::Ones(4, 3), Eigen::MatrixXd::Zero(4, 3)),
       dircon::trajectory::FirstOrderHold(t, Eigen::MatrixXd::Constant(1, 3, 0.5)),
       dircon::trajectory::FirstOrderHold(t, Eigen::MatrixXd(0, 3)), t}};
  const dircon::trajectory::Trajectory plan("acrobot", 2, 1, modes);
  const fs::path file = ctx.saveTrajectory("acrobot.swing", plan, model_file);
  EXPECT_EQ(file, dir.path() / "acrobot.swing.trajectory.json");
  EXPECT_EQ(ctx.trajectories(), std::vector<std::string>{"acrobot.swing"});
  const dircon::trajectory::Trajectory back = dircon::trajectory::loadTrajectory(file, model_file);
  EXPECT_EQ(back.input(0.25)(0), 0.5);
  // The terrain the plan was made on is stored when given (the figures read it back), and only then.
  const fs::path stepped =
      ctx.saveTrajectory("acrobot.step", plan, model_file, dircon::multibody::Terrain::step(0.4, 0.3));
  const auto terrain = dircon::trajectory::trajectoryTerrain(dircon::readJsonFile(stepped, "t"), stepped);
  ASSERT_TRUE(terrain.has_value());
  EXPECT_EQ(terrain->step_x, 0.4);
  EXPECT_EQ(terrain->step_height, 0.3);
  EXPECT_FALSE(dircon::trajectory::trajectoryTerrain(dircon::readJsonFile(file, "t"), file).has_value());
  expectThrowWith<dircon::ArgumentError>([&] { ctx.saveTrajectory("acrobot.swing", plan, model_file); },
                                         {"saved before"});
  expectThrowWith<dircon::ArgumentError>([&] { ctx.saveTrajectory("../x", plan, model_file); }, {"not a plain file name"});
  expectThrowWith<dircon::InputError>(
      [&] { dircon::trajectory::loadTrajectory(file, std::string(DIRCON_ROBOTS_DIR) + "/four_bar/model.yaml"); },
      {"robot.name"});
}
