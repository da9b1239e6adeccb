// The tracking experiment (issue 19; paper §III-C, §IV-A, Fig. 5): a stored
// one-step plan of a periodic gait run for several steps in closed loop in
// the simulator, the plan mirrored step to step, under the QP controller of
// eq. (24), the plain TVLQR law and open loop (the ablation), from the
// plan's start state. Metrics per controller: the end of the run (time
// reached, fell, failed), the tracking error per step and around every
// planned impact, the executed cost of transport beside the nominal one,
// the QP step counts and time. Tables: the executed trajectory beside the
// nominal (the figure's input, paper_figures/plot_tracking.py), per-step
// and per-impact errors. Config: tracking_config.h, experiments/README.md.
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/random.h"
#include "experiment/registry.h"
#include "experiment/tangent_perturbation.h"
#include "experiment/tracking_config.h"
#include "experiment/tracking_metrics.h"
#include "trajectory/cost_of_transport.h"

namespace dircon::experiment {
namespace {

const std::vector<TableSpec> kTables = {
    {"executed",
     {{"controller", "", "control law: qp, tvlqr or open_loop"},
      {"t", "s", "control sample time"},
      {"step", "1", "gait step k (the plan mirrored k times)"},
      {"status", "", "ok, or how the run ended if it failed (its rows are then the trace up to the failure)"},
      {"coordinate", "", "a tracked coordinate"},
      {"q", "m|rad", "executed position"},
      {"q_nominal", "m|rad", "nominal position (the mirrored plan)"},
      {"v", "m/s|rad/s", "executed velocity"},
      {"v_nominal", "m/s|rad/s", "nominal velocity"}},
     "one tracked coordinate at one control sample of one run"},
    {"steps",
     {{"controller", "", "control law"},
      {"step", "1", "gait step"},
      {"q_max", "m|rad", "max over samples of max over tracked coordinates |q - q_nominal|"},
      {"q_rms", "m|rad", "RMS over samples of that max"},
      {"v_max", "m/s|rad/s", "the same for the velocities"},
      {"v_rms", "m/s|rad/s", "RMS of the velocity max"}},
     "the tracking error of one step of one run"},
    {"impacts",
     {{"controller", "", "control law"},
      {"step", "1", "gait step of the planned impact"},
      {"t_planned", "s", "planned impact time"},
      {"touchdown", "s", "the simulator's touchdown within the window (-1: none)"},
      {"q_before", "m|rad", "max |q - q_nominal| over the window before the planned impact"},
      {"q_after", "m|rad", "max over the window after it"},
      {"q_step_end", "m|rad", "max over the window that ends one step later (0 if the run ends before)"},
      {"recovered", "1", "1 if q_step_end <= max(q_before, 1e-3)"}},
     "the error around one planned impact of one run"},
    {"basin",
     {{"size", "mixed", "norm of the start perturbation in the tangent plane of the first mode (m|rad, m/s|rad/s)"},
      {"trials", "1", "seeded random directions"},
      {"tracked", "1", "runs that reached the end without a fall or a failure"},
      {"fell", "1", "runs the fall detector ended"},
      {"failed", "1", "runs that failed (QP not solved, integrator, impact)"},
      {"fraction", "1", "tracked / trials"}},
     "one perturbation size of the basin sweep"},
};

/// The run's tables, each started once (RunContext::table).
struct Tables {
  Table &executed, &steps, &impacts;
};

void writeExecuted(Table& table, const TrackingProblem& p, const MirroredGait& gait, ControllerKind kind,
                   const sim::SimResult& r) {
  const std::string status = r.ok() ? "ok" : "failed: " + std::string(sim::toString(r.status));
  const int n = p.model->nv();
  for (Eigen::Index k = 0; k < r.t.size(); ++k) {
    const Eigen::VectorXd x0 = gait.nominalState(r.t(k));
    for (size_t i = 0; i < p.tracked.size(); ++i) {
      const int c = p.tracked[i];
      table.addRow({toString(kind), r.t(k), gait.stepAt(r.t(k)), status, p.tracked_names[i], r.x(c, k), x0(c), r.x(n + c, k),
                    x0(n + c)});
    }
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void recordSummary(RunContext& ctx, const std::string& c, const ClosedLoopRun& run) {
  const control::TrackingSummary s = run.summary();
  ctx.metric(c + ".control.steps", s.steps);
  ctx.metric(c + ".control.qp_failed", s.failed);
  ctx.metric(c + ".control.early", s.early);
  ctx.metric(c + ".control.late", s.late);
  ctx.metric(c + ".control.unplanned_contact", s.unplanned_contact);
  ctx.metric(c + ".control.saturated", run.saturated_steps);
  if (!run.control_seconds.empty()) {
    // Wall time: for the log and the README, not for baselines (machine load).
    const double med = 1e6 * median(run.control_seconds);
    ctx.metric(c + ".timing.control_step_us_median", med);
    ctx.log() << "  control step (QP build + solve) median " << med << " us over " << run.control_seconds.size()
              << " steps\n";
  }
}

void recordErrors(RunContext& ctx, Tables& tables, const std::string& c, const TrackingMetrics& m, bool completed) {
  for (size_t k = 0; k < m.steps.size(); ++k) {
    const StepError& e = m.steps[k];
    const std::string s = c + ".step" + std::to_string(k);
    ctx.metric(s + ".q_max", e.q_max);
    ctx.metric(s + ".q_rms", e.q_rms);
    ctx.metric(s + ".v_max", e.v_max);
    ctx.metric(s + ".v_rms", e.v_rms);
    tables.steps.addRow({c, static_cast<int>(k), e.q_max, e.q_rms, e.v_max, e.v_rms});
  }
  for (size_t k = 0; k < m.impacts.size(); ++k) {
    const ImpactError& i = m.impacts[k];
    const std::string s = c + ".impact" + std::to_string(k);
    ctx.metric(s + ".q_before", i.q_before);
    ctx.metric(s + ".q_after", i.q_after);
    if (i.q_step_end > 0.0) ctx.metric(s + ".recovered", i.recovered ? 1.0 : 0.0);
    tables.impacts.addRow({c, i.step, i.t_planned, i.touchdown, i.q_before, i.q_after, i.q_step_end,
                                 i.recovered ? 1 : 0});
  }
  if (completed && m.executed_cot > 0.0) {
    ctx.metric(c + ".cot", m.executed_cot);
    ctx.metric(c + ".cot_ratio", m.executed_cot / m.nominal_cot);
  }
  ctx.metric(c + ".distance", m.executed_distance);
}

void runOne(RunContext& ctx, Tables& tables, const TrackingProblem& p, const MirroredGait& gait, const lqr::HybridTvlqrSolution& lqr,
            ControllerKind kind) {
  const std::string c = toString(kind);
  ClosedLoopSetup setup = p.setup;
  setup.controller = kind;
  const ClosedLoopRun run = runClosedLoop(*p.model, gait, lqr, p.weights, setup, p.plan->state(p.plan->startTime()));
  ctx.log() << c << ": " << run.sim.endDescription() << "\n";
  if (!run.sim.ok()) ctx.fail(c + ".run", run.sim.endDescription());
  const bool completed = run.sim.ok() && run.sim.end_reason == sim::EndReason::kTimeReached;
  ctx.metric(c + ".completed", completed ? 1.0 : 0.0);
  ctx.metric(c + ".fell", run.sim.end_reason == sim::EndReason::kFell ? 1.0 : 0.0);
  const TrackingMetrics m = trackingMetrics(*p.model, gait, run.sim, p.tracked, p.impact_window);
  ctx.metric(c + ".simulated_time", m.simulated_time);
  ctx.log() << "  simulated " << m.simulated_time << " s of " << gait.endTime() - gait.startTime() << ", COT "
            << m.executed_cot << " (nominal " << m.nominal_cot << "), distance " << m.executed_distance << " m\n";
  if (kind != ControllerKind::kOpenLoop) recordSummary(ctx, c, run);
  // A failed run has no errors or COT to report (its trace is in executed.csv, marked).
  if (run.sim.ok()) recordErrors(ctx, tables, c, m, completed);
  writeExecuted(tables.executed, p, gait, kind, run.sim);
}

/// The basin sweep: per size, `trials` runs from seeded random starts on the
/// first mode's manifold; the largest size up to which every size is
/// tracked in at least success_fraction of its trials.
void runBasin(RunContext& ctx, const TrackingProblem& p, const MirroredGait& gait, const lqr::HybridTvlqrSolution& lqr) {
  const BasinSweep& b = *p.basin;
  ClosedLoopSetup setup = p.setup;
  setup.controller = b.controller;
  const Eigen::VectorXd x0 = p.plan->state(p.plan->startTime());
  Table& table = ctx.table("basin");
  double largest = 0.0;
  bool all_so_far = true;
  for (size_t i = 0; i < b.sizes.size(); ++i) {
    int tracked = 0, fell = 0, failed = 0;
    for (int j = 0; j < b.trials; ++j) {
      const std::uint64_t seed = fnv1a64("basin:" + std::to_string(i) + ":" + std::to_string(j)) ^ ctx.seed();
      std::mt19937_64 rng(seed);
      const Eigen::VectorXd x = perturbOnManifold(*p.model, p.plan->mode(0).contacts, x0, b.sizes[i], rng);
      const ClosedLoopRun run = runClosedLoop(*p.model, gait, lqr, p.weights, setup, x);
      const bool ok = run.sim.ok() && run.sim.end_reason == sim::EndReason::kTimeReached;
      tracked += ok;
      fell += run.sim.end_reason == sim::EndReason::kFell;
      failed += !run.sim.ok();
      if (!ok) ctx.log() << "  basin size " << b.sizes[i] << " trial " << j << " (seed " << seed << "): "
                         << run.sim.endDescription() << "\n";
    }
    const double fraction = static_cast<double>(tracked) / b.trials;
    table.addRow({b.sizes[i], b.trials, tracked, fell, failed, fraction});
    ctx.log() << "basin size " << b.sizes[i] << ": " << tracked << " / " << b.trials << " tracked\n";
    all_so_far = all_so_far && fraction >= b.success_fraction;
    if (all_so_far) largest = b.sizes[i];
  }
  ctx.metric("basin.largest_tracked_size", largest);
}

void run(const Config& cfg, RunContext& ctx) {
  const TrackingProblem p = parseTrackingProblem(cfg);
  const MirroredGait gait(*p.model, *p.plan, p.steps, p.forward_coordinate, p.periodicity_tolerance);
  ctx.log() << "plan " << p.plan_file.string() << ": step " << gait.stepDuration() << " s, " << gait.stepLength()
            << " m, periodicity error " << gait.periodicityError() << "; " << p.steps << " steps\n";
  lqr::HybridTvlqrOptions o;
  o.tvlqr.weights = p.weights;
  o.jump.terrain = p.terrain;
  const lqr::HybridTvlqrSolution lqr = lqr::solveHybridConstrainedTvlqr(*p.model, *p.plan, o);
  if (!lqr.ok()) {
    ctx.fail("lqr", lqr.message);
    return;
  }
  ctx.metric("nominal.cot", trajectory::costOfTransport(*p.plan, *p.model, gait.forwardIndex()));
  ctx.metric("nominal.step_duration", gait.stepDuration());
  ctx.metric("nominal.step_length", gait.stepLength());
  Tables tables{ctx.table("executed"), ctx.table("steps"), ctx.table("impacts")};
  for (ControllerKind kind : p.controllers) runOne(ctx, tables, p, gait, lqr, kind);
  if (p.basin) runBasin(ctx, p, gait, lqr);
}

void check(const Config& cfg) { parseTrackingProblem(cfg); }

}  // namespace

DIRCON_REGISTER_EXPERIMENT(tracking, trackingSchema(), run, kTables, check);

}  // namespace dircon::experiment
