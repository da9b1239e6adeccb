#include "experiment/config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <sstream>

#include "common/error.h"
#include "common/text_file.h"
#include "common/yaml_budget.h"
#include "experiment/run_context.h"  // isValidMetricName

namespace dircon::experiment {
namespace fs = std::filesystem;

namespace {

std::string join(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string s;
  for (const auto& i : items) s += (s.empty() ? "" : sep) + i;
  return s;
}

/// Levenshtein distance, for "did you mean" hints on misspelt keys.
size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diag = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string suggestion(const std::string& key, const std::vector<std::string>& allowed) {
  std::string best;
  size_t best_d = 3;  // suggest only close matches
  for (const auto& a : allowed) {
    const size_t d = editDistance(key, a);
    if (d < best_d) best_d = d, best = a;
  }
  return best.empty() ? "" : "; did you mean '" + best + "'?";
}

bool isNull(const YAML::Node& n) { return !n.IsDefined() || n.IsNull(); }

std::string shown(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing";
  if (n.IsSequence()) return n.size() == 0 ? "an empty list" : "a list";
  if (n.IsMap()) return "a mapping";
  return "'" + n.Scalar() + "'";
}

/// Value conversion with messages "<file>: <path>: expected ..., got ...".
struct Converter {
  const std::string& file;
  const RobotSearchPath& robots;

  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(file + ": " + path + ": " + what);
  }
  static const char* signWord(Sign s) {
    return s == Sign::kPositive ? "positive " : s == Sign::kNonNegative ? "non-negative " : "";
  }
  static bool signOk(double v, Sign s) {
    return s == Sign::kAny || (s == Sign::kPositive ? v > 0 : v >= 0);
  }

  double toDouble(const YAML::Node& n, const std::string& path, Sign s) const {
    const std::string want = std::string("expected a finite ") + signWord(s) + "number";
    double v = 0;
    if (!n.IsScalar()) fail(path, want + ", got " + shown(n));
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(path, want + ", got " + shown(n));
    }
    if (!std::isfinite(v) || !signOk(v, s)) fail(path, want + ", got " + shown(n));
    return v;
  }
  int toInt(const YAML::Node& n, const std::string& path, Sign s) const {
    const std::string want = std::string("expected a ") + signWord(s) + "integer";
    int v = 0;
    if (!n.IsScalar()) fail(path, want + ", got " + shown(n));
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(path, want + ", got " + shown(n));
    }
    if (!signOk(v, s)) fail(path, want + ", got " + shown(n));
    return v;
  }
  bool toBool(const YAML::Node& n, const std::string& path) const {
    if (!n.IsScalar()) fail(path, "expected true or false, got " + shown(n));
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(path, "expected true or false, got " + shown(n));
    }
  }
  std::string toString(const YAML::Node& n, const std::string& path,
                       const std::vector<std::string>& choices = {}) const {
    if (!n.IsScalar()) fail(path, "expected a string, got " + shown(n));
    const std::string v = n.Scalar();
    if (!choices.empty() && std::find(choices.begin(), choices.end(), v) == choices.end())
      fail(path, "expected one of " + join(choices) + "; got '" + v + "'");
    return v;
  }
  /// A robot value: a directory path (with a '/') relative to the config
  /// file, or a name looked up along the search path.
  ResolvedRobot toRobot(const YAML::Node& n, const std::string& path) const {
    const std::string v = toString(n, path);
    if (v.empty()) fail(path, "expected a robot name or a robot directory, got ''");
    const fs::path base = fs::path(file).parent_path();
    if (v.find('/') != std::string::npos || v == "." || v == "..") {
      const fs::path dir = fs::path(v).is_absolute() ? fs::path(v) : base / v;
      if (auto r = robotIn(dir)) return *r;
      fail(path, "unknown robot '" + v + "': the directory " + dir.string() +
                     " (relative to the config file) has no model.yaml");
    }
    for (const auto& d : robots.dirs)
      if (auto r = robotIn(fs::path(d) / v)) return *r;
    std::vector<std::string> known;
    for (const auto& d : robots.dirs) {
      std::error_code ec;
      for (const auto& e : fs::directory_iterator(d, ec))
        if (fs::is_regular_file(e.path() / "model.yaml")) known.push_back(e.path().filename().string());
    }
    std::sort(known.begin(), known.end());
    known.erase(std::unique(known.begin(), known.end()), known.end());
    const std::string hint = robotIn(base / v) ? "; a robot directory of that name is next to the config file: write './" + v + "'" : "";
    fail(path, "unknown robot '" + v + "' (a name is looked up in " + join(robots.dirs) +
                   ", the directories with a model.yaml there are: " + join(known) + hint +
                   "; a robot elsewhere is given by its directory path, e.g. '../my_robot')");
  }
  static std::optional<ResolvedRobot> robotIn(const fs::path& dir) {
    std::error_code ec;
    if (!fs::is_regular_file(dir / "model.yaml", ec)) return std::nullopt;
    const fs::path abs = fs::canonical(dir, ec);
    if (ec) return std::nullopt;
    return ResolvedRobot{abs.filename().string(), abs.string(), (abs / "model.yaml").string()};
  }
  template <class F>
  auto toList(const YAML::Node& n, const std::string& path, const std::string& what, F element) const {
    if (!n.IsSequence()) fail(path, "expected a list of " + what + ", got " + shown(n));
    std::vector<decltype(element(n[0], path))> out;
    for (size_t i = 0; i < n.size(); ++i) out.push_back(element(n[i], path + "[" + std::to_string(i) + "]"));
    return out;
  }
};

