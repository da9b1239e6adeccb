#include "experiment/cli.h"

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <filesystem>
#include <map>
#include <optional>
#include <ostream>
#include <set>

#include "common/error.h"
#include "experiment/baseline.h"
#include "experiment/files.h"
#include "experiment/inspect.h"
#include "experiment/provenance.h"
#include "experiment/runner.h"
#include "experiment/worker_pool.h"

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {

// ------------------------------------------------- the commands' syntax ----

struct Option {
  std::string name, arg, doc;  ///< arg "": a flag, given without a value
  bool repeatable = false;
};

struct Command {
  std::string name, positional, summary;
  bool positional_required;
  std::vector<Option> options;
};

const std::vector<Command>& commands() {
  static const std::vector<Command> list = {
      {"run", "<config.yaml>", "run an experiment; writes <out>/<config name>/", true,
       {{"tier", "NAME", "tier of the config to run (default quick)"},
        {"out", "DIR", "parent of the results directory (default: " + defaultResultsDir() +
                           " for a config in the suite's experiments/, else results/ next to the config file)"},
        {"seed", "N", "RNG seed, overrides the config's (default: the config's, else 1)"},
        {"robots", "DIR", "look robot names up in DIR first (repeatable; then $DIRCON_ROBOTS, then " +
                              defaultRobotsDir() + ")",
         true},
        {"replace", "", "replace a results directory that cannot be read or holds another tier's results "
                        "(refused without it)"},
        {"workers", "N", "worker processes for the sub-runs (default: the experiment's, else one per core); "
                         "never changes the metrics"},
        {"progress", "", "draw the progress line (done/total, failed, ETA) also when stderr is not a terminal"},
        {"resume", "", "continue an interrupted run from the sub-runs it stored (<out>/.<name>.campaign)"},
        {"fresh", "", "discard the stored sub-runs of an interrupted run and start over"},
        {"slurm", "", "compute the sub-runs as Slurm array jobs (sbatch --wait), then write the results here"},
        {"partition", "NAME", "the Slurm partition (with --slurm; default: the cluster's default)"},
        {"chunk-size", "N", "sub-runs per Slurm array task (with --slurm; default 1)"},
        {"sbatch-option", "OPT", "passed to sbatch as it is, e.g. --sbatch-option=--time=10 (with --slurm)", true},
        {"allow-missing", "", "write the results even if sub-runs are missing (a Slurm task died), each marked "
                              "failed (refused without it)"}}},
      {"merge", "<config.yaml>",
       "write the results of a run from its stored sub-runs only (computes none); refused if any is missing", true,
       {{"tier", "NAME", "tier of the config (default quick)"},
        {"out", "DIR", "parent of the results directory, as for run"},
        {"seed", "N", "RNG seed, as for run"},
        {"robots", "DIR", "look robot names up in DIR first (repeatable)", true},
        {"replace", "", "as for run"},
        {"allow-missing", "", "write the results with the missing sub-runs marked failed"}}},
      {"slurm-task", "<campaign-dir>",
       "(run by a Slurm array task of `dircon run --slurm`) compute and store this task's chunk of sub-runs", true,
       {{"stage", "N", "the sub-run call whose chunk to compute (required)"}}},
      {"check", "<results-dir>", "compare a run's metrics.json with a baseline; exit 1 on any failure", true,
       {{"baseline", "FILE", "the baseline JSON (required)"},
        {"allow-config-mismatch", "", "a baseline of another config (name or hash) is a warning, not a failure"}}},
      {"baseline", "<results-dir>", "(re)create a baseline from a run, keeping existing per-metric tolerances", true,
       {{"out", "FILE", "the baseline JSON to write (required)"},
        {"abs-tol", "A", "absolute tolerance of new metrics (default 1e-12)"},
        {"rel-tol", "R", "relative tolerance of new metrics (default 1e-6)"}}},
      {"audit", "<trajectory.json>",
       "audit a stored plan between its knots (penetration, limits, friction, stance drift); exit 1 on a violation",
       true,
       {{"config", "FILE", "the trajectory_optimization config of the plan: terrain, coordinate bounds, friction, "
                           "audit tolerances (default: the plan's stored terrain, else flat ground at z = 0; the model's limits; no cones)"},
        {"tier", "NAME", "tier of the config (default quick)"},
        {"samples", "N", "evenly spaced samples per knot segment (default: the config's, else 40)"},
        {"robots", "DIR", "look robot names up in DIR first (repeatable)", true}}},
      {"kinematics", "<trajectory.json>",
       "write what the figures of a stored plan draw (sampled link and contact positions, forces, terrain) as JSON",
       true,
       {{"out", "FILE", "the JSON file to write (required)"},
        {"config", "FILE", "the plan's trajectory_optimization config, for the terrain of a file that stores none"},
        {"tier", "NAME", "tier of the config (default quick)"},
        {"samples", "N", "evenly spaced samples per mode, plus the knots and collocation points (default " +
                             std::to_string(trajectory::kDefaultKinematicsSamplesPerMode) + ", at most " +
                             std::to_string(trajectory::kMaxKinematicsSamplesPerMode) + ")"},
        {"robots", "DIR", "look robot names up in DIR first (repeatable)", true}}},
      {"list", "[<configs-dir>]",
       "list the experiment kinds (keys, tables), the configs in <configs-dir> (default " + defaultExperimentsDir() +
           ") and the stored results with their baseline verdict",
       false,
       {{"results", "DIR", "where the results are (default: where `dircon run` writes for configs of <configs-dir>)"},
        {"baselines", "DIR", "where the baselines are (default <results>/baselines)"}}},
      {"inspect", "<model.yaml | robot.urdf | robot-dir>",
       "show what a model loads to (DOF, coordinates, limits, bodies, mass, contacts, loops) and every warning", true,
       {}},
  };
  return list;
}

const Command* findCommand(const std::string& name) {
  for (const auto& c : commands())
    if (c.name == name) return &c;
  return nullptr;
}

std::string commandHelp(const Command& c) {
  std::string s = "usage: dircon " + c.name + " " + c.positional;
  const auto spelled = [](const Option& o) { return "--" + o.name + (o.arg.empty() ? "" : " " + o.arg); };
  for (const auto& o : c.options) s += " [" + spelled(o) + "]" + (o.repeatable ? "..." : "");
  s += "\n  " + c.summary + "\n";
  if (!c.options.empty()) s += "options:\n";
  for (const auto& o : c.options) s += "  " + spelled(o) + "\n      " + o.doc + "\n";
  s += "  -h, --help\n      show this help\n";
  return s;
}

}  // namespace

