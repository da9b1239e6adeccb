// Size budgets of the inputs and outputs of the experiment framework: a
// config, baseline or metrics file that is a device (/dev/zero) or an alias
// bomb is refused naming the file; a baseline written to a device
// (/dev/full) is refused naming it; a number beyond a double (1e999) in a
// JSON input names the file and the key; a baseline of another config is
// refused by name (experiments/README.md, "Baselines"; src/experiment/baseline.h).
#include <sstream>

#include "experiment/baseline.h"
#include "experiment/cli.h"
#include "experiment/config.h"
#include "experiment/files.h"
#include "test_util.h"

using namespace dircon::experiment;
using namespace dircon::experiment::testing;

namespace {

/// A "billion laughs" YAML block: 9 levels of 10 aliases of the level before
/// (10^9 nodes once followed), its last level under `key` at `indent`.
std::string aliasBomb(const std::string& indent, const std::string& key) {
  std::string s = indent + "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 8; ++i) {
    const std::string prev = "*l" + std::to_string(i - 1);
    s += indent + "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [" + prev;
    for (int k = 1; k < 10; ++k) s += ", " + prev;
    s += "]\n";
  }
  return s + indent + key + ": *l8\n";
}

}  // namespace

// Before the node budget, the config's bomb was refused only because no
// reader happened to walk it (an unknown key); the model file's duplicate-key
// check walked it for hours. Both now share checkYamlBudget.
TEST(InputBudget, AliasBombInAConfigIsRefusedByTheNodeBudget) {
  ScratchDir dir;
  const fs::path f = dir.write("bomb.yaml", toyConfig(aliasBomb("  ", "tags")));
  expectThrowWith([&] { ExperimentFile::load(f.string(), RobotSearchPath(DIRCON_ROBOTS_DIR)); },
                  {f.string() + ": params.l", "more than 100000 nodes", "alias"});
}

TEST(InputBudget, DevZeroAsConfigBaselineOrMetricsIsRefusedNamingTheFile) {
  expectThrowWith([&] { ExperimentFile::load("/dev/zero", RobotSearchPath(DIRCON_ROBOTS_DIR)); },
                  {"/dev/zero: the experiment file is larger than the input budget of 64 MiB"});
  expectThrowWith([&] { readBaseline("/dev/zero"); }, {"/dev/zero: the baseline file is larger than the input budget"});
  ScratchDir dir;
  fs::create_symlink("/dev/zero", dir.path() / "metrics.json");
  expectThrowWith([&] { readResults(dir.path()); }, {"metrics.json", "larger than the input budget"});
  expectThrowWith([&] { readBaseline(dir.path()); }, {dir.path().string() + ": the baseline file is a directory"});
}

TEST(InputBudget, NumberBeyondADoubleNamesTheFileAndKey) {
  ScratchDir dir;
  const fs::path f = dir.write("huge.json",
      R"({"experiment": "e", "tier": "quick", "metrics": {"m": {"value": 1e999, "abs_tol": 0, "rel_tol": 0}}})");
  expectThrowWith([&] { readBaseline(f); }, {f.string() + ": metrics.m.value: a number out of the range of a double"});
  const fs::path top = dir.write("top.json", "1e999");
  expectThrowWith([&] { readJsonFile(top, "x"); }, {top.string() + ": (top level): a number out of the range"});
}

