#include "experiment/runner.h"

#include <chrono>
#include <ostream>

#include "common/error.h"
#include "experiment/files.h"
#include "experiment/provenance.h"

#ifndef DIRCON_SOURCE_DIR
#error "DIRCON_SOURCE_DIR must be defined by CMake"
#endif

namespace dircon::experiment {
namespace fs = std::filesystem;

std::string sourceDir() { return DIRCON_SOURCE_DIR; }
std::string defaultResultsDir() { return (fs::path(DIRCON_SOURCE_DIR) / "results").string(); }
std::string defaultRobotsDir() { return DIRCON_ROBOTS_DIR; }

namespace {
const Experiment& findExperiment(const ExperimentFile& file, const Registry& registry) {
  const Experiment* e = registry.find(file.kind());
  if (e) return *e;
  std::string known;
  for (const auto& k : registry.kinds()) known += (known.empty() ? "" : ", ") + k;
  throw InputError(file.path() + ": experiment: unknown experiment kind '" + file.kind() +
                   "' (registered: " + (known.empty() ? "none" : known) + ")");
}

void writeResults(const fs::path& dir, const RunContext& ctx, const RunInfo& info) {
  nlohmann::json metrics = nlohmann::json::object();
  for (const auto& [name, value] : ctx.metrics()) metrics[name] = value;
  writeTextFile(dir / "metrics.json", metrics.dump(2) + "\n");
  nlohmann::json failures = nlohmann::json::array();
  for (const auto& f : ctx.failures()) failures.push_back({{"name", f.name}, {"reason", f.reason}});
  writeTextFile(dir / "failures.json", failures.dump(2) + "\n");
  for (const auto& t : ctx.tables()) writeTextFile(dir / (t->name() + ".csv"), t->csv());
  writeTextFile(dir / "log.txt", ctx.logText());
  writeTextFile(dir / "provenance.json", collectProvenance(info, sourceDir()).dump(2) + "\n");
}
}  // namespace

RunSummary runExperiment(const RunOptions& opt, const Registry& registry, std::ostream& out) {
  const ExperimentFile file = ExperimentFile::load(opt.config_path, opt.robots_dir);
  const Experiment& experiment = findExperiment(file, registry);
  const Config cfg = file.tier(opt.tier);  // unknown tier -> InputError
  // Validate every tier, so a quick run also catches mistakes in the full one.
  for (const auto& t : file.tierNames()) file.tier(t).validate(experiment.schema, "experiment '" + file.kind() + "'");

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

  StagingDir stage(opt.out_dir, file.name());
  RunContext ctx(info.name, info.tier, info.seed, stage.path(), out);
  const auto start = std::chrono::steady_clock::now();
  experiment.run(cfg, ctx);
  cfg.checkAllUsed();
  info.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  info.failures = ctx.failures().size();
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