std::string usage() {
  std::string s = "usage: dircon <command> [options]   (dircon <command> --help for its options)\n";
  for (const auto& c : commands()) s += "  dircon " + c.name + " " + c.positional + "\n      " + c.summary + "\n";
  s += "exit status: 0 success, 1 bad input / failed run / failed check, 2 malformed command line,\n"
       "128+n killed by signal n (SIGINT, SIGTERM: the unfinished results are deleted)\n";
  return s;
}

namespace {

/// A malformed command line (exit status 2 and the usage text).
struct UsageError : ArgumentError {
  using ArgumentError::ArgumentError;
};

/// `<command> [<positional>] [--opt value | --opt=value]...`
struct Parsed {
  std::optional<std::string> positional;
  std::map<std::string, std::vector<std::string>> options;
  bool help = false;
  bool has(const std::string& key) const { return options.count(key) > 0; }
  const std::string& at(const std::string& key) const { return options.at(key).front(); }
};

Parsed parse(const Command& c, const std::vector<std::string>& args) {
  const auto option = [&](const std::string& name) -> const Option* {
    for (const auto& o : c.options)
      if (o.name == name) return &o;
    return nullptr;
  };
  Parsed p;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a == "-h" || a == "--help") {
      p.help = true;
    } else if (a.rfind("--", 0) == 0) {
      std::string key = a.substr(2), value;
      const auto eq = key.find('=');
      if (eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
      }
      const Option* o = option(key);
      if (!o) throw UsageError("dircon " + c.name + ": unknown option '" + a + "'");
      if (o->arg.empty()) {  // a flag
        if (eq != std::string::npos) throw UsageError("dircon " + c.name + ": option --" + key + " takes no value");
        value = "1";
      } else if (eq == std::string::npos) {
        if (i + 1 >= args.size()) throw UsageError("dircon " + c.name + ": option --" + key + " needs a value");
        value = args[++i];
      }
      if (p.has(key) && !o->repeatable) throw UsageError("dircon " + c.name + ": option --" + key + " given twice");
      p.options[key].push_back(value);
    } else if (!p.positional) {
      p.positional = a;
    } else {
      throw UsageError("dircon " + c.name + ": unexpected argument '" + a + "'");
    }
  }
  if (!p.help && c.positional_required && !p.positional)
    throw UsageError("dircon " + c.name + ": missing " + c.positional);
  return p;
}

