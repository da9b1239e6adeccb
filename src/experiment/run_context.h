#pragma once
// What an experiment sees while it runs: tier, seeded RNG, a logger, and the
// sinks for its results (named scalar metrics, CSV tables, failed sub-runs).
// Nothing reaches disk until the experiment returns; the runner then writes
// everything at once (see runner.h), so a crash leaves no partial results.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <random>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "experiment/worker_pool.h"
#include "multibody/terrain.h"

namespace dircon::trajectory {
class Trajectory;
}

namespace dircon::experiment {

/// One CSV cell: a number or a string. Integers are written exactly,
/// doubles with 17 significant digits (round-trip).
class Cell {
 public:
  Cell(double v) : kind_(Kind::kDouble), d_(v) {}
  template <class T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  Cell(T v) : kind_(Kind::kInt), i_(static_cast<long long>(v)) {}
  Cell(std::string v) : kind_(Kind::kString), s_(std::move(v)) {}
  Cell(const char* v) : kind_(Kind::kString), s_(v) {}

  bool isString() const { return kind_ == Kind::kString; }
  bool isDouble() const { return kind_ == Kind::kDouble; }
  double asDouble() const { return d_; }
  const std::string& asString() const { return s_; }
  /// The CSV text of the cell (strings quoted when they hold , " or newlines).
  std::string csv() const;

 private:
  enum class Kind { kDouble, kInt, kString } kind_;
  double d_ = 0;
  long long i_ = 0;
  std::string s_;
};

/// One column of a table: its name (the CSV header), its unit ("s", "m",
/// "1" for a dimensionless number, "" for text such as a name or a status)
/// and what it means.
struct Column {
  std::string name, unit, meaning;
};

/// A table's schema, declared once per experiment at registration
/// (DIRCON_REGISTER_EXPERIMENT's tables argument). The CSV header, the
/// schema file <results>/<name>.schema.json written beside the CSV, `dircon
/// list` and the plotting scripts all take the columns from it.
struct TableSpec {
  std::string name;  ///< file stem: <name>.csv, <name>.schema.json
  std::vector<Column> columns;
  std::string meaning;  ///< one row is ...
};

/// A named CSV table with fixed columns, written as <results>/<name>.csv.
///
/// A non-finite double is accepted only in a row that is marked failed:
/// the table has a column "status" and the row's status is not "ok". Any
/// other NaN/inf is an ArgumentError, so failures never pass as results.
class Table {
 public:
  /// ArgumentError for no columns, an unnamed or duplicate column.
  explicit Table(TableSpec spec);
  /// Appends a row; ArgumentError on a wrong cell count or an unmarked NaN/inf.
  void addRow(std::vector<Cell> row);
  const std::string& name() const { return spec_.name; }
  const TableSpec& spec() const { return spec_; }
  std::vector<std::string> columns() const;
  size_t rowCount() const { return rows_.size(); }
  std::string csv() const;
  /// {"table", "meaning", "columns": [{"name", "unit", "meaning"}, ...]} as JSON text.
  std::string schemaJson() const;

 private:
  TableSpec spec_;
  int status_column_ = -1;
  std::vector<std::vector<Cell>> rows_;
};

/// A sub-run that did not produce a result (solver failure, divergence...).
struct Failure {
  std::string name;    ///< what failed, e.g. "four_bar.dircon.N=80"
  std::string reason;  ///< why, e.g. "Ipopt: Maximum_Iterations_Exceeded"
};

/// How a run's sub-runs are computed (RunContext::subRuns): by default on
/// local worker processes (runTasks); the runner installs a resumable
/// campaign (campaign.h) that stores each finished sub-run, reads back
/// those an interrupted run finished, or hands them to Slurm array tasks.
/// `call` counts the subRuns() calls of the run from 0 (a run is
/// deterministic, so call and index name a sub-run across processes).
class SubRunExecutor {
 public:
  virtual ~SubRunExecutor() = default;
  virtual std::vector<TaskOutcome> run(int call, int n, int workers, const std::function<std::string(int)>& task,
                                       const TaskProgress& progress) = 0;
};

class RunContext {
 public:
  /// `work_dir` is where extra files (filePath) go; `out` receives the log;
  /// `tables` are the experiment's declared tables (see table()).
  RunContext(std::string name, std::string tier, std::uint64_t seed, std::filesystem::path work_dir,
             std::ostream& out, std::vector<TableSpec> tables = {});
  ~RunContext();
  RunContext(const RunContext&) = delete;
  RunContext& operator=(const RunContext&) = delete;

