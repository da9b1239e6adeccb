#include "experiment/baseline.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "experiment/files.h"

namespace dircon::experiment {
namespace fs = std::filesystem;
using nlohmann::json;

double BaselineMetric::tolerance() const { return abs_tol + rel_tol * std::abs(value); }

const char* toString(Direction d) {
  switch (d) {
    case Direction::kLowerIsBetter: return "lower_is_better";
    case Direction::kHigherIsBetter: return "higher_is_better";
    case Direction::kTwoSided: break;
  }
  return "two_sided";
}

namespace {
[[noreturn]] void fail(const fs::path& file, const std::string& path, const std::string& what) {
  throw InputError(file.string() + ": " + path + ": " + what);
}

const json& member(const json& obj, const std::string& key, const fs::path& file, const std::string& path) {
  if (!obj.contains(key)) fail(file, path + key, "missing required key");
  return obj.at(key);
}

std::string stringAt(const json& obj, const std::string& key, const fs::path& file) {
  const json& v = member(obj, key, file, "");
  if (!v.is_string()) fail(file, key, "expected a string");
  return v.get<std::string>();
}

double finiteNumber(const json& v, const fs::path& file, const std::string& path, bool non_negative) {
  if (!v.is_number()) fail(file, path, std::string("expected a finite ") + (non_negative ? "non-negative " : "") + "number");
  const double x = v.get<double>();
  if (!std::isfinite(x) || (non_negative && x < 0))
    fail(file, path, std::string("expected a finite ") + (non_negative ? "non-negative " : "") + "number");
  return x;
}

void checkKeys(const json& obj, const std::vector<std::string>& allowed, const fs::path& file, const std::string& path) {
  if (!obj.is_object()) fail(file, path.empty() ? "(top level)" : path, "expected an object");
  for (const auto& [k, v] : obj.items())
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      fail(file, path.empty() ? k : path + "." + k, "unknown key");
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}
}  // namespace

Baseline readBaseline(const fs::path& file) {
  const json j = readJsonFile(file, "the baseline file");
  checkKeys(j, {"experiment", "tier", "config", "metrics"}, file, "");
  Baseline b;
  b.experiment = stringAt(j, "experiment", file);
  b.tier = stringAt(j, "tier", file);
  if (j.contains("config")) {
    const json& c = j.at("config");
    checkKeys(c, {"name", "sha256"}, file, "config");
    for (const char* key : {"name", "sha256"})
      if (!c.contains(key) || !c.at(key).is_string() || c.at(key).get<std::string>().empty())
        fail(file, std::string("config.") + key, "expected a non-empty string");
    b.config = ConfigIdentity{c.at("name").get<std::string>(), c.at("sha256").get<std::string>()};
  }
  const json& metrics = member(j, "metrics", file, "");
  if (!metrics.is_object()) fail(file, "metrics", "expected an object of name -> {value, abs_tol, rel_tol}");
  if (metrics.empty())
    fail(file, "metrics", "no metrics: a baseline must hold at least one (a check against it would pass vacuously)");
  for (const auto& [name, m] : metrics.items()) {
    const std::string path = "metrics." + name;
    checkKeys(m, {"value", "abs_tol", "rel_tol", "direction"}, file, path);
    BaselineMetric bm;
    bm.value = finiteNumber(member(m, "value", file, path + "."), file, path + ".value", false);
    bm.abs_tol = finiteNumber(member(m, "abs_tol", file, path + "."), file, path + ".abs_tol", true);
    bm.rel_tol = finiteNumber(member(m, "rel_tol", file, path + "."), file, path + ".rel_tol", true);
    if (m.contains("direction")) {
      const json& d = m.at("direction");
      bool known = false;
      for (Direction dir : {Direction::kTwoSided, Direction::kLowerIsBetter, Direction::kHigherIsBetter})
        if (d.is_string() && d.get<std::string>() == toString(dir)) bm.direction = dir, known = true;
      if (!known) fail(file, path + ".direction", "expected one of two_sided, lower_is_better, higher_is_better");
    }
    b.metrics[name] = bm;
  }
  return b;
}

RunResults readResults(const fs::path& dir) {
  RunResults r;
  const fs::path mfile = dir / "metrics.json";
  const json m = readJsonFile(mfile, "the metrics of a results directory");
  if (!m.is_object()) fail(mfile, "(top level)", "expected an object of name -> number");
  for (const auto& [name, v] : m.items()) r.metrics[name] = finiteNumber(v, mfile, name, false);
  const fs::path pfile = dir / "provenance.json";
  const json p = readJsonFile(pfile, "the provenance of a results directory");
  r.experiment = stringAt(p, "experiment", pfile);
  r.tier = stringAt(p, "tier", pfile);
  if (p.contains("name") && p.contains("config_sha256"))  // else unknown (older results)
    r.config = ConfigIdentity{stringAt(p, "name", pfile), stringAt(p, "config_sha256", pfile)};
  const fs::path ffile = dir / "failures.json";
  if (fs::exists(ffile)) {
    const json f = readJsonFile(ffile, "the failures of a results directory");
    if (!f.is_array()) fail(ffile, "(top level)", "expected a list");
    for (size_t i = 0; i < f.size(); ++i) {
      const std::string path = "[" + std::to_string(i) + "]";
      if (!f[i].is_object() || !f[i].contains("name") || !f[i].contains("reason") || !f[i]["name"].is_string() ||
          !f[i]["reason"].is_string())
        fail(ffile, path, "expected {\"name\": string, \"reason\": string}");
      r.failures[f[i]["name"].get<std::string>()] = f[i]["reason"].get<std::string>();
    }
  }
  return r;
}

void writeBaseline(const Baseline& b, const fs::path& file) {
  json metrics = json::object();
  for (const auto& [name, m] : b.metrics) {
    metrics[name] = {{"value", m.value}, {"abs_tol", m.abs_tol}, {"rel_tol", m.rel_tol}};
    if (m.direction != Direction::kTwoSided) metrics[name]["direction"] = toString(m.direction);
  }
  json j = {{"experiment", b.experiment}, {"tier", b.tier}, {"metrics", metrics}};
  if (b.config) j["config"] = {{"name", b.config->name}, {"sha256", b.config->sha256}};
  if (file.has_parent_path()) fs::create_directories(file.parent_path());
  writeTextFileAtomic(file, j.dump(2) + "\n", "the baseline file");
}

namespace {
/// Errors (or, allowed, warnings) for a run of another config than the baseline's.
void checkConfigIdentity(const RunResults& run, const Baseline& b, bool allow, CheckReport& rep) {
  if (!b.config) {
    rep.warnings.push_back("the baseline records no config identity (unknown: written before baselines had one); "
                           "re-create it with `dircon baseline` to check that the run is of the same config");
    return;
  }
  if (!run.config) {
    rep.warnings.push_back("the run's provenance records no config identity (unknown); the baseline is for config '" +
                           b.config->name + "'");
    return;
  }
  std::vector<std::string>& out = allow ? rep.warnings : rep.errors;
  const std::string hint = allow ? " (allowed by --allow-config-mismatch)" : " (pass --allow-config-mismatch to compare anyway)";
  if (run.config->name != b.config->name)
    out.push_back("baseline is for config '" + b.config->name + "', the run is of config '" + run.config->name + "'" + hint);
  else if (run.config->sha256 != b.config->sha256)
    out.push_back("baseline is for config '" + b.config->name + "' with sha256 " + b.config->sha256.substr(0, 12) +
                  ", the run's config has sha256 " + run.config->sha256.substr(0, 12) +
                  ": the config changed since the baseline; re-create it with `dircon baseline`" + hint);
}
}  // namespace

CheckReport checkAgainstBaseline(const RunResults& run, const Baseline& b, bool allow_config_mismatch) {
  CheckReport rep;
  if (run.experiment != b.experiment)
    rep.errors.push_back("baseline is for experiment '" + b.experiment + "', the run is '" + run.experiment + "'");
  if (run.tier != b.tier)
    rep.errors.push_back("baseline is for tier '" + b.tier + "', the run is tier '" + run.tier + "'");
  checkConfigIdentity(run, b, allow_config_mismatch, rep);
  if (b.metrics.empty()) rep.errors.push_back("the baseline has no metrics, so it checks nothing");
  for (const auto& [name, m] : b.metrics) {
    CheckRow row;
    row.name = name;
    row.baseline = m.value;
    row.tolerance = m.tolerance();
    const auto it = run.metrics.find(name);
    if (it != run.metrics.end()) {
      row.got = it->second;
      const double change = it->second - m.value;
      row.pass = std::abs(change) <= row.tolerance;
      if (!row.pass && ((m.direction == Direction::kLowerIsBetter && change < 0) ||
                        (m.direction == Direction::kHigherIsBetter && change > 0))) {
        row.pass = row.improved = true;
        row.note = std::string("improved (") + toString(m.direction) + "), update the baseline";
      }
    } else {
      const auto f = run.failures.find(name);
      row.note = f != run.failures.end() ? "sub-run failed: " + f->second : "missing from the run";
    }
    rep.rows.push_back(row);
  }
  for (const auto& [name, v] : run.metrics)
    if (!b.metrics.count(name)) rep.warnings.push_back("metric '" + name + "' = " + num(v) + " is not in the baseline");
  for (const auto& [name, reason] : run.failures)
    if (!b.metrics.count(name)) rep.warnings.push_back("sub-run '" + name + "' failed: " + reason);
  return rep;
}

size_t CheckReport::improvedCount() const {
  return static_cast<size_t>(std::count_if(rows.begin(), rows.end(), [](const CheckRow& r) { return r.improved; }));
}

bool CheckReport::passed() const {
  if (!errors.empty()) return false;
  return std::all_of(rows.begin(), rows.end(), [](const CheckRow& r) { return r.pass; });
}

std::string CheckReport::text() const {
  size_t w = 6;
  for (const auto& r : rows) w = std::max(w, r.name.size());
  std::ostringstream os;
  char line[512];
  const auto emit = [&](const std::string& name, const std::string& a, const std::string& b, const std::string& d,
                        const std::string& t, const std::string& s) {
    std::snprintf(line, sizeof line, "%-*s  %17s  %17s  %12s  %12s  %s", static_cast<int>(w), name.c_str(), a.c_str(),
                  b.c_str(), d.c_str(), t.c_str(), s.c_str());
    os << line;
  };
  emit("metric", "baseline", "got", "|got-base|", "tolerance", "status");
  os << "\n";
  size_t failed = 0;
  for (const auto& r : rows) {
    failed += !r.pass;
    emit(r.name, r.baseline ? num(*r.baseline) : "-", r.got ? num(*r.got) : "-",
         r.got && r.baseline ? num(std::abs(*r.got - *r.baseline)) : "-", num(r.tolerance), r.improved ? "IMPROVED" : r.pass ? "PASS" : "FAIL");
    if (!r.note.empty()) os << "  (" << r.note << ")";
    os << "\n";
  }
  for (const auto& e : errors) os << "ERROR: " << e << "\n";
  for (const auto& wmsg : warnings) os << "warning: " << wmsg << "\n";
  os << (passed() ? "PASS" : "FAIL") << ": " << rows.size() - failed << "/" << rows.size() << " metrics within tolerance";
  if (improvedCount())
    os << ", " << improvedCount() << " improved beyond the tolerance (update the baseline: dircon baseline ...)";
  if (!errors.empty()) os << ", " << errors.size() << " error(s)";
  os << "\n";
  return os.str();
}

Baseline makeBaseline(const RunResults& run, const std::optional<Baseline>& existing, double abs_tol, double rel_tol) {
  if (run.metrics.empty())
    throw InputError("the run (experiment '" + run.experiment + "', tier '" + run.tier +
                     "') has no metrics; refusing to write an empty baseline (it would check nothing)");
  Baseline b;
  b.experiment = run.experiment;
  b.tier = run.tier;
  b.config = run.config;
  for (const auto& [name, v] : run.metrics) {
    BaselineMetric m{v, abs_tol, rel_tol};
    if (existing) {
      const auto it = existing->metrics.find(name);
      if (it != existing->metrics.end()) {
        m.abs_tol = it->second.abs_tol;
        m.rel_tol = it->second.rel_tol;
        m.direction = it->second.direction;
      }
    }
    b.metrics[name] = m;
  }
  return b;
}

}  // namespace dircon::experiment
