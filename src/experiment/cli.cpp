#include "experiment/cli.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>

#include "common/error.h"
#include "experiment/baseline.h"
#include "experiment/runner.h"

namespace dircon::experiment {
namespace fs = std::filesystem;

std::string usage() {
  return "usage:\n"
         "  dircon run <config.yaml> [--tier quick|full|...] [--out DIR] [--seed N]\n"
         "      run an experiment; writes DIR/<config name>/ (default DIR: " + defaultResultsDir() + ")\n"
         "  dircon check <results-dir> --baseline <baseline.json>\n"
         "      compare the run's metrics.json with a baseline; exit 1 on any failure\n"
         "  dircon baseline <results-dir> --out <baseline.json> [--abs-tol A] [--rel-tol R]\n"
         "      (re)create a baseline from a run, keeping existing per-metric tolerances\n"
         "      (defaults for new metrics: --abs-tol 1e-12 --rel-tol 1e-6)\n"
         "  dircon list\n"
         "      list the registered experiments and their parameters\n";
}

namespace {

/// A malformed command line (exit status 2 and the usage text).
struct UsageError : ArgumentError {
  using ArgumentError::ArgumentError;
};

/// `<command> <positional> [--opt value | --opt=value]...`
struct Parsed {
  std::string positional;
  std::map<std::string, std::string> options;
};

Parsed parse(const std::string& command, const std::vector<std::string>& args, bool want_positional,
             const std::set<std::string>& allowed) {
  Parsed p;
  bool have_positional = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (a.rfind("--", 0) == 0) {
      std::string key = a.substr(2), value;
      const auto eq = key.find('=');
      if (eq != std::string::npos) {
        value = key.substr(eq + 1);
        key = key.substr(0, eq);
      } else if (allowed.count(key)) {
        if (i + 1 >= args.size()) throw UsageError("dircon " + command + ": option --" + key + " needs a value");
        value = args[++i];
      }
      if (!allowed.count(key)) throw UsageError("dircon " + command + ": unknown option '" + a + "'");
      if (p.options.count(key)) throw UsageError("dircon " + command + ": option --" + key + " given twice");
      p.options[key] = value;
    } else if (want_positional && !have_positional) {
      p.positional = a;
      have_positional = true;
    } else {
      throw UsageError("dircon " + command + ": unexpected argument '" + a + "'");
    }
  }
  if (want_positional && !have_positional)
    throw UsageError("dircon " + command + ": missing " + (command == "run" ? "<config.yaml>" : "<results-dir>"));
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
  const auto it = p.options.find(key);
  if (it == p.options.end()) throw UsageError("dircon " + command + ": missing required option --" + key);
  return it->second;
}

int cmdRun(const std::vector<std::string>& args, const Registry& registry, std::ostream& out) {
  const Parsed p = parse("run", args, true, {"tier", "out", "seed"});
  RunOptions opt;
  opt.config_path = p.positional;
  if (p.options.count("tier")) opt.tier = p.options.at("tier");
  if (p.options.count("out")) opt.out_dir = p.options.at("out");
  if (p.options.count("seed")) opt.seed = parseSeed(p.options.at("seed"));
  opt.invocation = "dircon run";
  for (const auto& a : args) opt.invocation += " " + a;
  runExperiment(opt, registry, out);
  return 0;
}

int cmdCheck(const std::vector<std::string>& args, std::ostream& out) {
  const Parsed p = parse("check", args, true, {"baseline"});
  const Baseline baseline = readBaseline(required(p, "check", "baseline"));
  const CheckReport report = checkAgainstBaseline(readResults(p.positional), baseline);
  out << "dircon check " << p.positional << " against " << p.options.at("baseline") << "\n" << report.text();
  return report.passed() ? 0 : 1;
}

int cmdBaseline(const std::vector<std::string>& args, std::ostream& out) {
  const Parsed p = parse("baseline", args, true, {"out", "abs-tol", "rel-tol"});
  const fs::path file = required(p, "baseline", "out");
  const double abs_tol = p.options.count("abs-tol") ? parseTolerance("abs-tol", p.options.at("abs-tol")) : 1e-12;
  const double rel_tol = p.options.count("rel-tol") ? parseTolerance("rel-tol", p.options.at("rel-tol")) : 1e-6;
  const RunResults run = readResults(p.positional);
  std::optional<Baseline> existing;
  if (fs::exists(file)) existing = readBaseline(file);
  const Baseline b = makeBaseline(run, existing, abs_tol, rel_tol);
  if (existing) {
    if (existing->tier != b.tier || existing->experiment != b.experiment)
      out << "warning: " << file.string() << " was for experiment '" << existing->experiment << "', tier '"
          << existing->tier << "'; now '" << b.experiment << "', tier '" << b.tier << "'\n";
    for (const auto& [name, m] : existing->metrics)
      if (!b.metrics.count(name)) out << "note: metric '" << name << "' is not in the run; dropped\n";
  }
  for (const auto& [name, reason] : run.failures)
    out << "warning: sub-run '" << name << "' failed (" << reason << "); it has no baseline value\n";
  writeBaseline(b, file);
  out << "dircon: wrote " << b.metrics.size() << " metrics to " << file.string() << "\n";
  return 0;
}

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
  if (!s.required) t += ", optional";
  return t;
}

void listSchema(const Schema& schema, const std::string& indent, std::ostream& out) {
  for (const auto& s : schema) {
    out << indent << s.key << " (" << typeName(s) << ")" << (s.doc.empty() ? "" : ": " + s.doc) << "\n";
    listSchema(s.fields, indent + "  ", out);
  }
}

int cmdList(const std::vector<std::string>& args, const Registry& registry, std::ostream& out) {
  parse("list", args, false, {});
  for (const auto& kind : registry.kinds()) {
    out << kind << "\n";
    listSchema(registry.find(kind)->schema, "  ", out);
  }
  return 0;
}

}  // namespace

int runCli(const std::vector<std::string>& args, const Registry& registry, std::ostream& out, std::ostream& err) {
  if (args.empty()) {
    err << usage();
    return 2;
  }
  const std::string& command = args[0];
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  try {
    if (command == "-h" || command == "--help" || command == "help") {
      out << usage();
      return 0;
    }
    if (command == "run") return cmdRun(rest, registry, out);
    if (command == "check") return cmdCheck(rest, out);
    if (command == "baseline") return cmdBaseline(rest, out);
    if (command == "list") return cmdList(rest, registry, out);
    throw UsageError("dircon: unknown command '" + command + "'");
  } catch (const UsageError& e) {
    err << "error: " << e.what() << "\n" << usage();
    return 2;
  } catch (const std::exception& e) {
    err << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace dircon::experiment
