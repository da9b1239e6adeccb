#include "experiment/runner.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ostream>

#include "common/error.h"
#include "experiment/baseline.h"
#include "experiment/files.h"
#include "experiment/provenance.h"

#ifndef DIRCON_SOURCE_DIR
#error "DIRCON_SOURCE_DIR must be defined by CMake"
#endif

namespace dircon::experiment {
namespace fs = std::filesystem;

std::string sourceDir() { return DIRCON_SOURCE_DIR; }

void refuseReplacement(const fs::path& destination, const std::string& kind, const std::string& tier, bool replace) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(destination, ec);
  if (!fs::exists(st)) return;
  const std::string remedy = "Give --out DIR for this run, or remove " + destination.string();
  if (!fs::is_directory(st))
    throw InputError(destination.string() + ": is not a results directory but a " +
                     (fs::is_regular_file(st) ? "regular file" : fs::is_symlink(st) ? "symbolic link" : "special file") +
                     "; this run would replace it. " + remedy);
  if (fs::is_empty(destination, ec) && !ec) return;
  const std::string forced = "; this '" + tier + "' run would replace it. " + remedy + " (or give --replace)";
  RunResults stored;
  try {
    stored = readResults(destination);
  } catch (const std::exception& e) {
    if (replace) return;
    throw InputError(destination.string() + ": cannot be read as a results directory (" + e.what() + ")" + forced);
  }
  if (replace || (stored.experiment == kind && stored.tier == tier)) return;
  throw InputError(destination.string() + " holds results of the '" + stored.tier + "' tier of experiment '" +
                   stored.experiment + "'" + forced);
}

std::string defaultResultsDir() { return (fs::path(DIRCON_SOURCE_DIR) / "results").string(); }

std::string defaultResultsDir(const std::string& config_path) {
  std::error_code ec;
  const fs::path config = fs::weakly_canonical(fs::absolute(config_path), ec);
  const fs::path suite = fs::weakly_canonical(fs::path(DIRCON_SOURCE_DIR) / "experiments", ec);
  const auto rel = config.parent_path().lexically_relative(suite);
  const bool inside = !rel.empty() && *rel.begin() != "..";
  return inside ? defaultResultsDir() : (config.parent_path() / "results").string();
}

namespace {
/// <prefix>/share/dircon/<what> if this program runs from <prefix>/bin, else "".
std::string installedDataDir(const std::string& what) {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "";
  const fs::path dir = exe.parent_path().parent_path() / "share" / "dircon" / what;
  return exe.parent_path().filename() == "bin" && fs::is_directory(dir, ec) ? dir.string() : "";
}
}  // namespace

std::string defaultRobotsDir() {
  const std::string installed = installedDataDir("robots");
  return installed.empty() ? DIRCON_ROBOTS_DIR : installed;
}

std::string defaultExperimentsDir() {
  const std::string installed = installedDataDir("experiments");
  return installed.empty() ? (fs::path(DIRCON_SOURCE_DIR) / "experiments").string() : installed;
}

RobotSearchPath robotSearchPath(const std::vector<std::string>& extra) {
  std::vector<std::string> dirs = extra;
  if (const char* env = std::getenv("DIRCON_ROBOTS")) {
    std::string list = env;
    for (size_t start = 0; start <= list.size();) {
      const size_t colon = std::min(list.find(':', start), list.size());
      if (colon > start) dirs.push_back(list.substr(start, colon - start));
      start = colon + 1;
    }
  }
  dirs.push_back(defaultRobotsDir());
  return RobotSearchPath(dirs);
}

namespace {
void writeResults(const fs::path& dir, const RunContext& ctx, const RunInfo& info) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [name, value] : ctx.metrics()) metrics[name] = value;
  writeTextFile(dir / "metrics.json", metrics.dump(2) + "\n");
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : ctx.failures()) failures.push_back({{"name", f.name}, {"reason", f.reason}});
  writeTextFile(dir / "failures.json", failures.dump(2) + "\n");
  for (const auto& t : ctx.tables()) {
    writeTextFile(dir / (t->name() + ".csv"), t->csv());
    writeTextFile(dir / (t->name() + ".schema.json"), t->schemaJson());
  }
  writeTextFile(dir / "log.txt", ctx.logText());
  writeTextFile(dir / "provenance.json", collectProvenance(info, sourceDir()).dump(2) + "\n");
}
}  // namespace

RunSummary runExperiment(const RunOptions& opt, const Registry& registry, std::ostream& out) {
  for (const auto& d : opt.robot_dirs)
    if (!fs::is_directory(d)) throw InputError("--robots " + d + ": not a directory");
  const ExperimentFile file = ExperimentFile::load(opt.config_path, robotSearchPath(opt.robot_dirs));
  const Experiment& experiment = findExperiment(file, registry);
  const Config cfg = file.tier(opt.tier);  // unknown tier -> InputError
  // Every tier, so that a quick run also refuses a mistake in the full one.
  validateTiers(file, experiment);

  RunInfo info;
  info.kind = file.kind();
  info.name = file.name();
  info.tier = opt.tier;
  info.seed = opt.seed ? *opt.seed : file.hasSeed() ? file.seed() : kDefaultSeed;
  info.config_file = opt.config_path;
  info.config_text = file.text();
  info.invocation = opt.invocation;
  out << "dircon: experiment '" << info.kind << "' from " << info.config_file << ", tier " << info.tier
      << ", seed " << info.seed << (opt.seed ? " (command line)" : file.hasSeed() ? " (config)" : " (default)")
      << std::endl;

  const fs::path parent = opt.out_dir ? *opt.out_dir : defaultResultsDir(opt.config_path);
  refuseReplacement(parent / file.name(), file.kind(), opt.tier, opt.replace);
  StagingDir stage(parent, file.name());
  for (const auto& stale : stage.swept())
    out << "dircon: removed " << stale.string() << " (staging directory of a process that is gone)" << std::endl;
  RunContext ctx(info.name, info.tier, info.seed, stage.path(), out, experiment.tables);
  const auto start = std::chrono::steady_clock::now();
  experiment.run(cfg, ctx);
  cfg.checkAllUsed();
  info.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.failures = ctx.failures().size();
  info.robots = cfg.robotsResolved();
  writeResults(stage.path(), ctx, info);
  stage.commit();

  out << "dircon: wrote " << ctx.metrics().size() << " metrics, " << ctx.tables().size() << " tables to "
      << stage.destination().string() << " in " << info.wall_time_s << " s" << std::endl;
  if (!ctx.failures().empty()) {
    out << "dircon: " << ctx.failures().size() << " sub-run(s) FAILED (see failures.json):" << std::endl;
    for (const auto& f : ctx.failures()) out << "  " << f.name << ": " << f.reason << std::endl;
  }
  return {stage.destination(), ctx.metrics().size(), ctx.failures().size()};
}

}  // namespace dircon::experiment
