#include "experiment/speed_sweep.h"

#include <cmath>
#include <sstream>

#include "experiment/trajectory_config.h"

namespace dircon::experiment {

TableSpec speedSweepTableSpec() {
  return {"speed_sweep",
          {{"speed_bound", "m/s", "min_average_speed of this row's solves"},
           {"method", "", "transcription"},
           {"status", "", "ok, or 'no plan' if no sub-run of this speed succeeded (its results are then nan)"},
           {"successes", "1", "sub-runs that solved and passed the checks (of `seeds`)"},
           {"cost", "mixed", "least cost among the successes (nan: none)"},
           {"cot", "1", "cost of transport of the best plan"},
           {"step_length", "m", "distance of the best plan along forward_coordinate (one step of a half cycle)"},
           {"duration", "s", "duration of the best plan"},
           {"cadence", "steps/min", "60 / duration (one step per plan)"},
           {"average_speed", "m/s", "distance / duration of the best plan"}},
          "one speed bound and method of a speed sweep: its best plan"};
}

std::vector<double> parseSpeedSweep(const Config& cfg, int forward_index) {
  if (!cfg.has("speed_sweep")) return {};
  if (forward_index < 0) cfg.invalid("speed_sweep", "", "needs forward_coordinate");
  const std::vector<double> v = cfg.getDoubles("speed_sweep", Sign::kPositive);
  if (v.empty()) cfg.invalid("speed_sweep", "", "expected a non-empty list of speeds [m/s]");
  if (static_cast<int>(v.size()) > kMaxSweepSpeeds)
    cfg.invalid("speed_sweep", "", "at most " + std::to_string(kMaxSweepSpeeds) + " speeds (kMaxSweepSpeeds)");
  for (size_t i = 1; i < v.size(); ++i)
    if (!(v[i] > v[i - 1]))
      cfg.invalid("speed_sweep", "[" + std::to_string(i) + "]",
                  "the speeds must be strictly ascending (" + std::to_string(v[i]) + " after " +
                      std::to_string(v[i - 1]) + ")");
  return v;
}

std::string speedPrefix(double v) {
  std::ostringstream s;
  s << "v" << v << ".";
  return s.str();
}

void addSweepRows(Table& table, const RunContext& ctx, const TrajectoryProblem& p, double speed) {
  const auto& m = ctx.metrics();
  const auto get = [&](const std::string& key) {
    const auto it = m.find(key);
    return it == m.end() ? NAN : it->second;
  };
  for (transcription::Method method : p.methods) {
    const std::string key = speedPrefix(speed) + transcription::toString(method);
    const double duration = get(key + ".best.duration");
    const double successes = get(key + ".successes");
    table.addRow({speed, transcription::toString(method), successes > 0 ? "ok" : "no plan",
                  static_cast<long long>(successes),
                  get(key + ".best.cost"), get(key + ".best.cot"), get(key + ".best.distance"), duration,
                  60.0 / duration, get(key + ".best.average_speed")});
  }
}

}  // namespace dircon::experiment