  const std::string& name() const { return name_; }  ///< results directory name
  const std::string& tier() const { return tier_; }
  std::uint64_t seed() const { return seed_; }
  /// The run's RNG, seeded with seed(). Use it (or seeds drawn from it) for
  /// every random choice so that a run is reproducible from provenance.json.
  std::mt19937_64& rng() { return rng_; }
  /// Log stream: goes to stdout and to <results>/log.txt.
  std::ostream& log() { return log_; }

  /// The run's independent sub-runs task(0) ... task(n - 1), each returning
  /// its result as text, on `workers` worker processes (0: one per core;
  /// `dircon run --workers` overrides it): runTasks (worker_pool.h) through
  /// the run's executor (resume, Slurm: campaign.h). The outcomes come back
  /// in index order; a task must depend on its index only (seeded by it),
  /// never on shared state or on the other tasks, so that the metrics do
  /// not depend on the worker count, the order or the machine they ran on.
  std::vector<TaskOutcome> subRuns(int n, int workers, const std::function<std::string(int)>& task,
                                   const TaskProgress& progress = nullptr);
  /// Installs the executor of subRuns (nullptr: local workers); not owned.
  void setSubRunExecutor(SubRunExecutor* executor) { executor_ = executor; }

  /// Records a scalar result, e.g. metric("four_bar.dircon.order", 2.97).
  /// ArgumentError for a NaN/inf (record fail() instead), an invalid name
  /// (allowed: letters, digits, _ . : = + -) or a name recorded before.
  void metric(const std::string& name, double value);
  /// Records that sub-run `name` failed; it is listed in failures.json and
  /// by `dircon check`, and a metric of that name can no longer be recorded.
  void fail(const std::string& name, const std::string& reason);
  /// Starts the declared table <name> (written as <name>.csv and
  /// <name>.schema.json); ArgumentError if it was not declared, was started
  /// before, or its name is not a plain file stem. The reference stays valid
  /// for the whole run.
  Table& table(const std::string& name);
  /// Path for an extra output file inside the results directory.
  std::filesystem::path filePath(const std::string& file_name) const;
  /// Writes `plan` beside the metrics as the trajectory file
  /// <results>/<name>.trajectory.json (format: src/trajectory/README.md),
  /// tagged with the robot of `model_file` (Config::robotModelFile) and its
  /// model hash, and the terrain the plan was made on (stored so that the
  /// figures never guess it); returns its path. ArgumentError for a name that
  /// is not a plain file stem or was saved before, or a plan of another robot.
  std::filesystem::path saveTrajectory(const std::string& name, const trajectory::Trajectory& plan,
                                       const std::string& model_file,
                                       const std::optional<multibody::Terrain>& terrain = std::nullopt);
  /// The names saved by saveTrajectory, in order.
  const std::vector<std::string>& trajectories() const { return trajectories_; }

  const std::map<std::string, double>& metrics() const { return metrics_; }
  const std::vector<Failure>& failures() const { return failures_; }
  const std::vector<std::unique_ptr<Table>>& tables() const { return tables_; }
  std::string logText() const { return log_copy_.str(); }

 private:
  class TeeBuf;
  std::string name_, tier_;
  std::uint64_t seed_;
  std::filesystem::path work_dir_;
  std::mt19937_64 rng_;
  std::ostringstream log_copy_;
  std::unique_ptr<TeeBuf> tee_;
  std::ostream log_;
  std::map<std::string, double> metrics_;
  std::vector<Failure> failures_;
  std::vector<TableSpec> declared_;
  std::vector<std::unique_ptr<Table>> tables_;
  std::vector<std::string> trajectories_;
  SubRunExecutor* executor_ = nullptr;
  int subrun_calls_ = 0;
};

/// True if `name` is a valid metric / sub-run name (non-empty; letters,
/// digits and _ . : = + -).
bool isValidMetricName(const std::string& name);

}  // namespace dircon::experiment