std::uint64_t parseSeed(const std::string& s) {
  const bool digits = !s.empty() && s.size() <= 19 && s.find_first_not_of("0123456789") == std::string::npos;
  if (!digits) throw UsageError("dircon run: --seed: expected a non-negative integer, got '" + s + "'");
  return std::stoull(s);
}

double parseTolerance(const std::string& opt, const std::string& s) {
  size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
  }
  if (used != s.size() || !std::isfinite(v) || v < 0)
    throw UsageError("dircon baseline: --" + opt + ": expected a finite non-negative number, got '" + s + "'");
  return v;
}

std::string required(const Parsed& p, const std::string& command, const std::string& key) {
  if (!p.has(key)) throw UsageError("dircon " + command + ": missing required option --" + key);
  return p.at(key);
}

/// The provenance's modified-tree reasons as "note:" lines.
void reportModifiedTree(const fs::path& results_dir, std::ostream& out) {
  const fs::path file = results_dir / "provenance.json";
  if (!fs::exists(file)) return;
  for (const auto& why : modifiedTreeReasons(readJsonFile(file, "the provenance of a results directory")))
    out << "note: run from a modified tree: " << why << "\n";
}

/// --<key> of `command` as an integer in [lo, hi] (`what` says what it counts).
int parseCount(const std::string& command, const std::string& key, const std::string& s, int lo, int hi,
               const std::string& what) {
  const bool digits = !s.empty() && s.size() <= 9 && s.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(s) < lo || std::stoi(s) > hi)
    throw UsageError("dircon " + command + ": --" + key + ": expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "] (" + what + "), got '" + s + "'");
  return std::stoi(s);
}

/// The campaign options of `dircon run` (or merge): each Slurm option only with --slurm.
CampaignOptions campaignOptions(const Parsed& p, const std::string& command) {
  CampaignOptions c;
  c.allow_missing = p.has("allow-missing");
  if (command == "merge") {
    c.mode = CampaignMode::kMerge;
    return c;
  }
  c.resume = p.has("resume");
  c.fresh = p.has("fresh");
  if (c.resume && c.fresh) throw UsageError("dircon run: --resume and --fresh exclude each other");
  if (p.has("workers")) c.workers = parseCount(command, "workers", p.at("workers"), 0, 1024, "0: one per core");
  if (p.has("progress")) setProgressMode(ProgressMode::kAlways);
  c.mode = p.has("slurm") ? CampaignMode::kSlurm : CampaignMode::kLocal;
  for (const char* key : {"partition", "chunk-size", "sbatch-option"})
    if (p.has(key) && !p.has("slurm")) throw UsageError("dircon run: --" + std::string(key) + " needs --slurm");
  if (p.has("partition")) {
    c.slurm.partition = p.at("partition");
    if (c.slurm.partition.empty() || c.slurm.partition.find_first_of(" \t\n,") != std::string::npos)
      throw UsageError("dircon run: --partition: expected one partition name, got '" + c.slurm.partition + "'");
  }
  if (p.has("chunk-size"))
    c.slurm.chunk_size = parseCount(command, "chunk-size", p.at("chunk-size"), 1, 1000000,
                                    "sub-runs per Slurm array task, at least 1");
  if (p.has("sbatch-option")) c.slurm.sbatch_options = p.options.at("sbatch-option");
  return c;
}

int cmdRun(const Parsed& p, const Registry& registry, const std::vector<std::string>& args, std::ostream& out,
           const std::string& command) {
  RunOptions opt;
  opt.config_path = *p.positional;
  if (p.has("tier")) opt.tier = p.at("tier");
  if (p.has("out")) opt.out_dir = p.at("out");
  if (p.has("seed")) opt.seed = parseSeed(p.at("seed"));
  if (p.has("robots")) opt.robot_dirs = p.options.at("robots");
  opt.replace = p.has("replace");
  opt.campaign = campaignOptions(p, command);
  opt.invocation = "dircon " + command;
  for (const auto& a : args) opt.invocation += " " + a;
  const RunSummary s = runExperiment(opt, registry, out);
  reportModifiedTree(s.results_dir, out);
  return 0;
}

