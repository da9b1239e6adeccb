// Sub-runs as a resumable campaign (campaign.h, issue 20): the store that an
// interrupted run leaves, resuming from it, missing sub-runs (refused, or
// marked with --allow-missing), a campaign of another run refused, the
// worker count never changing the metrics, and the command line's checks of
// --chunk-size, --workers and the Slurm options.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <sstream>

#include "experiment/baseline.h"
#include "experiment/campaign.h"
#include "experiment/cli.h"
#include "experiment/files.h"
#include "experiment/runner.h"
#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;

namespace {

bool g_crash_after_subruns = false;

/// A kind of five sub-runs, each a value drawn from its own seed (run seed
/// and index), summed into metrics; sub-run 3 throws (a recorded failure).
/// With g_crash_after_subruns the run throws after its sub-runs (their store stays).
/// With `gate` sub-run 2 waits until that file exists (a test kills the run
/// while it waits).
void campaignRun(const Config& cfg, RunContext& ctx) {
  const std::string gate = cfg.has("tags") && !cfg.getStrings("tags").empty() ? cfg.getStrings("tags")[0] : "";
  // Every key is read (Config::checkAllUsed); only the seed matters here.
  (void)cfg.getDouble("amplitude", Sign::kPositive);
  (void)cfg.getInts("N", Sign::kPositive);
  (void)cfg.getRobots("systems");
  (void)cfg.getString("method");
  if (cfg.has("solver")) {
    (void)cfg.child("solver").getDouble("tol", Sign::kPositive);
    (void)cfg.child("solver").getBool("verbose");
  }
  const std::uint64_t seed = ctx.seed();
  const auto outcomes = ctx.subRuns(5, 2, [&](int i) -> std::string {
    if (i == 3) throw std::runtime_error("sub-run 3 does not converge");
    while (i == 2 && !gate.empty() && !fs::exists(gate)) ::usleep(10000);
    std::mt19937_64 rng(seed * 1000 + i);
    return std::to_string(std::uniform_real_distribution<double>(0, 1)(rng));
  });
  for (int i = 0; i < 5; ++i) {
    const std::string name = "campaign.subrun" + std::to_string(i);
    if (outcomes[i].ok) ctx.metric(name, std::stod(outcomes[i].output));
    else ctx.fail(name, outcomes[i].error);
  }
  if (g_crash_after_subruns) throw std::runtime_error("campaign experiment: simulated crash after the sub-runs");
}

Registry campaignRegistry() {
  Registry r;
  r.add(Experiment{"toy", toySchema(), campaignRun, toyTables()});
  return r;
}

RunOptions options(const fs::path& config, const fs::path& out) {
  RunOptions o;
  o.config_path = config.string();
  o.out_dir = out.string();
  return o;
}

std::string metricsText(const fs::path& results) { return readTextFile(results / "metrics.json", "metrics"); }

}  // namespace

TEST(Campaign, OneAndTwoWorkersGiveIdenticalMetrics) {
  ScratchDir dir;
  const fs::path cfg = dir.write("c.yaml", toyConfig());
  std::ostringstream log;
  RunOptions one = options(cfg, dir.path() / "one"), two = options(cfg, dir.path() / "two");
  one.campaign.workers = 1;
  two.campaign.workers = 2;
  runExperiment(one, campaignRegistry(), log);
  runExperiment(two, campaignRegistry(), log);
  EXPECT_EQ(metricsText(dir.path() / "one" / "c"), metricsText(dir.path() / "two" / "c"));
  const auto prov = readJsonFile(dir.path() / "two" / "c" / "provenance.json", "provenance");
  EXPECT_EQ(prov["campaign"]["workers"], 2);
  EXPECT_EQ(prov["campaign"]["computed"], 5);
  EXPECT_FALSE(prov["campaign"]["resumed"].get<bool>());
  // A committed run leaves no store behind.
  EXPECT_EQ(listDir(dir.path() / "two"), std::vector<std::string>{"c"});
}

// A run killed (SIGKILL, from the test) while sub-run 2 waits: the sub-runs it
// finished are stored, its results are not written; a plain run is refused,
// --resume computes only the rest and gives the uninterrupted run's metrics.
TEST(Campaign, AKilledRunResumesFromItsStoredSubRunsToTheSameMetrics) {
  ScratchDir dir;
  const fs::path gate = dir.path() / "gate";
  const fs::path cfg = dir.write("c.yaml", toyConfig("  tags: [" + gate.string() + "]\n"));
  fs::create_directories(dir.path() / "ref");
  const fs::path ref_cfg = dir.write("ref/c.yaml", toyConfig("  tags: []\n"));  // same name "c", no gate
  std::ostringstream log;
  runExperiment(options(ref_cfg, dir.path() / "ref_out"), campaignRegistry(), log);

  const fs::path out = dir.path() / "out";
  const fs::path store = campaignDir(out, "c") / "subruns";
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::ostringstream quiet;
    RunOptions o = options(cfg, out);
    o.campaign.workers = 1;  // in order: 0, 1 stored, then 2 waits on the gate
    try {
      runExperiment(o, campaignRegistry(), quiet);
    } catch (...) {
    }
    ::_exit(0);
  }
  while (!fs::exists(store / "0.1.json")) ::usleep(10000);  // sub-runs 0 and 1 stored, 2 waits
  ASSERT_EQ(::kill(child, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(out / "c"));
  EXPECT_EQ(listDir(store), (std::vector<std::string>{"0.0.json", "0.1.json"}));

  std::ofstream(gate) << "open";
  expectThrowWith([&] { runExperiment(options(cfg, out), campaignRegistry(), log); },
                  {campaignDir(out, "c").string(), "holds an interrupted campaign", "2 sub-runs stored", "--resume",
                   "--fresh"});
  RunOptions other_seed = options(cfg, out);
  other_seed.campaign.resume = true;
  other_seed.seed = 7;
  expectThrowWith([&] { runExperiment(other_seed, campaignRegistry(), log); },
                  {"the stored campaign is of another run (seed 42, this run 7)"});

  RunOptions resume = options(cfg, out);
  resume.campaign.resume = true;
  runExperiment(resume, campaignRegistry(), log);
  EXPECT_EQ(metricsText(out / "c"), metricsText(dir.path() / "ref_out" / "c"));
  const auto prov = readJsonFile(out / "c" / "provenance.json", "provenance");
  EXPECT_TRUE(prov["campaign"]["resumed"].get<bool>());
  EXPECT_EQ(prov["campaign"]["from_store"], 2);
  EXPECT_EQ(prov["campaign"]["computed"], 3);
  EXPECT_FALSE(fs::exists(campaignDir(out, "c")));
}

