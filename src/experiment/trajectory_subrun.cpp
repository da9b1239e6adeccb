#include "experiment/trajectory_subrun.h"

#include <cmath>
#include <sstream>

#include "common/random.h"
#include "dircon/initial_guess.h"
#include "dircon/manifold_check.h"
#include "dircon/plan_trajectory.h"
#include "experiment/convergence_analysis.h"
#include "experiment/plan_audit.h"
#include "trajectory/cost_of_transport.h"

namespace dircon::experiment {

namespace tr = transcription;

std::string SubRunSpec::label() const { return tr::toString(method) + ".seed" + std::to_string(index); }

std::uint64_t subRunSeed(std::uint64_t run_seed, tr::Method method, int index) {
  return systemSeed(run_seed, tr::toString(method) + ".seed" + std::to_string(index));
}

nlohmann::json toJson(const SubRunResult& r) {
  nlohmann::json j = {{"method", tr::toString(r.spec.method)}, {"index", r.spec.index}, {"seed", r.spec.seed},
                      {"success", r.success}, {"status", r.status}, {"ipopt_status", r.ipopt_status},
                      {"message", r.message}, {"iterations", r.iterations}, {"cpu_seconds", r.cpu_seconds},
                      {"wall_seconds", r.wall_seconds}, {"max_violation", r.max_violation}, {"cost", r.cost},
                      {"duration", r.duration}, {"distance", r.distance}, {"average_speed", r.average_speed},
                      {"log", r.log}};
  j["cot"] = r.cot ? nlohmann::json(*r.cot) : nlohmann::json(nullptr);
  j["z"] = std::vector<double>(r.z.data(), r.z.data() + r.z.size());
  j["audit"] = r.audit ? toJson(*r.audit) : nlohmann::json(nullptr);
  return j;
}

SubRunResult subRunFromJson(const nlohmann::json& j) {
  SubRunResult r;
  r.spec.method = tr::parseMethod(j.at("method").get<std::string>());
  r.spec.index = j.at("index").get<int>();
  r.spec.seed = j.at("seed").get<std::uint64_t>();
  r.success = j.at("success").get<bool>();
  r.status = j.at("status").get<std::string>();
  r.ipopt_status = j.at("ipopt_status").get<std::string>();
  r.message = j.at("message").get<std::string>();
  r.iterations = j.at("iterations").get<int>();
  for (auto [key, field] : {std::pair{"cpu_seconds", &r.cpu_seconds}, {"wall_seconds", &r.wall_seconds},
                            {"max_violation", &r.max_violation}, {"cost", &r.cost}, {"duration", &r.duration},
                            {"distance", &r.distance}, {"average_speed", &r.average_speed}})
    *field = j.at(key).is_null() ? NAN : j.at(key).get<double>();  // nlohmann writes NaN as null
  if (!j.at("cot").is_null()) r.cot = j.at("cot").get<double>();
  const auto z = j.at("z").get<std::vector<double>>();
  r.z = Eigen::Map<const Eigen::VectorXd>(z.data(), static_cast<Eigen::Index>(z.size()));
  r.log = j.at("log").get<std::string>();
  if (!j.at("audit").is_null()) r.audit = planAuditFromJson(j.at("audit"));
  return r;
}

SubRunResult solveSubRun(const TrajectoryProblem& p, const SubRunSpec& spec, const trajectory::Trajectory* seed_plan) {
  SubRunResult r;
  r.spec = spec;
  std::ostringstream log;
  auto T = buildTranscription(p, spec.method);
  log << spec.label() << ": ";
  if (seed_plan) tr::seedFromPlan(*T, *seed_plan, spec.seed, p.input_amplitude, &log);
  else tr::seedNominalGuess(*T, spec.seed, p.input_amplitude, &log);
  tr::ManifoldCheck check;
  tr::IpoptOptions ipopt = p.ipopt;
  if (p.variable_scaling) ipopt.variable_scaling = T->variableScaling(p.variable_scaling->first, p.variable_scaling->second);
  const tr::SolveResult sol = tr::solveAndCheck(*T, ipopt, {}, &check);
  r.ipopt_status = tr::toString(sol.status);
  r.message = sol.message;
  r.iterations = sol.iterations;
  r.cpu_seconds = sol.cpu_total;
  r.wall_seconds = sol.seconds_total;
  r.max_violation = sol.max_violation;
  r.cost = sol.cost;
  const bool solved = tr::isSuccess(sol.status, p.accept_acceptable);
  r.success = solved && sol.max_violation <= p.success_violation;
  r.status = r.success ? "ok"
             : solved  ? "violation " + std::to_string(sol.max_violation) + " > " + std::to_string(p.success_violation) +
                            " (" + sol.worst_constraint + ")"
                       : r.ipopt_status;
  std::optional<trajectory::Trajectory> plan;
  if (r.success) {
    plan = tr::planTrajectory(*T, sol.z);
    r.audit = trajectory::auditPlan(p.model, *plan, auditOptions(p));
    if (p.audit.enforce && !r.audit->ok()) {
      r.success = false;
      r.status = auditStatus(*r.audit);
      r.message = r.audit->of(trajectory::kAuditChecks[r.audit->firstFailure()]).where();
    }
  }
  log << spec.label() << ": " << r.ipopt_status << ", " << r.iterations << " iterations, " << r.cpu_seconds
      << " s CPU, cost " << r.cost << ", max violation " << r.max_violation << (r.success ? "" : " FAILED: " + r.status)
      << "\n";
  if (r.audit) log << spec.label() << ": between-knot audit (" << r.audit->samples << " samples)\n" << auditText(*r.audit);
  if (r.success) {
    r.z = sol.z;
    r.duration = plan->endTime() - plan->startTime();
    if (p.forward_index >= 0) {
      r.distance = trajectory::distanceTravelled(*plan, p.forward_index);
      r.average_speed = r.distance / r.duration;
      if (std::abs(r.distance) >= 1e-3) r.cot = trajectory::costOfTransport(*plan, p.model, p.forward_index);
    }
  }
  r.log = log.str();
  return r;
}

trajectory::Trajectory subRunPlan(const TrajectoryProblem& p, const SubRunResult& r) {
  return tr::planTrajectory(*buildTranscription(p, r.spec.method), r.z);
}

}  // namespace dircon::experiment