int cmdSlurmTask(const Parsed& p, const Registry& registry, std::ostream& out) {
  const int stage = parseCount("slurm-task", "stage", required(p, "slurm-task", "stage"), 0, 1000000, "a sub-run call");
  const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
  if (!id) throw UsageError("dircon slurm-task: SLURM_ARRAY_TASK_ID is not set (this command is run by an array task)");
  const int task = parseCount("slurm-task", "SLURM_ARRAY_TASK_ID", id, 0, 1000000, "the array task");
  return runSlurmTask(*p.positional, stage, task, registry, out);
}

AuditHandler& auditHandler() {
  static AuditHandler handler = nullptr;
  return handler;
}

KinematicsHandler& kinematicsHandler() {
  static KinematicsHandler handler = nullptr;
  return handler;
}

/// --samples of `command` as an integer in [lo, hi].
int parseSamples(const std::string& command, const std::string& s, int lo, int hi) {
  const bool digits = !s.empty() && s.size() <= 5 && s.find_first_not_of("0123456789") == std::string::npos;
  if (!digits || std::stoi(s) < lo || std::stoi(s) > hi)
    throw UsageError("dircon " + command + ": --samples: expected an integer in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "], got '" + s + "'");
  return std::stoi(s);
}

AuditRequest planRequest(const Parsed& p) {
  AuditRequest r;
  r.trajectory = *p.positional;
  if (p.has("config")) r.config = p.at("config");
  if (p.has("tier")) r.tier = p.at("tier");
  if (p.has("robots")) r.robots = p.options.at("robots");
  return r;
}

int cmdAudit(const Parsed& p, std::ostream& out) {
  AuditRequest r = planRequest(p);
  if (p.has("samples")) r.samples = parseSamples("audit", p.at("samples"), 1, 10000);
  if (!auditHandler()) throw ArgumentError("dircon audit: not available in this build");
  return auditHandler()(r, out);
}

int cmdKinematics(const Parsed& p, std::ostream& out) {
  KinematicsCliRequest r;
  r.plan = planRequest(p);
  r.out = required(p, "kinematics", "out");
  if (p.has("samples"))
    r.samples_per_mode = parseSamples("kinematics", p.at("samples"), 2, trajectory::kMaxKinematicsSamplesPerMode);
  if (!kinematicsHandler()) throw ArgumentError("dircon kinematics: not available in this build");
  return kinematicsHandler()(r, out);
}

int cmdCheck(const Parsed& p, std::ostream& out) {
  const Baseline baseline = readBaseline(required(p, "check", "baseline"));
  const CheckReport report = checkAgainstBaseline(readResults(*p.positional), baseline, p.has("allow-config-mismatch"));
  out << "dircon check " << *p.positional << " against " << p.at("baseline") << "\n" << report.text();
  reportModifiedTree(*p.positional, out);
  return report.passed() ? 0 : 1;
}

int cmdBaseline(const Parsed& p, std::ostream& out) {
  const fs::path file = required(p, "baseline", "out");
  std::error_code ec;
  if (fs::exists(file, ec) && !fs::is_regular_file(file, ec))  // e.g. /dev/full: neither read nor written
    throw InputError(file.string() + ": --out: not a regular file (a device or a directory); give the path of a baseline file");
  const double abs_tol = p.has("abs-tol") ? parseTolerance("abs-tol", p.at("abs-tol")) : 1e-12;
  const double rel_tol = p.has("rel-tol") ? parseTolerance("rel-tol", p.at("rel-tol")) : 1e-6;
  const RunResults run = readResults(*p.positional);
  std::optional<Baseline> existing;
  if (fs::exists(file)) existing = readBaseline(file);
  const Baseline b = makeBaseline(run, existing, abs_tol, rel_tol);
  if (existing) {
    if (existing->tier != b.tier || existing->experiment != b.experiment)
      out << "warning: " << file.string() << " was for experiment '" << existing->experiment << "', tier '"
          << existing->tier << "'; now '" << b.experiment << "', tier '" << b.tier << "'\n";
    if (existing->config && b.config && existing->config->name != b.config->name)
      out << "warning: " << file.string() << " was for config '" << existing->config->name << "'; now '"
          << b.config->name << "'\n";
    for (const auto& [name, m] : existing->metrics)
      if (!b.metrics.count(name)) out << "note: metric '" << name << "' is not in the run; dropped\n";
  }
  for (const auto& [name, reason] : run.failures)
    out << "warning: sub-run '" << name << "' failed (" << reason << "); it has no baseline value\n";
  reportModifiedTree(*p.positional, out);
  writeBaseline(b, file);
  out << "dircon: wrote " << b.metrics.size() << " metrics to " << file.string() << "\n";
  return 0;
}

