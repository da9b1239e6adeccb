#include "experiment/runner.h"

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ostream>

#include "common/error.h"
#include "experiment/baseline.h"
#include "experiment/files.h"
#include "experiment/provenance.h"
#include "experiment/slurm.h"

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

/// A config loaded, validated (every tier) and described, before anything runs.
struct PreparedRun {
  ExperimentFile file;
  const Experiment* experiment;
  Config cfg;
  RunInfo info;
};

PreparedRun prepareRun(const RunOptions& opt, const Registry& registry) {
  for (const auto& d : opt.robot_dirs)
    if (!fs::is_directory(d)) throw InputError("--robots " + d + ": not a directory");
  ExperimentFile file = ExperimentFile::load(opt.config_path, robotSearchPath(opt.robot_dirs));
  const Experiment& experiment = findExperiment(file, registry);
  Config cfg = file.tier(opt.tier);  // unknown tier -> InputError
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
  return {std::move(file), &experiment, std::move(cfg), std::move(info)};
}

/// What names the run (a stored campaign of another is refused) and how an
/// array task repeats it.
nlohmann::json campaignManifest(const PreparedRun& run, const RunOptions& opt, const fs::path& parent) {
  std::vector<std::string> robots;
  for (const auto& d : opt.robot_dirs) robots.push_back(fs::absolute(d).string());
  return {{"identity",
           {{"kind", run.info.kind},
            {"name", run.info.name},
            {"tier", run.info.tier},
            {"seed", run.info.seed},
            {"config_sha256", sha256Hex(run.info.config_text)},
            {"build", buildCommit()}}},
          {"run",
           {{"config_file", fs::absolute(opt.config_path).string()},
            {"tier", opt.tier},
            {"seed", run.info.seed},
            {"robot_dirs", robots},
            {"out_dir", fs::absolute(parent).string()}}}};
}

}  // namespace

RunSummary runExperiment(const RunOptions& opt, const Registry& registry, std::ostream& out) {
  PreparedRun run = prepareRun(opt, registry);
  RunInfo& info = run.info;
  const ExperimentFile& file = run.file;
  out << "dircon: experiment '" << info.kind << "' from " << info.config_file << ", tier " << info.tier
      << ", seed " << info.seed << (opt.seed ? " (command line)" : file.hasSeed() ? " (config)" : " (default)")
      << std::endl;

  const fs::path parent = opt.out_dir ? *opt.out_dir : defaultResultsDir(opt.config_path);
  refuseReplacement(parent / file.name(), file.kind(), opt.tier, opt.replace);
  if (opt.campaign.mode == CampaignMode::kSlurm) checkSlurm(opt.campaign.slurm);
  Campaign campaign(campaignDir(parent, file.name()), campaignManifest(run, opt, parent), opt.campaign, out);
  StagingDir stage(parent, file.name());
  for (const auto& stale : stage.swept())
    out << "dircon: removed " << stale.string() << " (staging directory of a process that is gone)" << std::endl;
  RunContext ctx(info.name, info.tier, info.seed, stage.path(), out, run.experiment->tables);
  ctx.setSubRunExecutor(&campaign);
  const auto start = std::chrono::steady_clock::now();
  try {
    run.experiment->run(run.cfg, ctx);
    run.cfg.checkAllUsed();
  } catch (...) {
    if (campaign.created())
      out << "dircon: the run stopped; its finished sub-runs are kept in " << campaign.dir().string()
          << " (--resume continues from them, --fresh discards them)" << std::endl;
    throw;
  }
  info.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.failures = ctx.failures().size();
  info.robots = run.cfg.robotsResolved();
  info.campaign = campaign.provenance();
  writeResults(stage.path(), ctx, info);
  stage.commit();
  campaign.remove();

  out << "dircon: wrote " << ctx.metrics().size() << " metrics, " << ctx.tables().size() << " tables to "
      << stage.destination().string() << " in " << info.wall_time_s << " s" << std::endl;
  if (!ctx.failures().empty()) {
    out << "dircon: " << ctx.failures().size() << " sub-run(s) FAILED (see failures.json):" << std::endl;
    for (const auto& f : ctx.failures()) out << "  " << f.name << ": " << f.reason << std::endl;
  }
  return {stage.destination(), ctx.metrics().size(), ctx.failures().size()};
}

int runSlurmTask(const fs::path& campaign_dir, int call, int task_id, const Registry& registry, std::ostream& out) {
  const nlohmann::json manifest = readJsonFile(campaign_dir / "manifest.json", "a campaign manifest");
  const nlohmann::json& r = manifest.at("run");
  RunOptions opt;
  opt.config_path = r.at("config_file").get<std::string>();
  opt.tier = r.at("tier").get<std::string>();
  opt.seed = r.at("seed").get<std::uint64_t>();
  opt.robot_dirs = r.at("robot_dirs").get<std::vector<std::string>>();
  opt.campaign.mode = CampaignMode::kSlurmTask;
  opt.campaign.task_call = call;
  opt.campaign.task_id = task_id;
  PreparedRun run = prepareRun(opt, registry);
  Campaign campaign(campaign_dir, campaignManifest(run, opt, r.at("out_dir").get<std::string>()), opt.campaign, out);
  // The task's own scratch directory (files an earlier call's aggregation writes), removed at the end.
  const fs::path work = campaign_dir / ("task-" + std::to_string(task_id) + "-" + uniqueFileSuffix());
  fs::create_directories(work);
  struct RemoveWork {
    fs::path dir;
    ~RemoveWork() {
      std::error_code ec;
      fs::remove_all(dir, ec);
    }
  } remove_work{work};
  RunContext ctx(run.info.name, run.info.tier, run.info.seed, work, out, run.experiment->tables);
  ctx.setSubRunExecutor(&campaign);
  try {
    run.experiment->run(run.cfg, ctx);
  } catch (const SlurmTaskDone&) {
    out << "dircon: slurm task " << task_id << " of call " << call << ": its chunk is stored in "
        << campaign_dir.string() << std::endl;
    return 0;
  }
  throw std::runtime_error("slurm task: the run of " + opt.config_path + " ended before its sub-run call " +
                           std::to_string(call));
}

}  // namespace dircon::experiment