// `dircon baseline --out /dev/full` (and any destination that is not a
// regular file) is refused naming it, before anything is read or written;
// writeTextFileAtomic refuses it too and leaves no temporary file.
TEST(InputBudget, BaselineOutToADeviceIsRefusedNamingIt) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out, err;
  const std::string cfg = dir.write("toy_run.yaml", toyConfig()).string();
  const std::string results = (dir.path() / "results").string();
  ASSERT_EQ(runCli({"run", cfg, "--out", results}, reg, out, err), 0) << err.str();
  std::ostringstream err2;
  EXPECT_EQ(runCli({"baseline", results + "/toy_run", "--out", "/dev/full"}, reg, out, err2), 1);
  EXPECT_NE(err2.str().find("/dev/full: --out: not a regular file"), std::string::npos) << err2.str();
  expectThrowWith<std::runtime_error>([&] { writeTextFileAtomic(dir.path() / "results", "x", "the baseline file"); },
                                      {"results: cannot write the baseline file: not a regular file"});
  expectThrowWith<std::runtime_error>([&] { writeTextFileAtomic(dir.path() / "no" / "such" / "b.json", "x", "the baseline file"); },
                                      {"b.json: cannot write the baseline file", "left unchanged"});
  for (const auto& name : listDir(dir.path())) EXPECT_EQ(name.find(".tmp-"), std::string::npos) << name;
  // A write that fails on the way (the device is full) names the file and the reason.
  expectThrowWith<std::runtime_error>([&] { writeTextFile("/dev/full", std::string(1 << 20, 'x'), "the metrics"); },
                                      {"/dev/full: cannot write the metrics: No space left on device"});
}

// A baseline records its config's name and hash; a check of another
// config's run (or of an edited config) fails by name, unless
// --allow-config-mismatch; a baseline without the identity (written before
// it existed) is checked with a warning.
TEST(InputBudget, BaselineOfAnotherConfigIsRefusedByName) {
  ScratchDir dir;
  const Registry reg = toyRegistry();
  std::ostringstream out, err;
  const std::string results = (dir.path() / "results").string();
  const std::string a = dir.write("toy_a.yaml", toyConfig()).string();
  const std::string b = dir.write("toy_b.yaml", toyConfig()).string();  // same text, other name
  fs::create_directories(dir.path() / "edited");
  const std::string a2 = dir.write("edited/toy_a.yaml", toyConfig("  tags: [edited]\n")).string();
  const std::vector<std::pair<std::string, std::string>> runs = {{a, results}, {b, results}, {a2, results + "/edited"}};
  for (const auto& [cfg, out_dir] : runs)
    ASSERT_EQ(runCli({"run", cfg, "--out", out_dir}, reg, out, err), 0) << err.str();
  const std::string bfile = (dir.path() / "toy_a.json").string();
  ASSERT_EQ(runCli({"baseline", results + "/toy_a", "--out", bfile}, reg, out, err), 0) << err.str();
  const Baseline base = readBaseline(bfile);
  ASSERT_TRUE(base.config);
  EXPECT_EQ(base.config->name, "toy_a");
  EXPECT_EQ(base.config->sha256.size(), 64u);
  EXPECT_EQ(runCli({"check", results + "/toy_a", "--baseline", bfile}, reg, out, err), 0) << out.str();

  std::ostringstream other;
  EXPECT_EQ(runCli({"check", results + "/toy_b", "--baseline", bfile}, reg, other, err), 1);
  EXPECT_NE(other.str().find("ERROR: baseline is for config 'toy_a', the run is of config 'toy_b'"), std::string::npos)
      << other.str();
  std::ostringstream edited;
  EXPECT_EQ(runCli({"check", results + "/edited/toy_a", "--baseline", bfile}, reg, edited, err), 1);
  EXPECT_NE(edited.str().find("ERROR: baseline is for config 'toy_a' with sha256"), std::string::npos) << edited.str();
  EXPECT_NE(edited.str().find("the config changed since the baseline"), std::string::npos) << edited.str();
  std::ostringstream allowed;
  EXPECT_EQ(runCli({"check", results + "/toy_b", "--baseline", bfile, "--allow-config-mismatch"}, reg, allowed, err), 0)
      << allowed.str();
  EXPECT_NE(allowed.str().find("warning: baseline is for config 'toy_a'"), std::string::npos) << allowed.str();

  // An older baseline without "config": checked, with a warning naming the gap.
  auto j = readJsonFile(bfile, "baseline");
  j.erase("config");
  writeTextFile(bfile, j.dump());
  std::ostringstream old;
  EXPECT_EQ(runCli({"check", results + "/toy_b", "--baseline", bfile}, reg, old, err), 0) << old.str();
  EXPECT_NE(old.str().find("warning: the baseline records no config identity (unknown"), std::string::npos) << old.str();
}