// ------------------------------------------------------------- list ----

std::string typeName(const ParamSpec& s) {
  static const std::map<ParamType, std::string> names = {
      {ParamType::kDouble, "number"},   {ParamType::kInt, "integer"},        {ParamType::kBool, "bool"},
      {ParamType::kString, "string"},   {ParamType::kRobot, "robot"},        {ParamType::kDoubles, "list of numbers"},
      {ParamType::kInts, "list of integers"}, {ParamType::kStrings, "list of strings"},
      {ParamType::kRobots, "list of robots"}, {ParamType::kMap, "mapping"}, {ParamType::kMapList, "list of mappings"}};
  const std::string sign = s.sign == Sign::kPositive ? "positive " : s.sign == Sign::kNonNegative ? "non-negative " : "";
  std::string t = names.at(s.type);
  t.insert(t.rfind("list of ", 0) == 0 ? 8 : 0, sign);
  if (!s.choices.empty()) {
    t += " in {";
    for (size_t i = 0; i < s.choices.size(); ++i) t += (i ? ", " : "") + s.choices[i];
    t += "}";
  }
  if (s.non_empty) t += ", non-empty";
  if (s.distinct_values) t += ", distinct";
  if (!s.identity_fields.empty()) t += ", distinct " + s.identity_fields.front();
  if (!s.required) t += ", optional";
  return t;
}

void listSchema(const Schema& schema, const std::string& indent, std::ostream& out) {
  for (const auto& s : schema) {
    out << indent << s.key << " (" << typeName(s) << ")" << (s.doc.empty() ? "" : ": " + s.doc) << "\n";
    listSchema(s.fields, indent + "  ", out);
  }
}

void listKinds(const Registry& registry, std::ostream& out) {
  out << "experiment kinds (config keys under params / tiers):\n";
  for (const auto& kind : registry.kinds()) {
    const Experiment& e = *registry.find(kind);
    out << "  " << kind << "\n";
    listSchema(e.schema, "    ", out);
    for (const auto& t : e.tables) {
      out << "    table " << t.name << ".csv (+ " << t.name << ".schema.json)" << (t.meaning.empty() ? "" : ": " + t.meaning)
          << "\n";
      for (const auto& c : t.columns)
        out << "      " << c.name << (c.unit.empty() ? "" : " [" + c.unit + "]") << ": " << c.meaning << "\n";
    }
  }
}

std::vector<fs::path> sortedEntries(const fs::path& dir) {
  std::vector<fs::path> entries;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  return entries;
}

/// Each config's kind, tiers and description, or why it would not run
/// (every tier validated as `dircon run` does: validateTiers).
void listConfigs(const fs::path& dir, const Registry& registry, const RobotSearchPath& robots, std::ostream& out) {
  out << "configs in " << dir.string() << ":\n";
  size_t n = 0;
  for (const auto& p : sortedEntries(dir)) {
    if (p.extension() != ".yaml" && p.extension() != ".yml") continue;
    ++n;
    try {
      const ExperimentFile f = ExperimentFile::load(p.string(), robots);
      validateTiers(f, findExperiment(f, registry));
      std::string tiers;
      for (const auto& t : f.tierNames()) tiers += (tiers.empty() ? "" : ", ") + t;
      out << "  " << p.filename().string() << ": experiment " << f.kind() << ", tiers " << tiers
          << (f.description().empty() ? "" : "\n      " + f.description()) << "\n";
    } catch (const std::exception& e) {
      out << "  " << p.filename().string() << ": INVALID: " << e.what() << "\n";
    }
  }
  if (n == 0) out << "  (none)\n";
}

