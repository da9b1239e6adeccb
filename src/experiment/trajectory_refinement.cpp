#include "experiment/trajectory_refinement.h"

#include <cmath>

#include "transcription/error_estimate.h"
#include "experiment/plan_accuracy.h"
#include "experiment/trajectory_config.h"
#include "reference/open_loop_check.h"

namespace dircon::experiment {

namespace tr = transcription;

namespace {

/// nlohmann writes NaN as null; read it back as NaN.
double number(const nlohmann::json& j) { return j.is_null() ? NAN : j.get<double>(); }

nlohmann::json toJson(const tr::RefinementRound& r) {
  nlohmann::json j = {{"knots", r.knots},
                      {"success", r.success},
                      {"status", r.status},
                      {"cost", r.cost},
                      {"max_violation", r.max_violation},
                      {"cpu_seconds", r.cpu_seconds},
                      {"wall_seconds", r.wall_seconds},
                      {"iterations", r.iterations},
                      {"max_position_estimate", r.max_position_estimate},
                      {"max_velocity_estimate", r.max_velocity_estimate},
                      {"over_tolerance", r.over_tolerance}};
  j["max_replay_deviation"] = r.max_replay_deviation ? nlohmann::json(*r.max_replay_deviation) : nlohmann::json(nullptr);
  return j;
}

tr::RefinementRound roundFromJson(const nlohmann::json& j) {
  tr::RefinementRound r;
  r.knots = j.at("knots").get<std::vector<int>>();
  r.success = j.at("success").get<bool>();
  r.status = j.at("status").get<std::string>();
  r.cost = number(j.at("cost"));
  r.max_violation = number(j.at("max_violation"));
  r.cpu_seconds = number(j.at("cpu_seconds"));
  r.wall_seconds = number(j.at("wall_seconds"));
  r.iterations = j.at("iterations").get<int>();
  r.max_position_estimate = number(j.at("max_position_estimate"));
  r.max_velocity_estimate = number(j.at("max_velocity_estimate"));
  r.over_tolerance = j.at("over_tolerance").get<std::vector<int>>();
  if (!j.at("max_replay_deviation").is_null()) r.max_replay_deviation = j.at("max_replay_deviation").get<double>();
  return r;
}

std::string knotText(const std::vector<int>& knots) {
  std::string out;
  for (int K : knots) out += (out.empty() ? "" : " ") + std::to_string(K);
  return out;
}

/// A number, or an empty cell where there is none.
Cell numberCell(double v) { return std::isfinite(v) ? Cell(v) : Cell(""); }

}  // namespace

std::function<trajectory::PlanSegmentErrors(const trajectory::Trajectory&)> segmentEstimator(const TrajectoryProblem& p) {
  return [&p](const trajectory::Trajectory& plan) { return tr::estimateSegmentErrors(p.model, plan); };
}

std::optional<double> maxSegmentReplayDeviation(const TrajectoryProblem& p, const trajectory::Trajectory& plan) {
  const reference::OpenLoopCheck check = reference::checkOpenLoop(p.model, plan, *openLoopOptions(p));
  if (!check.ok()) return std::nullopt;
  return check.max_segment_deviation;
}

nlohmann::json toJson(const SubRunRefinement& r) {
  nlohmann::json rounds = nlohmann::json::array();
  for (const auto& round : r.rounds) rounds.push_back(toJson(round));
  return {{"status", r.status}, {"rounds", rounds}};
}

SubRunRefinement subRunRefinementFromJson(const nlohmann::json& j) {
  SubRunRefinement r;
  r.status = j.at("status").get<std::string>();
  for (const auto& round : j.at("rounds")) r.rounds.push_back(roundFromJson(round));
  return r;
}

TableSpec refinementTableSpec() {
  return {"refinement",
          {{"method", "", "transcription"},
           {"seed_index", "1", "i = 0 .. K-1"},
           {"round", "1", "0: the coarse solve from the seed; r > 0: refinement round r, seeded from round r - 1"},
           {"status", "", "ok, or why the round failed (solver status, violation, estimate)"},
           {"knots", "1", "K per mode, in mode order, space-separated"},
           {"iterations", "1", "Ipopt iterations of the round"},
           {"cpu_seconds", "s", "CPU time of the round's solve"},
           {"cost", "mixed", "optimal cost of the round"},
           {"max_position_estimate", "m|rad", "largest per-segment position estimate (transcription/error_estimate.h)"},
           {"max_velocity_estimate", "m/s|rad/s", "largest per-segment velocity estimate"},
           {"max_replay_deviation", "m|rad (q), m/s|rad/s (v)", "largest IDA segment replay deviation (open_loop)"},
           {"modes_over_tolerance", "1", "modes whose estimate exceeds a tolerance (refined in the next round)"}},
          "one round of the mesh refinement of one sub-run (transcription/mesh_refinement.h)"};
}

void addRefinementRows(Table& table, const std::string& method, int seed_index, const SubRunRefinement& r) {
  for (size_t i = 0; i < r.rounds.size(); ++i) {
    const tr::RefinementRound& round = r.rounds[i];
    const bool estimated = !std::isnan(round.max_position_estimate);
    const std::string status = !round.success ? round.status : estimated ? "ok" : "estimate_failed";
    table.addRow({method, seed_index, static_cast<int>(i), status, knotText(round.knots), round.iterations, round.cpu_seconds,
                  round.cost, numberCell(round.max_position_estimate), numberCell(round.max_velocity_estimate),
                  round.max_replay_deviation ? Cell(*round.max_replay_deviation) : Cell(""),
                  static_cast<int>(round.over_tolerance.size())});
  }
}

void recordRefinementMetrics(RunContext& ctx, const std::string& method, const SubRunRefinement& r,
                             const std::vector<tr::ModeSpec>& modes) {
  const std::string key = method + ".refinement.";
  ctx.metric(key + "rounds", static_cast<double>(r.rounds.size()) - 1);
  for (size_t i = 0; i < r.rounds.size(); ++i) {
    const tr::RefinementRound& round = r.rounds[i];
    const std::string at = key + "round" + std::to_string(i) + ".";
    for (size_t j = 0; j < round.knots.size() && j < modes.size(); ++j)
      ctx.metric(at + "knots." + modes[j].name, round.knots[j]);
    ctx.metric(at + "cost", round.cost);
    ctx.metric(at + "iterations", round.iterations);
    ctx.metric(at + "cpu_seconds", round.cpu_seconds);
    ctx.metric(at + "max_position_estimate", round.max_position_estimate);
    ctx.metric(at + "max_velocity_estimate", round.max_velocity_estimate);
    if (round.max_replay_deviation) ctx.metric(at + "max_replay_deviation", *round.max_replay_deviation);
  }
  ctx.metric(key + "cost_change", r.rounds.back().cost - r.rounds.front().cost);
  ctx.metric(key + "tolerances_met", r.toleranceMet() ? 1.0 : 0.0);
}

}  // namespace dircon::experiment
