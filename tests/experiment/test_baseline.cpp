// Baseline checker: |x - v| <= abs_tol + rel_tol |v|, missing metrics fail.
#include "experiment/baseline.h"

#include <sstream>

#include "experiment/cli.h"
#include "experiment/files.h"
#include "experiment/runner.h"
#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;

namespace {
RunResults run(std::map<std::string, double> metrics, std::map<std::string, std::string> failures = {}) {
  return RunResults{"convergence_order", "quick", std::move(metrics), std::move(failures), std::nullopt};
}
Baseline baseline() {
  Baseline b{"convergence_order", "quick", {}, std::nullopt};
  b.metrics["four_bar.dircon.order"] = {3.0, 0.1, 0.0};    // |x - 3| <= 0.1
  b.metrics["four_bar.dircon.error"] = {100.0, 0.0, 0.01};  // |x - 100| <= 1
  return b;
}
const CheckRow& row(const CheckReport& r, const std::string& name) {
  for (const auto& x : r.rows)
    if (x.name == name) return x;
  throw std::runtime_error("no row " + name);
}
}  // namespace

TEST(Baseline, PassesWithinToleranceFailsOutside) {
  const CheckReport ok = checkAgainstBaseline(run({{"four_bar.dircon.order", 3.09}, {"four_bar.dircon.error", 100.99}}), baseline());
  EXPECT_TRUE(ok.passed()) << ok.text();
  const CheckReport bad = checkAgainstBaseline(run({{"four_bar.dircon.order", 2.89}, {"four_bar.dircon.error", 100.5}}), baseline());
  EXPECT_FALSE(bad.passed());
  EXPECT_FALSE(row(bad, "four_bar.dircon.order").pass);
  EXPECT_TRUE(row(bad, "four_bar.dircon.error").pass);
  const CheckReport rel = checkAgainstBaseline(run({{"four_bar.dircon.order", 3.0}, {"four_bar.dircon.error", 98.9}}), baseline());
  EXPECT_FALSE(row(rel, "four_bar.dircon.error").pass);
  EXPECT_DOUBLE_EQ(row(rel, "four_bar.dircon.error").tolerance, 1.0);
}

TEST(Baseline, MissingMetricFailsAndFailedSubRunIsExplained) {
  const CheckReport r = checkAgainstBaseline(run({{"four_bar.dircon.order", 3.0}}), baseline());
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(row(r, "four_bar.dircon.error").note, "missing from the run");
  const CheckReport f = checkAgainstBaseline(
      run({{"four_bar.dircon.order", 3.0}}, {{"four_bar.dircon.error", "Ipopt: Maximum_Iterations_Exceeded"}}), baseline());
  EXPECT_FALSE(f.passed());
  EXPECT_NE(f.text().find("sub-run failed: Ipopt: Maximum_Iterations_Exceeded"), std::string::npos) << f.text();
}

TEST(Baseline, DiffTableIsReadableAndExtrasAreWarnings) {
  const CheckReport r = checkAgainstBaseline(
      run({{"four_bar.dircon.order", 2.5}, {"four_bar.dircon.error", 100.0}, {"pendulum.extra", 1.5}}), baseline());
  const std::string t = r.text();
  std::cout << t;
  EXPECT_NE(t.find("metric"), std::string::npos);
  EXPECT_NE(t.find("tolerance"), std::string::npos);
  // The failing row shows name, baseline, got and FAIL on one line.
  const auto line_start = t.find("four_bar.dircon.order");
  ASSERT_NE(line_start, std::string::npos);
  const std::string line = t.substr(line_start, t.find('\n', line_start) - line_start);
  for (const char* part : {" 3 ", " 2.5 ", " 0.1 ", "FAIL"}) EXPECT_NE(line.find(part), std::string::npos) << line;
  EXPECT_NE(t.find("warning: metric 'pendulum.extra' = 1.5 is not in the baseline"), std::string::npos);
  EXPECT_NE(t.find("FAIL: 1/2 metrics within tolerance"), std::string::npos);
}

TEST(Baseline, TierOrExperimentMismatchFails) {
  RunResults full = run({{"four_bar.dircon.order", 3.0}, {"four_bar.dircon.error", 100.0}});
  full.tier = "full";
  const CheckReport r = checkAgainstBaseline(full, baseline());
  EXPECT_FALSE(r.passed());
  EXPECT_NE(r.text().find("baseline is for tier 'quick', the run is tier 'full'"), std::string::npos);
}