/// Throws unless `n` is a mapping (or null = empty) whose keys are distinct strings.
void checkMapping(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (isNull(n)) return;
  if (!n.IsMap()) throw InputError(file + ": " + path + ": expected a mapping, got " + shown(n));
  std::set<std::string> seen;
  for (const auto& kv : n) {
    if (!kv.first.IsScalar()) throw InputError(file + ": " + path + ": keys must be plain strings");
    if (!seen.insert(kv.first.Scalar()).second)
      throw InputError(file + ": " + path + "." + kv.first.Scalar() + ": duplicate key");
  }
}

}  // namespace

// ------------------------------------------------------------- Config ----

Config::Config(std::string file, std::vector<Layer> layers, RobotSearchPath robots)
    : Config(std::make_shared<Shared>(Shared{std::move(file), std::move(robots), {}, {}, {}}), std::move(layers), "") {}

Config::Config(std::shared_ptr<Shared> shared, std::vector<Layer> layers, std::string prefix)
    : shared_(std::move(shared)), layers_(std::move(layers)), prefix_(std::move(prefix)) {
  for (const auto& l : layers_) checkMapping(l.node, shared_->file, l.path);
}

void Config::fail(const std::string& path, const std::string& what) const {
  throw InputError(shared_->file + ": " + path + ": " + what);
}

bool Config::has(const std::string& key) const {
  for (const auto& l : layers_) {
    const YAML::Node& n = l.node;
    if (!isNull(n) && n[key].IsDefined()) return true;
  }
  return false;
}

std::vector<std::string> Config::keys() const {
  std::set<std::string> all;
  for (const auto& l : layers_)
    if (!isNull(l.node))
      for (const auto& kv : l.node) all.insert(kv.first.Scalar());
  return {all.begin(), all.end()};
}

Config::Found Config::find(const std::string& key) const {
  for (auto l = layers_.rbegin(); l != layers_.rend(); ++l) {
    const YAML::Node& n = l->node;
    if (!isNull(n) && n[key].IsDefined()) return {n[key], l->path + "." + key};
  }
  std::vector<std::string> where;
  for (const auto& l : layers_) where.push_back(l.path);
  fail(layers_.front().path + "." + key, "missing required key (set it under " + join(where, " or ") + ")");
}

Config::Found Config::use(const std::string& key) const {
  Found f = find(key);
  shared_->read.insert(canonical(key));
  return f;
}

