#include "experiment/run_context.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {

bool isValidMetricName(const std::string& name) {
  if (name.empty()) return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || std::string("_.:=+-").find(c) != std::string::npos))
      return false;
  return true;
}

namespace {
bool isValidFileStem(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) return false;
  return true;
}
}  // namespace

// --------------------------------------------------------------- Cell ----

std::string Cell::csv() const {
  switch (kind_) {
    case Kind::kInt: return std::to_string(i_);
    case Kind::kDouble: {
      if (std::isnan(d_)) return "nan";
      if (std::isinf(d_)) return d_ > 0 ? "inf" : "-inf";
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.17g", d_);
      return buf;
    }
    case Kind::kString:
      if (s_.find_first_of(",\"\n\r") == std::string::npos) return s_;
      std::string q = "\"";
      for (char c : s_) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
      return q + "\"";
  }
  return "";
}

// -------------------------------------------------------------- Table ----

Table::Table(TableSpec spec) : spec_(std::move(spec)) {
  const auto& cols = spec_.columns;
  const std::string& name_ = spec_.name;
  if (cols.empty()) throw ArgumentError("table '" + name_ + "': needs at least one column");
  for (size_t i = 0; i < cols.size(); ++i) {
    if (cols[i].name.empty()) throw ArgumentError("table '" + name_ + "': column " + std::to_string(i) + " has no name");
    for (size_t j = 0; j < i; ++j)
      if (cols[j].name == cols[i].name)
        throw ArgumentError("table '" + name_ + "': duplicate column '" + cols[i].name + "'");
    if (cols[i].name == "status") status_column_ = static_cast<int>(i);
  }
}

std::vector<std::string> Table::columns() const {
  std::vector<std::string> names;
  for (const auto& c : spec_.columns) names.push_back(c.name);
  return names;
}

std::string Table::schemaJson() const {
  nlohmann::json cols = nlohmann::json::array();
  for (const auto& c : spec_.columns) cols.push_back({{"name", c.name}, {"unit", c.unit}, {"meaning", c.meaning}});
  return nlohmann::json{{"table", spec_.name}, {"meaning", spec_.meaning}, {"columns", cols}}.dump(2) + "\n";
}

void Table::addRow(std::vector<Cell> row) {
  const std::string where = "table '" + spec_.name + "' row " + std::to_string(rows_.size());
  if (row.size() != spec_.columns.size())
    throw ArgumentError(where + ": has " + std::to_string(row.size()) + " cells, expected " +
                        std::to_string(spec_.columns.size()));
  const bool failed_row = status_column_ >= 0 && !(row[status_column_].isString() && row[status_column_].asString() == "ok");
  if (status_column_ >= 0 && !row[status_column_].isString())
    throw ArgumentError(where + ": column 'status' must be a string (\"ok\" or a failure reason)");
  for (size_t i = 0; i < row.size(); ++i)
    if (row[i].isDouble() && !std::isfinite(row[i].asDouble()) && !failed_row)
      throw ArgumentError(where + ": column '" + spec_.columns[i].name +
                          "' is not finite; mark the row failed (a 'status' column != \"ok\") or record a number");
  rows_.push_back(std::move(row));
}

std::string Table::csv() const {
  std::string out;
  for (size_t i = 0; i < spec_.columns.size(); ++i) out += (i ? "," : "") + Cell(spec_.columns[i].name).csv();
  out += "\n";
  for (const auto& r : rows_) {
    for (size_t i = 0; i < r.size(); ++i) out += (i ? "," : "") + r[i].csv();
    out += "\n";
  }
  return out;
}

// --------------------------------------------------------- RunContext ----

/// Stream buffer that copies every character to two streams.
class RunContext::TeeBuf : public std::streambuf {
 public:
  TeeBuf(std::ostream& a, std::ostream& b) : a_(a), b_(b) {}

 protected:
  int overflow(int c) override {
    if (c == traits_type::eof()) return traits_type::not_eof(c);
    a_.put(static_cast<char>(c));
    b_.put(static_cast<char>(c));
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    a_.write(s, n);
    b_.write(s, n);
    return n;
  }
  int sync() override {
    a_.flush();
    return 0;
  }

