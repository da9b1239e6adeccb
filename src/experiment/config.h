#pragma once
// Strict, typed access to an experiment's YAML parameters.
//
// An experiment file (experiments/<name>.yaml) has the top-level keys
//   experiment: <kind>        the registered experiment to run (required)
//   description: <text>       free text (optional)
//   seed: <int >= 0>          RNG seed (optional; the CLI's --seed wins)
//   params: {...}             parameter defaults shared by every tier
//   tiers: {quick: {...}, full: {...}, ...}   per-tier overrides of params
// A tier's value is a mapping with the same shape as params; it is merged
// over params recursively: mappings merge key by key, any other value
// (scalar or list) replaces the default as a whole.
//
// Config is the merged view of one tier. Every value remembers where it came
// from, so an error names the file and the key path the user wrote, e.g.
//   experiments/x.yaml: tiers.quick.N[2]: expected a positive integer
// Reading a key marks it used; Config::checkAllUsed() rejects keys that were
// never read (they would have had no effect on the results).
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace dircon::experiment {

/// Constraint on the sign of a number.
enum class Sign { kAny, kPositive, kNonNegative };

/// The type of one declared parameter (the experiment's schema entry).
enum class ParamType {
  kDouble, kInt, kBool, kString, kRobot,      // scalars
  kDoubles, kInts, kStrings, kRobots,          // lists of scalars
  kMap,                                        // nested mapping (fields = its schema)
  kMapList,                                    // list of mappings (fields = schema of each)
};

/// One allowed parameter key: its type, sign constraint, allowed string
/// values, whether it must be present, and (for kMap/kMapList) its fields.
/// Build with chained setters:
///   ParamSpec("N", ParamType::kInts, "knot counts").positive()
///   ParamSpec("methods", ParamType::kStrings, "...").oneOf({"dircon", "hs"})
struct ParamSpec {
  ParamSpec(std::string key_, ParamType type_, std::string doc_ = "")
      : key(std::move(key_)), type(type_), doc(std::move(doc_)) {}
  ParamSpec& positive() { sign = Sign::kPositive; return *this; }
  ParamSpec& nonNegative() { sign = Sign::kNonNegative; return *this; }
  ParamSpec& optional() { required = false; return *this; }
  ParamSpec& nonEmpty() { non_empty = true; return *this; }  ///< lists: at least one element
  ParamSpec& distinct() { distinct_values = true; return *this; }  ///< lists of scalars: no value twice
  /// kString/kStrings/kRobot: every value (for a robot: its name) must be a
  /// valid metric name (letters, digits, _ . : = + -), as it becomes part of one.
  ParamSpec& metricName() { metric_name = true; return *this; }
  /// kMapList: entries are identified by the first of `fields` they hold
  /// (a robot field by the robot's name); two entries with the same identity
  /// are an error. E.g. distinctBy({"name", "robot"}).
  ParamSpec& distinctBy(std::vector<std::string> f) { identity_fields = std::move(f); return *this; }
  ParamSpec& oneOf(std::vector<std::string> values) { choices = std::move(values); return *this; }
  ParamSpec& withFields(std::vector<ParamSpec> f) { fields = std::move(f); return *this; }

  std::string key;
  ParamType type;
  std::string doc;
  Sign sign = Sign::kAny;
  bool required = true;
  bool non_empty = false;            ///< lists: reject [] (lists may be empty by default)
  bool distinct_values = false;      ///< lists of scalars: reject repeated values
  bool metric_name = false;          ///< values must be valid metric names
  std::vector<std::string> identity_fields;  ///< kMapList: fields identifying an entry
  std::vector<std::string> choices;  ///< allowed values of kString/kStrings (empty: any)
  std::vector<ParamSpec> fields;     ///< schema of kMap / kMapList entries
};
using Schema = std::vector<ParamSpec>;

/// Where `robot:` values are found. A value containing a '/' is a path to a
/// directory holding a model.yaml, relative to the config file's directory
/// (or absolute). A plain name is looked up as <dir>/<name>/model.yaml in
/// `dirs`, in order (the runner passes the --robots directories, then those
/// of $DIRCON_ROBOTS, then the suite's own robots/).
struct RobotSearchPath {
  RobotSearchPath(std::string dir) : dirs{std::move(dir)} {}  // NOLINT: one directory
  RobotSearchPath(std::vector<std::string> d) : dirs(std::move(d)) {}  // NOLINT
  std::vector<std::string> dirs;
};

/// A `robot:` value resolved to its directory.
struct ResolvedRobot {
  std::string name;        ///< the directory's name (labels, metric names)
  std::string dir;         ///< absolute, normalised directory
  std::string model_file;  ///< dir/model.yaml
};

/// Merged, usage-tracked view of the parameters of one tier (or of a nested
/// mapping inside them). Cheap to copy; copies share the usage record.
class Config {
 public:
  /// One source of values, lowest priority first: e.g. {params, "params"},
  /// {tiers.quick, "tiers.quick"}. Null nodes count as empty mappings.
  struct Layer {
    YAML::Node node;
    std::string path;
  };
  /// `file` names the source in error messages and is the base of relative
  /// robot paths; `robots` says where robot names are looked up (see kRobot).
  Config(std::string file, std::vector<Layer> layers, RobotSearchPath robots);

  bool has(const std::string& key) const;
  /// Keys present in any layer, sorted.
  std::vector<std::string> keys() const;

  double getDouble(const std::string& key, Sign sign = Sign::kAny) const;  ///< finite
  int getInt(const std::string& key, Sign sign = Sign::kAny) const;
  bool getBool(const std::string& key) const;
  std::string getString(const std::string& key) const;
  /// A robot, as written: a name on the search path or a directory path
  /// (see RobotSearchPath); InputError if it does not resolve.
  std::string getRobot(const std::string& key) const;
  std::vector<double> getDoubles(const std::string& key, Sign sign = Sign::kAny) const;
  std::vector<int> getInts(const std::string& key, Sign sign = Sign::kAny) const;
  std::vector<std::string> getStrings(const std::string& key) const;
  std::vector<std::string> getRobots(const std::string& key) const;
  /// Nested mapping (merged across layers like the top level).
  Config child(const std::string& key) const;
  /// List of mappings (a list is never merged: the highest layer's wins).
  std::vector<Config> children(const std::string& key) const;

  /// Where `key` was written, e.g. "tiers.quick.N" (InputError if absent).
  std::string keyPath(const std::string& key) const { return find(key).path; }
  /// For checks across keys that the schema cannot express: throws
  /// InputError "<file>: <keyPath(key)><suffix>: <what>", e.g.
  /// cfg.invalid("N", "[2]", "must be a multiple of input_segments").
  [[noreturn]] void invalid(const std::string& key, const std::string& suffix, const std::string& what) const {
    fail(keyPath(key) + suffix, what);
  }

  /// Resolves a robot value (as getRobot returned it); InputError if it
  /// does not resolve. Every resolved robot is recorded (robotsResolved()).
  ResolvedRobot resolveRobot(const std::string& robot) const;
  /// resolveRobot(robot).model_file.
  std::string robotModelFile(const std::string& robot) const { return resolveRobot(robot).model_file; }
  /// resolveRobot(robot).name.
  std::string robotName(const std::string& robot) const { return resolveRobot(robot).name; }
  /// The robots resolved so far by this Config and its copies and children:
  /// value as written -> resolution (for provenance).
  const std::map<std::string, ResolvedRobot>& robotsResolved() const { return shared_->robots_resolved; }
  const RobotSearchPath& robotSearchPath() const { return shared_->robots; }
  const std::string& file() const { return shared_->file; }

  /// Throws InputError for the first key not in `schema`, the first missing
  /// required key, or the first value of the wrong type. Does not mark keys
  /// used. `owner` names who declared the schema (e.g. "experiment 'x'").
  void validate(const Schema& schema, const std::string& owner) const;
  /// Throws InputError naming the first present key that was never read.
  void checkAllUsed() const;

 private:
  struct Shared {
    std::string file;
    RobotSearchPath robots;
    std::set<std::string> read;    ///< canonical paths read as values ("N", "solver.tol")
    std::set<std::string> opened;  ///< canonical paths of lists read via children()
    std::map<std::string, ResolvedRobot> robots_resolved;
  };
  struct Found {
    YAML::Node node;
    std::string path;  ///< source key path, e.g. "tiers.quick.N"
  };
  Config(std::shared_ptr<Shared> shared, std::vector<Layer> layers, std::string prefix);
  Found find(const std::string& key) const;  ///< throws "missing key" if absent
  Found use(const std::string& key) const;   ///< find + mark read
  std::string canonical(const std::string& key) const { return prefix_ + key; }
  [[noreturn]] void fail(const std::string& path, const std::string& what) const;
  void checkValue(const ParamSpec& spec) const;

  std::shared_ptr<Shared> shared_;
  std::vector<Layer> layers_;  ///< lowest priority first
  std::string prefix_;         ///< canonical path of this mapping + "." ("" at top)
};

/// A parsed experiment file: its top-level keys and one Config per tier.
class ExperimentFile {
 public:
  /// Reads and checks the top-level structure (keys, types, tiers quick and
  /// full present). `robots` is passed to every Config.
  static ExperimentFile load(const std::string& path, const RobotSearchPath& robots);
  /// Parses YAML text; `path` is used for messages, the default name and as
  /// the base of relative robot paths.
  static ExperimentFile parse(const std::string& text, const std::string& path, const RobotSearchPath& robots);

  const std::string& path() const { return path_; }
  const std::string& text() const { return text_; }
  /// The experiment kind (registry key), from `experiment:`.
  const std::string& kind() const { return kind_; }
  /// Results directory name: the file name without extension.
  const std::string& name() const { return name_; }
  const std::string& description() const { return description_; }
  bool hasSeed() const { return has_seed_; }
  unsigned long long seed() const { return seed_; }
  std::vector<std::string> tierNames() const;
  /// params merged with tiers.<tier>; InputError if the tier does not exist.
  Config tier(const std::string& tier) const;

 private:
  std::string path_, text_, kind_, name_, description_;
  RobotSearchPath robots_{std::vector<std::string>{}};
  bool has_seed_ = false;
  unsigned long long seed_ = 0;
  YAML::Node params_, tiers_;
};

}  // namespace dircon::experiment