double Config::getDouble(const std::string& key, Sign sign) const {
  const Found f = use(key);
  return Converter{shared_->file, shared_->robots}.toDouble(f.node, f.path, sign);
}
int Config::getInt(const std::string& key, Sign sign) const {
  const Found f = use(key);
  return Converter{shared_->file, shared_->robots}.toInt(f.node, f.path, sign);
}
bool Config::getBool(const std::string& key) const {
  const Found f = use(key);
  return Converter{shared_->file, shared_->robots}.toBool(f.node, f.path);
}
std::string Config::getString(const std::string& key) const {
  const Found f = use(key);
  return Converter{shared_->file, shared_->robots}.toString(f.node, f.path);
}
std::string Config::getRobot(const std::string& key) const {
  const Found f = use(key);
  const ResolvedRobot r = Converter{shared_->file, shared_->robots}.toRobot(f.node, f.path);
  shared_->robots_resolved[f.node.Scalar()] = r;
  return f.node.Scalar();
}
std::vector<double> Config::getDoubles(const std::string& key, Sign sign) const {
  const Found f = use(key);
  const Converter c{shared_->file, shared_->robots};
  return c.toList(f.node, f.path, std::string("finite ") + Converter::signWord(sign) + "numbers",
                  [&](const YAML::Node& n, const std::string& p) { return c.toDouble(n, p, sign); });
}
std::vector<int> Config::getInts(const std::string& key, Sign sign) const {
  const Found f = use(key);
  const Converter c{shared_->file, shared_->robots};
  return c.toList(f.node, f.path, std::string(Converter::signWord(sign)) + "integers",
                  [&](const YAML::Node& n, const std::string& p) { return c.toInt(n, p, sign); });
}
std::vector<std::string> Config::getStrings(const std::string& key) const {
  const Found f = use(key);
  const Converter c{shared_->file, shared_->robots};
  return c.toList(f.node, f.path, "strings",
                  [&](const YAML::Node& n, const std::string& p) { return c.toString(n, p); });
}
std::vector<std::string> Config::getRobots(const std::string& key) const {
  const Found f = use(key);
  const Converter c{shared_->file, shared_->robots};
  return c.toList(f.node, f.path, "robot names or directories", [&](const YAML::Node& n, const std::string& p) {
    shared_->robots_resolved[n.Scalar()] = c.toRobot(n, p);
    return n.Scalar();
  });
}

Config Config::child(const std::string& key) const {
  const Found top = find(key);
  if (!isNull(top.node) && !top.node.IsMap()) fail(top.path, "expected a mapping, got " + shown(top.node));
  // Highest layers first while they hold a mapping: a non-mapping below is replaced.
  std::vector<Layer> sub;
  for (auto l = layers_.rbegin(); l != layers_.rend(); ++l) {
    const YAML::Node& n = l->node;
    if (isNull(n) || !n[key].IsDefined()) continue;
    if (!isNull(n[key]) && !n[key].IsMap()) break;
    sub.insert(sub.begin(), Layer{n[key], l->path + "." + key});
  }
  return Config(shared_, std::move(sub), canonical(key) + ".");
}

std::vector<Config> Config::children(const std::string& key) const {
  const Found f = find(key);
  if (!f.node.IsSequence()) fail(f.path, "expected a list of mappings, got " + shown(f.node));
  shared_->opened.insert(canonical(key));
  std::vector<Config> out;
  for (size_t i = 0; i < f.node.size(); ++i) {
    const std::string idx = "[" + std::to_string(i) + "]";
    if (!f.node[i].IsMap()) fail(f.path + idx, "expected a mapping, got " + shown(f.node[i]));
    out.push_back(Config(shared_, {Layer{f.node[i], f.path + idx}}, canonical(key) + idx + "."));
  }
  return out;
}

ResolvedRobot Config::resolveRobot(const std::string& robot) const {
  const auto it = shared_->robots_resolved.find(robot);
  if (it != shared_->robots_resolved.end()) return it->second;
  const ResolvedRobot r = Converter{shared_->file, shared_->robots}.toRobot(YAML::Node(robot), "robot");
  shared_->robots_resolved[robot] = r;
  return r;
}