 private:
  std::ostream& a_;
  std::ostream& b_;
};

RunContext::RunContext(std::string name, std::string tier, std::uint64_t seed, std::filesystem::path work_dir,
                       std::ostream& out, std::vector<TableSpec> tables)
    : name_(std::move(name)),
      tier_(std::move(tier)),
      seed_(seed),
      work_dir_(std::move(work_dir)),
      rng_(seed),
      tee_(std::make_unique<TeeBuf>(out, log_copy_)),
      log_(tee_.get()),
      declared_(std::move(tables)) {}

RunContext::~RunContext() { log_.flush(); }

std::vector<TaskOutcome> RunContext::subRuns(int n, int workers, const std::function<std::string(int)>& task,
                                             const TaskProgress& progress) {
  const int call = subrun_calls_++;
  if (executor_) return executor_->run(call, n, workers, task, progress);
  return runTasks(n, resolveWorkers(workers), task, progress);
}

void RunContext::metric(const std::string& name, double value) {
  if (!isValidMetricName(name))
    throw ArgumentError("metric '" + name + "': invalid name (use letters, digits and _ . : = + -)");
  if (!std::isfinite(value))
    throw ArgumentError("metric '" + name + "': value is not finite; record the sub-run with fail() instead");
  for (const auto& f : failures_)
    if (f.name == name) throw ArgumentError("metric '" + name + "': this name was already recorded as failed");
  if (!metrics_.emplace(name, value).second) throw ArgumentError("metric '" + name + "': recorded twice");
}

void RunContext::fail(const std::string& name, const std::string& reason) {
  if (!isValidMetricName(name))
    throw ArgumentError("fail('" + name + "'): invalid name (use letters, digits and _ . : = + -)");
  if (reason.empty()) throw ArgumentError("fail('" + name + "'): give a reason");
  if (metrics_.count(name)) throw ArgumentError("fail('" + name + "'): a metric of this name was already recorded");
  failures_.push_back({name, reason});
  log_ << "FAILED " << name << ": " << reason << std::endl;
}

Table& RunContext::table(const std::string& name) {
  if (!isValidFileStem(name) || name == "metrics" || name == "provenance" || name == "failures")
    throw ArgumentError("table '" + name + "': invalid or reserved name (use letters, digits, _ - .)");
  for (const auto& t : tables_)
    if (t->name() == name) throw ArgumentError("table '" + name + "': created twice");
  for (const auto& spec : declared_)
    if (spec.name == name) {
      tables_.push_back(std::make_unique<Table>(spec));
      return *tables_.back();
    }
  throw ArgumentError("table '" + name + "': not declared by the experiment (declare it with its columns, units and "
                      "meanings in DIRCON_REGISTER_EXPERIMENT)");
}

std::filesystem::path RunContext::filePath(const std::string& file_name) const {
  if (!isValidFileStem(file_name)) throw ArgumentError("filePath('" + file_name + "'): not a plain file name");
  const bool reserved = file_name == "metrics.json" || file_name == "provenance.json" || file_name == "failures.json" ||
                        file_name == "log.txt" ||
                        (file_name.size() > 4 && file_name.compare(file_name.size() - 4, 4, ".csv") == 0) ||
                        (file_name.size() > 12 && file_name.compare(file_name.size() - 12, 12, ".schema.json") == 0);
  if (reserved) throw ArgumentError("filePath('" + file_name + "'): reserved for the runner (use table() for CSV)");
  return work_dir_ / file_name;
}

std::filesystem::path RunContext::saveTrajectory(const std::string& name, const trajectory::Trajectory& plan,
                                                 const std::string& model_file,
                                                 const std::optional<multibody::Terrain>& terrain) {
  if (std::find(trajectories_.begin(), trajectories_.end(), name) != trajectories_.end())
    throw ArgumentError("saveTrajectory('" + name + "'): saved before");
  const std::filesystem::path path = filePath(name + ".trajectory.json");
  trajectory::saveTrajectory(path, plan, model_file, terrain);
  trajectories_.push_back(name);
  return path;
}

}  // namespace dircon::experiment
