// The trajectory-optimisation experiment (issue 6; paper §IV, §V): one
// motion from a config (trajectory_config.h, experiments/README.md), each
// method solved from K seeded initial guesses in worker processes
// (worker_pool.h), per-sub-run metrics, the spread over the seeds, each
// method's best plan saved as a trajectory file, checked open loop
// against the IDA reference (reference/open_loop_check.h) and given the
// a-posteriori per-segment error estimate (transcription/error_estimate.h).
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "transcription/error_estimate.h"
#include "experiment/plan_accuracy.h"
#include "experiment/kinematics_command.h"
#include "experiment/plan_audit.h"
#include "experiment/plan_gait.h"
#include "experiment/registry.h"
#include "experiment/speed_sweep.h"
#include "experiment/trajectory_subrun.h"
#include "experiment/worker_pool.h"
#include "reference/open_loop_check.h"

namespace dircon::experiment {
namespace {

namespace tr = transcription;

const std::string kStateUnit = "m|rad (q), m/s|rad/s (v)";
const std::vector<TableSpec> kTables = {
    {"subruns",
     {{"method", "", "transcription"},
      {"seed_index", "1", "i = 0 .. K-1"},
      {"seed", "1", "seed of the initial guess (nominal pose, white-noise inputs)"},
      {"status", "", "ok, or why the sub-run failed (solver status or violation; its results are then nan)"},
      {"ipopt_status", "", "the solver's status after the post-solve manifold check"},
      {"iterations", "1", "Ipopt iterations"},
      {"cpu_seconds", "s", "CPU time of the solve (user + system)"},
      {"wall_seconds", "s", "wall time of the solve"},
      {"max_violation", "mixed", "largest constraint violation of the final iterate"},
      {"cost", "mixed", "optimal cost"},
      {"cot", "1", "(1/(M g d)) integral of sum_i |u_i qdot_i| dt over the actuated joints; empty if |d| < 1 mm"},
      {"duration", "s", "total duration of the plan"},
      {"distance", "m", "d = displacement of forward_coordinate, end - start"},
      {"average_speed", "m/s", "distance / duration"}},
     "one sub-run: one method, one seeded initial guess"},
    {"open_loop",
     {{"method", "", "transcription of the plan (its best seed)"},
      {"mode", "", "mode name, or jump:<mode> for the jump into it"},
      {"knot", "1", "knot index within the mode (-1 for a jump)"},
      {"t", "s", "time of the knot in the plan"},
      {"deviation", kStateUnit, "max over entries of |x_ida(t) - x_plan(t)|, IDA restarted at each mode's first knot"}},
     "one knot (or jump) of the open-loop IDA replay of a best plan"},
    {"open_loop_segments",
     {{"method", "", "transcription of the plan (its best seed)"},
      {"mode", "", "mode name"},
      {"segment", "1", "segment k within the mode, from knot k to knot k + 1"},
      {"t", "s", "time of knot k + 1 in the plan"},
      {"deviation", kStateUnit,
       "max over entries of |x_ida(t) - x_plan(t)|, IDA restarted at knot k; empty without a replay"},
      {"position", "m|rad", "max over q of |q_ida(t) - q_plan(t)| (the deviation's position part)"},
      {"velocity", "m/s|rad/s", "max over v of |v_ida(t) - v_plan(t)| (the deviation's velocity part)"},
      {"estimate_position", "m|rad",
       "a-posteriori estimate of the position part without IDA (RK4 from knot k, transcription/error_estimate.h)"},
      {"estimate_velocity", "m/s|rad/s", "the estimate's velocity part"}},
     "one segment of a best plan: its one-step error from the per-segment open-loop IDA replay (if configured) "
     "and the a-posteriori estimate"},
    auditTableSpec(),
    speedSweepTableSpec(),
    refinementTableSpec(),
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void spread(RunContext& ctx, const std::string& key, const std::vector<double>& v) {
  if (v.empty()) return;
  ctx.metric(key + ".min", *std::min_element(v.begin(), v.end()));
  ctx.metric(key + ".median", median(v));
  ctx.metric(key + ".max", *std::max_element(v.begin(), v.end()));
}

/// The per-segment metrics of one mode's replay.
void recordSegmentReplay(RunContext& ctx, const std::string& key, const reference::ModeDeviation& m) {
  if (m.segment_deviation.size() == 0) return;
  const trajectory::SegmentError most = tr::maxSegmentError(m.segment_errors);
  const std::string prefix = key + ".open_loop." + m.mode;
  ctx.metric(prefix + ".max_segment_deviation", m.max_segment_deviation);
  ctx.metric(prefix + ".max_segment_position", most.position);
  ctx.metric(prefix + ".max_segment_velocity", most.velocity);
  ctx.metric(prefix + ".worst_segment", tr::worstSegment(m.segment_errors));
}

void recordOpenLoop(RunContext& ctx, Table& table, const std::string& key, const reference::OpenLoopCheck& check) {
  for (const auto& m : check.modes) {
    if (!m.failure.empty()) {
      ctx.fail(key + ".open_loop." + m.mode, "IDA replay: " + m.failure);
      continue;
    }
    for (int k = 0; k < m.deviation.size(); ++k) table.addRow({key, m.mode, k, m.knot_times(k), m.deviation(k)});
    ctx.metric(key + ".open_loop." + m.mode + ".max_knot_deviation", m.max_deviation);
    ctx.metric(key + ".open_loop." + m.mode + ".end_deviation", m.end_deviation);
    recordSegmentReplay(ctx, key, m);
  }
  for (const auto& j : check.jumps) {
    table.addRow({key, "jump:" + check.modes[j.into].mode, -1, check.modes[j.into].knot_times(0), j.deviation});
    ctx.metric(key + ".open_loop.jump" + std::to_string(j.into) + ".deviation", j.deviation);
  }
  if (check.ok()) {
    ctx.metric(key + ".open_loop.max_deviation", check.max_deviation);
    ctx.metric(key + ".open_loop.max_segment_deviation", check.max_segment_deviation);
  }
}

/// A table cell of a number that may be missing (empty cell).
Cell optionalCell(bool present, double value) { return present && std::isfinite(value) ? Cell(value) : Cell(""); }

/// One row per segment of every mode of `plan`: the replay's parts (empty
/// cells without one, or where its mode failed) beside the estimate (empty
/// where its integration did not stay finite); the estimate's per-mode
/// maxima as metrics, or a failure naming the segment that blew up.
void recordSegments(RunContext& ctx, Table& segments, const std::string& key, const trajectory::Trajectory& plan,
                    const reference::OpenLoopCheck* check, const trajectory::PlanSegmentErrors& estimate) {
  for (size_t j = 0; j < estimate.size(); ++j) {
    const trajectory::ModeSegmentErrors& e = estimate[j];
    const reference::ModeDeviation* replay = check ? &check->modes[j] : nullptr;
    const bool replayed = replay && replay->segment_deviation.size() == static_cast<Eigen::Index>(e.segments.size());
    for (size_t k = 0; k < e.segments.size(); ++k) {
      const trajectory::SegmentError r = replayed ? replay->segment_errors.segments[k] : trajectory::SegmentError{};
      segments.addRow({key, e.mode, static_cast<int>(k), plan.mode(static_cast<int>(j)).knot_times(k + 1),
                       optionalCell(replayed, replayed ? replay->segment_deviation(k) : 0.0),
                       optionalCell(replayed, r.position), optionalCell(replayed, r.velocity),
                       optionalCell(true, e.segments[k].position), optionalCell(true, e.segments[k].velocity)});
    }
    const trajectory::SegmentError most = tr::maxSegmentError(e);
    const std::string name = key + ".error_estimate." + e.mode;
    if (std::isfinite(most.position) && std::isfinite(most.velocity)) {
      ctx.metric(name + ".max_position", most.position);
      ctx.metric(name + ".max_velocity", most.velocity);
    } else {
      ctx.fail(name, "segment " + std::to_string(tr::worstSegment(e)) +
                         ": the RK4 integration did not stay finite (an unbounded one-step error)");
    }
  }
}

/// A sub-run that produced no solve (its worker failed, or there was no plan to seed it from).
SubRunResult unsolved(const SubRunSpec& spec, const std::string& status) {
  SubRunResult r;
  r.spec = spec;
  r.status = r.ipopt_status = status;
  r.cpu_seconds = r.wall_seconds = r.max_violation = r.cost = NAN;
  return r;
}

/// The tables one run (or one speed of a sweep) adds rows to (refinement: with `refinement:` only).
struct RunTables {
  Table &subruns, &open_loop, &open_loop_segments, &audit;
  Table* refinement;
};

/// Tables, metrics, the saved best plan and its open-loop check of one
/// method's sub-runs (`results` in seed order); returns its best plan, if any.
std::optional<trajectory::Trajectory> recordMethod(const TrajectoryProblem& p, RunContext& ctx, RunTables& t,
                                                   const std::string& prefix, tr::Method method,
                                                   const std::vector<SubRunResult>& results) {
  const std::string key = prefix + tr::toString(method);
  std::vector<SubRunResult> ok;
  for (const SubRunResult& r : results) {
    if (r.audit) addAuditRows(t.audit, key, r.spec.index, *r.audit);
    if (r.refinement && t.refinement) addRefinementRows(*t.refinement, key, r.spec.index, *r.refinement);
    ctx.log() << r.log;
    ctx.log() << r.spec.label() << " seed " << r.spec.seed << ": " << r.status << "\n";
    const bool s = r.success;
    const Cell cot = s && r.cot ? Cell(*r.cot) : Cell("");
    t.subruns.addRow({key, r.spec.index, static_cast<long long>(r.spec.seed), r.status, r.ipopt_status,
                      r.iterations, r.cpu_seconds, r.wall_seconds, r.max_violation, s ? r.cost : NAN, cot,
                      s ? r.duration : NAN, s ? r.distance : NAN, s ? r.average_speed : NAN});
    if (s) ok.push_back(r);
    else ctx.fail(prefix + r.spec.label(), r.status + (r.message.empty() ? "" : ": " + r.message));
  }
  ctx.metric(key + ".successes", static_cast<double>(ok.size()));
  ctx.metric(key + ".success_rate", static_cast<double>(ok.size()) / p.seeds);
  if (ok.empty()) return std::nullopt;
  std::vector<double> its, cpu, cost;
  for (const auto& r : ok) its.push_back(r.iterations), cpu.push_back(r.cpu_seconds), cost.push_back(r.cost);
  spread(ctx, key + ".iterations", its);
  spread(ctx, key + ".cpu_seconds", cpu);
  spread(ctx, key + ".cost", cost);
  // The best plan: least cost; costs within a relative 1e-9 of the least
  // are ties (round-off between platforms), won by the lowest seed index.
  const double least = *std::min_element(cost.begin(), cost.end());
  const SubRunResult& best = *std::find_if(ok.begin(), ok.end(), [&](const SubRunResult& r) {
    return r.cost <= least + 1e-9 * std::abs(least) + 1e-15;
  });
  ctx.log() << key << ": best plan from seed index " << best.spec.index << " (seed " << best.spec.seed << ")\n";
  ctx.metric(key + ".best.seed_index", best.spec.index);
  ctx.metric(key + ".best.cost", best.cost);
  ctx.metric(key + ".best.max_violation", best.max_violation);
  ctx.metric(key + ".best.duration", best.duration);
  if (p.forward_index >= 0) {
    ctx.metric(key + ".best.distance", best.distance);
    ctx.metric(key + ".best.average_speed", best.average_speed);
  }
  if (best.cot) ctx.metric(key + ".best.cot", *best.cot);
  for (const auto& w : best.audit->checks) ctx.metric(key + ".best.audit." + trajectory::toString(w.check) + ".max", w.value);
  if (best.refinement) recordRefinementMetrics(ctx, key, *best.refinement, p.modes);
  trajectory::Trajectory plan = subRunPlan(p, best);
  recordGait(ctx, key, p, plan);  // plan_gait.h
  ctx.saveTrajectory(key + ".best", plan, p.model_file, p.options.terrain);
  std::optional<reference::OpenLoopCheck> check;
  if (const auto ida = openLoopOptions(p)) {
    check = reference::checkOpenLoop(p.model, plan, *ida);
    recordOpenLoop(ctx, t.open_loop, key, *check);
    ctx.log() << segmentErrorText(key + ": open-loop segment replay", plan, check->segmentErrors());
  }
  const trajectory::PlanSegmentErrors estimate = tr::estimateSegmentErrors(p.model, plan);
  ctx.log() << segmentErrorText(key + ": a-posteriori error estimate", plan, estimate);
  recordSegments(ctx, t.open_loop_segments, key, plan, check ? &*check : nullptr, estimate);
  return plan;
}

/// Every method's sub-runs of `p`, recorded under `prefix` ("" for a plain run).
void runMethods(const TrajectoryProblem& p, RunContext& ctx, RunTables& tables, const std::string& prefix) {
  const int workers = resolveWorkers(p.workers);
  // Phase 0: the methods seeded at random (§V); phase 1: those seeded from
  // another method's best plan of this run (initial_guess.from_method).
  std::map<tr::Method, trajectory::Trajectory> best_plans;
  for (int phase : {0, 1}) {
    std::vector<tr::Method> methods;
    for (tr::Method m : p.methods)
      if (p.seed_from_method.count(m) == static_cast<size_t>(phase)) methods.push_back(m);
    if (methods.empty()) continue;
    std::vector<SubRunSpec> specs;
    std::vector<const trajectory::Trajectory*> plans;
    for (tr::Method method : methods) {
      const trajectory::Trajectory* plan = nullptr;
      if (phase == 1) {
        const tr::Method source = p.seed_from_method.at(method);
        const auto it = best_plans.find(source);
        plan = it == best_plans.end() ? nullptr : &it->second;
        ctx.log() << tr::toString(method) << ": seeded from " << tr::toString(source) << "'s best plan"
                  << (plan ? "" : " (none: its sub-runs fail unsolved)") << " plus white-noise inputs\n";
      }
      for (int i = 0; i < p.seeds; ++i) {
        specs.push_back({method, i, subRunSeed(ctx.seed(), method, i)});
        plans.push_back(plan);
      }
    }
    ProgressLine progress(ctx.name(), static_cast<int>(specs.size()));
    int failed = 0;
    progress.update(0, 0);
    const auto outcomes = ctx.subRuns(
        static_cast<int>(specs.size()), workers,
        [&](int i) {
          if (phase == 1 && !plans[i]) return toJson(unsolved(specs[i], "no plan to seed from")).dump();
          return toJson(solveSubRun(p, specs[i], plans[i])).dump();
        },
        [&](int, const TaskOutcome& o, int done) {
          failed += !(o.ok && nlohmann::json::parse(o.output).at("success").get<bool>());
          progress.update(done, failed);
        });
    progress.finish();
    for (tr::Method method : methods) {
      std::vector<SubRunResult> results;
      for (size_t i = 0; i < specs.size(); ++i) {
        if (specs[i].method != method) continue;
        results.push_back(outcomes[i].ok ? subRunFromJson(nlohmann::json::parse(outcomes[i].output))
                                         : unsolved(specs[i], "worker failed: " + outcomes[i].error));
      }
      if (auto plan = recordMethod(p, ctx, tables, prefix, method, results)) best_plans.emplace(method, std::move(*plan));
    }
  }
}

void run(const Config& cfg, RunContext& ctx) {
  const TrajectoryProblem p = parseTrajectoryProblem(cfg);  // every check, before any solve
  ctx.log() << p.robot << ": " << p.modes.size() << " modes, " << p.methods.size() * p.seeds << " sub-runs ("
            << p.methods.size() << " methods x " << p.seeds << " seeds)"
            << (p.speed_sweep.empty() ? "" : " per speed bound, " + std::to_string(p.speed_sweep.size()) + " speeds")
            << " on " << resolveWorkers(p.workers) << " worker process(es); sub-run seeds from run seed " << ctx.seed()
            << "\n";
  RunTables tables{ctx.table("subruns"), ctx.table("open_loop"), ctx.table("open_loop_segments"), ctx.table("audit"),
                   p.refinement ? &ctx.table("refinement") : nullptr};
  if (p.speed_sweep.empty()) return runMethods(p, ctx, tables, "");
  Table& sweep = ctx.table("speed_sweep");
  for (double v : p.speed_sweep) {
    TrajectoryProblem at = p;  // the config's problem with this speed bound in place of its own
    at.min_average_speed = v;
    ctx.log() << "speed sweep: min_average_speed " << v << " m/s (metrics " << speedPrefix(v) << "*)\n";
    runMethods(at, ctx, tables, speedPrefix(v));
    addSweepRows(sweep, ctx, p, v);
  }
}

/// Every tier of a config, before any runs (validateTiers): the run's own parse.
void check(const Config& cfg) { parseTrajectoryProblem(cfg); }

}  // namespace

DIRCON_REGISTER_EXPERIMENT(trajectory_optimization, trajectoryOptimizationSchema(), run, kTables, check);

// `dircon audit` (cli.h): registered here, in the executable, above the CLI library.
[[maybe_unused]] const bool kAuditRegistered = registerAuditHandler(&auditCommand);
// `dircon kinematics` (cli.h), likewise.
[[maybe_unused]] const bool kKinematicsRegistered = registerKinematicsHandler(&kinematicsCommand);

}  // namespace dircon::experiment
