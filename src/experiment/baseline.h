#pragma once
// Regression baselines: a results directory's metrics.json compared, metric
// by metric, with results/baselines/<name>.json:
//   {"experiment": <kind>, "tier": <tier>,
//    "config": {"name": <config name>, "sha256": <hash of the config file>},
//    "metrics": {"<name>": {"value": v, "abs_tol": a, "rel_tol": r}, ...}}
// The config identity (experiments/README.md, "Baselines") makes a check
// against another config's baseline, or against a baseline of an edited
// config, fail by name instead of on values; allow_config_mismatch turns
// that into a warning. A baseline without "config" (written before it existed) has an
// unknown identity: it is checked with a warning.
// A metric passes if |x - v| <= abs_tol + rel_tol * |v|. A metric may also
// say which way is better ("direction": "lower_is_better" or
// "higher_is_better"; the default, "two_sided", omitted in the file): a
// change beyond the tolerance in the better direction is then reported as
// IMPROVED ("update the baseline") and does not fail; in the other
// direction it still fails. A baseline metric missing from the run fails
// (with the failure reason if the run recorded that sub-run as failed);
// metrics the baseline does not know are warnings. A baseline without
// metrics is refused (a check against it would pass vacuously).
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dircon::experiment {

/// Which change of a metric is an improvement.
enum class Direction { kTwoSided, kLowerIsBetter, kHigherIsBetter };
/// "two_sided", "lower_is_better", "higher_is_better".
const char* toString(Direction d);

struct BaselineMetric {
  double value = 0;
  double abs_tol = 0;
  double rel_tol = 0;
  Direction direction = Direction::kTwoSided;
  double tolerance() const;  ///< abs_tol + rel_tol * |value|
};

/// Which config a baseline or a run comes from: its name (the results
/// directory's, the config file's stem) and the SHA-256 of its text.
struct ConfigIdentity {
  std::string name;
  std::string sha256;
};

struct Baseline {
  std::string experiment;
  std::string tier;
  std::map<std::string, BaselineMetric> metrics;
  std::optional<ConfigIdentity> config;  ///< absent: unknown (an older baseline)
};

/// What `dircon check` needs from a results directory.
struct RunResults {
  std::string experiment, tier;
  std::map<std::string, double> metrics;
  std::map<std::string, std::string> failures;  ///< sub-run name -> reason
  std::optional<ConfigIdentity> config;  ///< from provenance.json (name, config_sha256)
};

/// Strict readers: InputError naming the file and key path.
Baseline readBaseline(const std::filesystem::path& file);
RunResults readResults(const std::filesystem::path& results_dir);
/// Writes the baseline JSON atomically (temp file + rename).
void writeBaseline(const Baseline& baseline, const std::filesystem::path& file);

struct CheckRow {
  std::string name;
  std::optional<double> baseline, got;
  double tolerance = 0;
  bool pass = false;
  bool improved = false;  ///< beyond the tolerance in the better direction (pass stays true)
  std::string note;  ///< e.g. "missing from the run", "sub-run failed: ..."
};

struct CheckReport {
  std::vector<CheckRow> rows;         ///< one per baseline metric, sorted by name
  std::vector<std::string> errors;    ///< experiment/tier/config mismatches (failures)
  std::vector<std::string> warnings;  ///< extra metrics, failed sub-runs without baseline
  bool passed() const;
  size_t improvedCount() const;
  /// Aligned table: metric, baseline, got, |got-baseline|, tolerance,
  /// PASS/FAIL/IMPROVED, then the errors, warnings and a summary line.
  std::string text() const;
};

/// allow_config_mismatch: a different config name or hash is a warning,
/// not an error (comparing across configs on purpose).
CheckReport checkAgainstBaseline(const RunResults& run, const Baseline& baseline, bool allow_config_mismatch = false);

/// A baseline from a run: value = the run's metric; tolerances and direction
/// from `existing` for metrics it has, else (abs_tol, rel_tol, two-sided).
/// InputError if the run has no metrics (an empty baseline checks nothing).
Baseline makeBaseline(const RunResults& run, const std::optional<Baseline>& existing, double abs_tol,
                      double rel_tol);

}  // namespace dircon::experiment