TEST(Baseline, ReaderIsStrictAndRoundTrips) {
  ScratchDir dir;
  const fs::path f = dir.path() / "b.json";
  writeBaseline(baseline(), f);
  const Baseline b = readBaseline(f);
  EXPECT_EQ(b.tier, "quick");
  EXPECT_EQ(b.metrics.at("four_bar.dircon.error").rel_tol, 0.01);
  const fs::path neg = dir.write("neg.json",
      R"({"experiment": "e", "tier": "quick", "metrics": {"m": {"value": 1, "abs_tol": -1, "rel_tol": 0}}})");
  expectThrowWith([&] { readBaseline(neg); }, {neg.string() + ": metrics.m.abs_tol: expected a finite non-negative number"});
  const fs::path typo = dir.write("typo.json",
      R"({"experiment": "e", "tier": "quick", "metrics": {"m": {"value": 1, "abs_tol": 0, "reltol": 0}}})");
  expectThrowWith([&] { readBaseline(typo); }, {"metrics.m.reltol: unknown key"});
  const fs::path missing = dir.write("missing.json", R"({"experiment": "e", "metrics": {}})");
  expectThrowWith([&] { readBaseline(missing); }, {"missing.json: tier: missing required key"});
  expectThrowWith([&] { readBaseline(dir.write("bad.json", "{oops")); }, {"bad.json: malformed JSON"});
}

TEST(Baseline, MakeBaselineKeepsExistingTolerances) {
  const Baseline b = makeBaseline(run({{"four_bar.dircon.order", 2.95}, {"new.metric", 7.0}}), baseline(), 1e-9, 1e-3);
  EXPECT_EQ(b.metrics.at("four_bar.dircon.order").value, 2.95);
  EXPECT_EQ(b.metrics.at("four_bar.dircon.order").abs_tol, 0.1);  // kept
  EXPECT_EQ(b.metrics.at("new.metric").rel_tol, 1e-3);           // from the options
  EXPECT_EQ(b.metrics.count("four_bar.dircon.error"), 0u);       // not in the run
}

TEST(Baseline, CliRoundTripOnARealRun) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out, err;
  const std::string cfg = dir.write("toy_run.yaml", toyConfig()).string();
  const std::string results = (dir.path() / "results").string(), rdir = results + "/toy_run";
  const std::string bfile = (dir.path() / "baselines" / "toy_run.json").string();
  ASSERT_EQ(runCli({"run", cfg, "--out", results, "--seed", "5"}, reg, out, err), 0) << err.str();
  ASSERT_EQ(runCli({"baseline", rdir, "--out", bfile, "--rel-tol", "1e-9"}, reg, out, err), 0) << err.str();
  EXPECT_NE(out.str().find("warning: sub-run 'pendulum.dircon.error.N=1000' failed"), std::string::npos) << out.str();
  EXPECT_EQ(runCli({"check", rdir, "--baseline", bfile}, reg, out, err), 0) << out.str() << err.str();
  // Tighten one tolerance by hand, move the value: check fails; re-baselining keeps the hand-set tolerance.
  auto j = readJsonFile(bfile, "baseline");
  j["metrics"]["pendulum.dircon.error.N=4"] = {{"value", 0.2}, {"abs_tol", 0.001}, {"rel_tol", 0.0}};
  writeTextFile(bfile, j.dump());
  std::ostringstream out2;
  EXPECT_EQ(runCli({"check", rdir, "--baseline", bfile}, reg, out2, err), 1);
  EXPECT_NE(out2.str().find("pendulum.dircon.error.N=4"), std::string::npos);
  EXPECT_NE(out2.str().find("FAIL"), std::string::npos) << out2.str();
  ASSERT_EQ(runCli({"baseline", rdir, "--out", bfile}, reg, out, err), 0);
  const Baseline b = readBaseline(bfile);
  EXPECT_EQ(b.metrics.at("pendulum.dircon.error.N=4").abs_tol, 0.001);
  EXPECT_EQ(b.metrics.at("pendulum.dircon.error.N=4").value, 0.125);
  EXPECT_EQ(b.metrics.at("pendulum.dircon.error.N=8").rel_tol, 1e-9);
  EXPECT_EQ(runCli({"check", rdir, "--baseline", bfile}, reg, out, err), 0);
}