void Config::checkValue(const ParamSpec& s) const {
  // Read through a probe that shares nothing with this Config's usage record.
  const Config probe(std::make_shared<Shared>(*shared_), layers_, prefix_);
  const Found f = find(s.key);
  const auto at = [&](size_t i) { return f.path + "[" + std::to_string(i) + "]"; };
  const auto checkChoice = [&](const std::string& v, const std::string& path) {
    if (!s.choices.empty() && std::find(s.choices.begin(), s.choices.end(), v) == s.choices.end())
      fail(path, "expected one of " + join(s.choices) + "; got '" + v + "'");
  };
  const auto checkMetricName = [&](const std::string& v, const std::string& path, const std::string& what) {
    if (s.metric_name && !isValidMetricName(v))
      fail(path, what + "'" + v + "' is not usable in a metric name (use letters, digits and _ . : = + -)");
  };
  // Size and, for distinct(), repeated values (compared by `id`, shown by `show`).
  const auto checkList = [&](const auto& values, auto id, auto show) {
    if (s.non_empty && values.empty()) fail(f.path, "expected a non-empty list, got an empty list");
    if (!s.distinct_values) return;
    for (size_t j = 0; j < values.size(); ++j)
      for (size_t i = 0; i < j; ++i)
        if (id(values[i]) == id(values[j]))
          fail(at(j), "duplicate value " + show(values[j]) + " (also at [" + std::to_string(i) + "])");
  };
  const auto same = [](const auto& v) { return v; };
  const auto quoted = [](const std::string& v) { return "'" + v + "'"; };
  const auto number = [](auto v) {
    std::ostringstream os;
    os << v;
    return os.str();
  };
  switch (s.type) {
    case ParamType::kDouble: probe.getDouble(s.key, s.sign); break;
    case ParamType::kInt: probe.getInt(s.key, s.sign); break;
    case ParamType::kBool: probe.getBool(s.key); break;
    case ParamType::kString: {
      const std::string v = probe.getString(s.key);
      checkChoice(v, f.path);
      checkMetricName(v, f.path, "");
      break;
    }
    case ParamType::kRobot: checkMetricName(probe.robotName(probe.getRobot(s.key)), f.path, "the robot name "); break;
    case ParamType::kDoubles: checkList(probe.getDoubles(s.key, s.sign), same, number); break;
    case ParamType::kInts: checkList(probe.getInts(s.key, s.sign), same, number); break;
    case ParamType::kStrings: {
      const auto values = probe.getStrings(s.key);
      checkList(values, same, quoted);
      for (size_t i = 0; i < values.size(); ++i) {
        checkChoice(values[i], at(i));
        checkMetricName(values[i], at(i), "");
      }
      break;
    }
    case ParamType::kRobots: {
      const auto values = probe.getRobots(s.key);
      checkList(values, [&](const std::string& v) { return probe.resolveRobot(v).dir; }, quoted);
      for (size_t i = 0; i < values.size(); ++i) checkMetricName(probe.robotName(values[i]), at(i), "the robot name ");
      break;
    }
    case ParamType::kMap: {
      const Config sub = probe.child(s.key);
      if (!s.fields.empty()) sub.validate(s.fields, "'" + s.key + "'");
      break;
    }
    case ParamType::kMapList: {
      const auto items = probe.children(s.key);
      if (s.non_empty && items.empty()) fail(f.path, "expected a non-empty list, got an empty list");
      std::vector<std::string> ids;
      for (size_t j = 0; j < items.size(); ++j) {
        if (!s.fields.empty()) items[j].validate(s.fields, "'" + s.key + "'");
        if (s.identity_fields.empty()) continue;
        std::string id;
        for (const auto& field : s.identity_fields) {
          if (!items[j].has(field)) continue;
          const auto spec = std::find_if(s.fields.begin(), s.fields.end(), [&](const ParamSpec& p) { return p.key == field; });
          const bool robot = spec != s.fields.end() && spec->type == ParamType::kRobot;
          id = robot ? items[j].robotName(items[j].getRobot(field)) : items[j].getString(field);
          break;
        }
        for (size_t i = 0; i < ids.size(); ++i)
          if (!id.empty() && ids[i] == id)
            fail(at(j), "duplicate entry '" + id + "' (also at [" + std::to_string(i) + "]); give each a distinct '" +
                            s.identity_fields.front() + "'");
        ids.push_back(id);
      }
      break;
    }
  }
}

