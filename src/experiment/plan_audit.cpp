#include "experiment/plan_audit.h"

#include <filesystem>
#include <ostream>
#include <sstream>

#include "common/error.h"
#include "transcription/error_estimate.h"
#include "experiment/plan_accuracy.h"
#include "experiment/plan_source.h"
#include "experiment/plan_gait.h"
#include "trajectory/trajectory_file.h"

namespace dircon::experiment {
namespace tj = trajectory;
namespace fs = std::filesystem;

tj::AuditOptions auditOptions(const TrajectoryProblem& p) {
  tj::AuditOptions o;
  o.terrain = p.options.terrain;
  o.coordinate_bounds = p.coordinate_bounds;
  o.samples_per_segment = p.audit.samples_per_segment;
  o.tolerances = p.audit.tolerances;
  for (const auto& mode : p.modes)
    for (const auto& [contact, f] : mode.friction) o.mu[mode.name][contact] = f.mu;
  return o;
}

std::string auditStatus(const tj::PlanAudit& audit) {
  const int c = audit.firstFailure();
  return c < 0 ? "" : "audit_failed:" + tj::toString(static_cast<tj::AuditCheck>(c));
}

nlohmann::json toJson(const tj::PlanAudit& audit) {
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& w : audit.checks)
    checks.push_back({{"check", tj::toString(w.check)}, {"value", w.value}, {"tolerance", w.tolerance},
                      {"mode", w.mode}, {"segment", w.segment}, {"t", w.t}, {"what", w.what}});
  return {{"samples", audit.samples}, {"checks", checks}};
}

tj::PlanAudit planAuditFromJson(const nlohmann::json& j) {
  tj::PlanAudit a;
  a.samples = j.at("samples").get<int>();
  const auto& checks = j.at("checks");
  if (checks.size() != static_cast<size_t>(tj::kNumAuditChecks))
    throw ArgumentError("planAuditFromJson: expected " + std::to_string(tj::kNumAuditChecks) + " checks");
  for (int c = 0; c < tj::kNumAuditChecks; ++c) {
    tj::AuditWorst w;
    w.check = tj::kAuditChecks[c];
    w.value = checks[c].at("value").get<double>();
    w.tolerance = checks[c].at("tolerance").get<double>();
    w.mode = checks[c].at("mode").get<std::string>();
    w.segment = checks[c].at("segment").get<int>();
    w.t = checks[c].at("t").get<double>();
    w.what = checks[c].at("what").get<std::string>();
    a.checks.push_back(w);
  }
  return a;
}

TableSpec auditTableSpec() {
  return {"audit",
          {{"method", "", "transcription"},
           {"seed_index", "1", "i = 0 .. K-1"},
           {"check", "", "penetration, joint_limits, coordinate_bounds, velocity_limits, friction, stance_drift"},
           {"status", "", "ok, or audit_failed if the value exceeds the tolerance"},
           {"value", "per check", "worst violation over the samples (m; m|rad; relative excess of |v|; N; m/s)"},
           {"tolerance", "per check", "the config's audit tolerance"},
           {"mode", "", "mode of the worst sample (empty if no violation)"},
           {"segment", "1", "knot segment k of the mode (-1 if no violation)"},
           {"t", "s", "time of the worst sample in the plan"},
           {"what", "", "the probe, coordinate or body at the worst sample"}},
          "one check of the between-knot audit of one solved plan (trajectory/audit.h)"};
}

void addAuditRows(Table& table, const std::string& method, int seed_index, const tj::PlanAudit& audit) {
  for (const auto& w : audit.checks)
    table.addRow({method, seed_index, tj::toString(w.check), w.ok() ? "ok" : "audit_failed", w.value, w.tolerance,
                  w.mode, w.segment, w.t, w.what});
}

std::string auditText(const tj::PlanAudit& audit) {
  std::ostringstream os;
  for (const auto& w : audit.checks) {
    os << "  " << tj::toString(w.check) << ": " << w.value << " " << tj::auditUnit(w.check) << " (tolerance "
       << w.tolerance << ") " << (w.ok() ? "ok" : "FAILED");
    if (!w.mode.empty()) os << ", worst at " << w.where();
    os << "\n";
  }
  return os.str();
}

namespace {

/// The plan's per-segment accuracy (information, not a verdict): the
/// a-posteriori estimate and, with a config that has open_loop:, the IDA
/// segment replay.
void printSegmentErrors(const multibody::Model& model, const tj::Trajectory& plan,
                        const std::optional<reference::IdaOptions>& ida, std::ostream& out) {
  out << "per-segment accuracy (one-step errors, m|rad and m/s|rad/s):\n"
      << segmentErrorText("  estimate", plan, transcription::estimateSegmentErrors(model, plan));
  if (!ida) return;
  const reference::OpenLoopCheck check = reference::checkOpenLoop(model, plan, *ida);
  out << segmentErrorText("  IDA replay", plan, check.segmentErrors());
  for (const auto& m : check.modes)
    if (!m.failure.empty()) out << "  IDA replay: mode " << m.mode << ": failed: " << m.failure << "\n";
}

int runAudit(const AuditRequest& r, std::ostream& out) {
  std::optional<TrajectoryProblem> problem;
  tj::AuditOptions options;
  std::string model_file;
  if (r.config) {
    problem = loadTrajectoryProblem(*r.config, r.tier, r.robots);
    options = auditOptions(*problem);
    model_file = problem->model_file;
  } else {
    model_file = modelFileOfTrajectory(r.trajectory, r.robots);
  }
  // Without --config the terrain is the plan's own (the file's, else the
  // config its provenance names, else flat ground): plan_source.h.
  std::string terrain_source = "the --config";
  if (!problem) {
    const PlanTerrain terrain = planTerrain(r.trajectory, nullptr, r.robots);
    options.terrain = terrain.terrain;
    terrain_source = terrain.source;
  }
  if (r.samples) options.samples_per_segment = *r.samples;
  const multibody::Model model = problem ? problem->model : multibody::loadModel(model_file);
  const tj::Trajectory plan = tj::loadTrajectory(r.trajectory, model_file);
  const tj::PlanAudit audit = tj::auditPlan(model, plan, options);
  out << "dircon audit " << r.trajectory << (r.config ? " with " + *r.config + " (tier " + r.tier + ")" : "")
      << ": " << audit.samples << " samples (" << options.samples_per_segment
      << " per knot segment plus the collocation points), terrain " << options.terrain.describe() << " (" << terrain_source << ")\n"
      << auditText(audit) << (audit.ok() ? "PASS" : "FAIL: " + auditStatus(audit)) << "\n";
  tj::GaitOptions gait = problem ? gaitOptions(*problem) : tj::GaitOptions{};
  gait.terrain = options.terrain;
  gait.samples_per_segment = options.samples_per_segment;
  out << "gait (trajectory/gait_metrics.h, not a check):\n" << gaitText(tj::gaitMetrics(model, plan, gait));
  printSegmentErrors(model, plan, problem ? openLoopOptions(*problem) : std::nullopt, out);
  return audit.ok() ? 0 : 1;
}

}  // namespace

int auditCommand(const AuditRequest& r, std::ostream& out) { return runAudit(r, out); }

}  // namespace dircon::experiment