/// "PASS (file, n/n)", "FAIL (...)", "IMPROVED ..." or "no baseline" for one results directory.
std::string baselineVerdict(const fs::path& results_dir, const RunResults& run, const fs::path& baselines) {
  const std::string name = results_dir.filename().string();
  for (const std::string& stem : {name + "." + run.tier, name}) {
    const fs::path file = baselines / (stem + ".json");
    if (!fs::exists(file)) continue;
    const Baseline b = readBaseline(file);
    if (b.tier != run.tier || b.experiment != run.experiment) continue;
    const CheckReport rep = checkAgainstBaseline(run, b);
    size_t pass = 0;
    for (const auto& r : rep.rows) pass += r.pass;
    std::string v = rep.passed() ? "PASS" : "FAIL";
    v += " (" + file.filename().string() + ": " + std::to_string(pass) + "/" + std::to_string(rep.rows.size()) +
         " within tolerance";
    if (rep.improvedCount()) v += ", " + std::to_string(rep.improvedCount()) + " improved: update the baseline";
    return v + ")";
  }
  return "no baseline in " + baselines.string();
}

void listResults(const fs::path& dir, const fs::path& baselines, std::ostream& out) {
  out << "results in " << dir.string() << ":\n";
  size_t n = 0;
  for (const auto& p : sortedEntries(dir)) {
    const std::string name = p.filename().string();
    if (name.empty() || name[0] == '.' || !fs::is_regular_file(p / "provenance.json")) continue;
    ++n;
    try {
      const RunResults run = readResults(p);
      const auto prov = readJsonFile(p / "provenance.json", "the provenance of a results directory");
      const auto str = [&](const nlohmann::json& j, const char* key) {
        return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : std::string("?");
      };
      const std::string commit = prov.contains("git") ? str(prov["git"], "commit").substr(0, 12) : "?";
      out << "  " << name << ": " << run.experiment << ", tier " << run.tier << ", " << str(prov, "date_utc")
          << ", commit " << commit << ", " << run.metrics.size() << " metrics, " << run.failures.size()
          << " failed sub-runs\n      baseline: " << baselineVerdict(p, run, baselines) << "\n";
      for (const auto& why : modifiedTreeReasons(prov)) out << "      modified tree: " << why << "\n";
    } catch (const std::exception& e) {
      out << "  " << name << ": UNREADABLE: " << e.what() << "\n";
    }
  }
  if (n == 0) out << "  (none)\n";
}

int cmdList(const Parsed& p, const Registry& registry, std::ostream& out) {
  const fs::path configs = p.positional ? fs::path(*p.positional) : fs::path(defaultExperimentsDir());
  if (!fs::is_directory(configs)) throw InputError(configs.string() + ": not a directory (dircon list <configs-dir>)");
  const fs::path results =
      p.has("results") ? fs::path(p.at("results")) : fs::path(defaultResultsDir((configs / "x.yaml").string()));
  const fs::path baselines = p.has("baselines") ? fs::path(p.at("baselines")) : results / "baselines";
  listKinds(registry, out);
  listConfigs(configs, registry, robotSearchPath({}), out);
  listResults(results, baselines, out);
  return 0;
}

}  // namespace

bool registerAuditHandler(AuditHandler handler) {
  auditHandler() = handler;
  return true;
}

bool registerKinematicsHandler(KinematicsHandler handler) {
  kinematicsHandler() = handler;
  return true;
}

int runCli(const std::vector<std::string>& args, const Registry& registry, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    err << usage();
    return 2;
  }
  const std::string& name = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  const Command* command = findCommand(name);
  try {
    if (name == "-h" || name == "--help" || name == "help") {
      const Command* about = rest.empty() ? nullptr : findCommand(rest[0]);
      out << (about ? commandHelp(*about) : usage());
      return 0;
    }
    if (!command) throw UsageError("dircon: unknown command '" + name + "'");
    const Parsed p = parse(*command, rest);
    if (p.help) {
      out << commandHelp(*command);
      return 0;
    }
    if (name == "run" || name == "merge") return cmdRun(p, registry, rest, out, name);
    if (name == "slurm-task") return cmdSlurmTask(p, registry, out);
    if (name == "check") return cmdCheck(p, out);
    if (name == "baseline") return cmdBaseline(p, out);
    if (name == "inspect") {
      inspectModel(*p.positional, out);
      return 0;
    }
    if (name == "audit") return cmdAudit(p, out);
    if (name == "kinematics") return cmdKinematics(p, out);
    return cmdList(p, registry, out);
  } catch (const UsageError& e) {
    err << "error: " << e.what() << "\n" << (command ? commandHelp(*command) : usage());
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace dircon::experiment