void Config::validate(const Schema& schema, const std::string& owner) const {
  std::vector<std::string> allowed;
  for (const auto& s : schema) allowed.push_back(s.key);
  for (const auto& k : keys()) {
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end())
      fail(find(k).path, "unknown key for " + owner + " (allowed: " + join(allowed) + ")" + suggestion(k, allowed));
  }
  for (const auto& s : schema) {
    if (has(s.key)) checkValue(s);
    else if (s.required) find(s.key);  // throws "missing required key"
  }
}

void Config::checkAllUsed() const {
  for (const auto& k : keys()) {
    const std::string c = canonical(k);
    if (shared_->read.count(c)) continue;
    const Found f = find(k);
    if (f.node.IsMap()) {
      child(k).checkAllUsed();
    } else if (f.node.IsSequence() && shared_->opened.count(c)) {
      for (const auto& item : children(k)) item.checkAllUsed();
    } else {
      fail(f.path, "key was never read by the experiment, so it would have no effect on the results");
    }
  }
}

// ----------------------------------------------------- ExperimentFile ----

ExperimentFile ExperimentFile::load(const std::string& path, const RobotSearchPath& robots) {
  return parse(readTextFile(path, "the experiment file"), path, robots);
}

ExperimentFile ExperimentFile::parse(const std::string& text, const std::string& path, const RobotSearchPath& robots) {
  ExperimentFile f;
  f.path_ = path;
  f.text_ = text;
  f.robots_ = robots;
  f.name_ = fs::path(path).stem().string();
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": malformed YAML: " + e.what());
  }
  checkYamlBudget(root, path);  // before any walk over it (an alias bomb)
  if (!root.IsMap()) throw InputError(path + ": expected a mapping with keys experiment, params, tiers");
  checkMapping(root, path, "(top level)");
  const std::vector<std::string> top = {"experiment", "description", "seed", "params", "tiers"};
  for (const auto& kv : root) {
    const std::string k = kv.first.Scalar();
    if (std::find(top.begin(), top.end(), k) == top.end())
      throw InputError(path + ": " + k + ": unknown top-level key (allowed: " + join(top) + ")" + suggestion(k, top));
  }
  const Converter c{path, robots};
  if (!root["experiment"]) throw InputError(path + ": experiment: missing required key (the experiment kind)");
  f.kind_ = c.toString(root["experiment"], "experiment");
  if (root["description"]) f.description_ = c.toString(root["description"], "description");
  if (root["seed"]) {
    if (!root["seed"].IsScalar() || root["seed"].Scalar().find('-') != std::string::npos)
      c.fail("seed", "expected a non-negative integer, got " + shown(root["seed"]));
    try {
      f.seed_ = root["seed"].as<unsigned long long>();
    } catch (const YAML::Exception&) {
      c.fail("seed", "expected a non-negative integer, got " + shown(root["seed"]));
    }
    f.has_seed_ = true;
  }
  f.params_ = root["params"];
  checkMapping(f.params_, path, "params");
  f.tiers_ = root["tiers"];
  if (!f.tiers_) throw InputError(path + ": tiers: missing required key (at least 'quick' and 'full')");
  if (!f.tiers_.IsMap()) c.fail("tiers", "expected a mapping of tier name -> overrides, got " + shown(f.tiers_));
  checkMapping(f.tiers_, path, "tiers");
  for (const auto& t : {"quick", "full"})
    if (!f.tiers_[t]) c.fail("tiers", std::string("missing tier '") + t + "' (every experiment has quick and full)");
  for (const auto& kv : f.tiers_) checkMapping(kv.second, path, "tiers." + kv.first.Scalar());
  return f;
}

std::vector<std::string> ExperimentFile::tierNames() const {
  std::vector<std::string> names;
  for (const auto& kv : tiers_) names.push_back(kv.first.Scalar());
  return names;
}

Config ExperimentFile::tier(const std::string& tier) const {
  if (!tiers_[tier])
    throw InputError(path_ + ": tiers: no tier '" + tier + "' (available: " + join(tierNames()) + ")");
  return Config(path_, {{params_, "params"}, {tiers_[tier], "tiers." + tier}}, robots_);
}

}  // namespace dircon::experiment