// A store with a sub-run missing (as a Slurm task that died leaves it):
// `dircon merge` refuses and names it; with --allow-missing it writes the
// results with that sub-run failed ("missing: ...") and lists it in the
// provenance. Nothing is dropped silently.
TEST(Campaign, AMissingSubRunIsRefusedOrMarkedNeverDropped) {
  ScratchDir dir;
  const fs::path cfg = dir.write("c.yaml", toyConfig());
  const fs::path out = dir.path() / "out";
  std::ostringstream log;
  g_crash_after_subruns = true;  // the run dies after its sub-runs: their store stays
  EXPECT_THROW(runExperiment(options(cfg, out), campaignRegistry(), log), std::runtime_error);
  g_crash_after_subruns = false;
  EXPECT_NE(log.str().find("its finished sub-runs are kept in"), std::string::npos) << log.str();
  EXPECT_FALSE(fs::exists(out / "c"));
  // Sub-run 3's stored failure (it threw) is a result; sub-run 1's file is lost.
  ASSERT_TRUE(fs::remove(campaignDir(out, "c") / "subruns" / "0.1.json"));
  RunOptions merge = options(cfg, out);
  merge.campaign.mode = CampaignMode::kMerge;
  expectThrowWith<MissingSubRuns>([&] { runExperiment(merge, campaignRegistry(), log); },
                                  {"1 sub-run(s) missing, no results written", "sub-run 0.1: not in the store",
                                   "--allow-missing"});
  EXPECT_FALSE(fs::exists(out / "c"));

  merge.campaign.allow_missing = true;
  runExperiment(merge, campaignRegistry(), log);
  const RunResults r = readResults(out / "c");
  EXPECT_EQ(r.failures.at("campaign.subrun1"), "missing: not in the store: no process finished it");
  EXPECT_EQ(r.failures.at("campaign.subrun3"), "sub-run 3 does not converge");
  EXPECT_EQ(r.metrics.count("campaign.subrun1"), 0u);
  EXPECT_EQ(r.metrics.size(), 3u);
  const auto prov = readJsonFile(out / "c" / "provenance.json", "provenance");
  EXPECT_EQ(prov["campaign"]["mode"], "merge");
  EXPECT_EQ(prov["campaign"]["missing"][0]["subrun"], "0.1");
  EXPECT_EQ(prov["campaign"]["from_store"], 4);
}

TEST(Campaign, MergeWithoutAStoredCampaignIsRefused) {
  ScratchDir dir;
  const fs::path cfg = dir.write("c.yaml", toyConfig());
  RunOptions merge = options(cfg, dir.path() / "out");
  merge.campaign.mode = CampaignMode::kMerge;
  std::ostringstream log;
  expectThrowWith([&] { runExperiment(merge, campaignRegistry(), log); }, {".c.campaign: no campaign to merge"});
}

// Bad command lines, refused before anything runs, naming the option.
TEST(Campaign, BadCampaignOptionsAreRefusedByName) {
  ScratchDir dir;
  const std::string cfg = dir.write("c.yaml", toyConfig()).string();
  const std::string out = (dir.path() / "out").string();
  const auto refused = [&](std::vector<std::string> args, const std::string& expected) {
    std::ostringstream o, e;
    args.insert(args.begin(), {"run", cfg, "--out", out});
    EXPECT_EQ(runCli(args, campaignRegistry(), o, e), 2) << e.str();
    EXPECT_NE(e.str().find(expected), std::string::npos) << e.str();
  };
  refused({"--slurm", "--chunk-size", "0"}, "--chunk-size: expected an integer in [1, 1000000]");
  refused({"--slurm", "--chunk-size", "-3"}, "--chunk-size: expected an integer");
  refused({"--chunk-size", "2"}, "--chunk-size needs --slurm");
  refused({"--partition", "debug"}, "--partition needs --slurm");
  refused({"--workers", "x"}, "--workers: expected an integer in [0, 1024]");
  refused({"--resume", "--fresh"}, "--resume and --fresh exclude each other");
  EXPECT_FALSE(fs::exists(out));
}
