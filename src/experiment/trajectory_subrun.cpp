#include "experiment/trajectory_subrun.h"

#include <cmath>
#include <sstream>

#include "common/error.h"
#include "common/random.h"
#include "transcription/initial_guess.h"
#include "transcription/manifold_check.h"
#include "transcription/plan_trajectory.h"
#include "experiment/convergence_analysis.h"
#include "experiment/plan_audit.h"
#include "experiment/trajectory_refinement.h"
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
  j["knots"] = r.knots;
  j["refinement"] = r.refinement ? toJson(*r.refinement) : nlohmann::json(nullptr);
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
  r.knots = j.at("knots").get<std::vector<int>>();
  if (!j.at("refinement").is_null()) r.refinement = subRunRefinementFromJson(j.at("refinement"));
  return r;
}

namespace {

/// The sub-run's initial guess: seedNominalGuess, or seedFromPlan from `seed_plan`.
void seedSubRun(const TrajectoryProblem& p, const SubRunSpec& spec, const trajectory::Trajectory* seed_plan,
                tr::Transcription& T, std::ostream& log) {
  if (seed_plan) tr::seedFromPlan(T, *seed_plan, spec.seed, p.input_amplitude, &log);
  else if (p.keyframe_guess) tr::seedKeyframeGuess(T, spec.seed, p.input_amplitude, &log);
  else tr::seedNominalGuess(T, spec.seed, p.input_amplitude, &log);
}

/// One solve of T as a sub-run judges it: solveAndCheck, then the solver's
/// status and the violation bound (success_violation).
tr::RoundSolve solveOnce(const TrajectoryProblem& p, const tr::Transcription& T) {
  tr::ManifoldCheck check;
  nlp::IpoptOptions ipopt = p.ipopt;
  if (p.variable_scaling) ipopt.variable_scaling = T.variableScaling(p.variable_scaling->first, p.variable_scaling->second);
  tr::RoundSolve s;
  s.result = tr::solveAndCheck(T, ipopt, {}, &check);
  const bool solved = nlp::isSuccess(s.result.status, p.accept_acceptable);
  s.success = solved && s.result.max_violation <= p.success_violation;
  s.status = s.success ? "ok"
             : solved  ? "violation " + std::to_string(s.result.max_violation) + " > " +
                            std::to_string(p.success_violation) + " (" + s.result.worst_constraint + ")"
                       : nlp::toString(s.result.status);
  return s;
}

/// The final transcription and solve of a sub-run, with or without refinement.
struct SubRunSolve {
  std::unique_ptr<tr::Transcription> T;
  tr::RoundSolve solve;
};

SubRunSolve solveRefined(const TrajectoryProblem& p, const SubRunSpec& spec, const trajectory::Trajectory* seed_plan,
                         std::ostream& log, SubRunResult& r) {
  tr::RefinementProblem rp;
  for (const auto& mode : p.modes) rp.coarse_knots.push_back(mode.num_knots);
  rp.build = [&](const std::vector<int>& knots) { return buildTranscription(p, spec.method, tr::withKnots(p.modes, knots)); };
  rp.seed = [&](tr::Transcription& T) { seedSubRun(p, spec, seed_plan, T, log); };
  rp.solve = [&](const tr::Transcription& T) { return solveOnce(p, T); };
  rp.estimate = segmentEstimator(p);
  if (p.open_loop) rp.replay = [&](const trajectory::Trajectory& plan) { return maxSegmentReplayDeviation(p, plan); };
  tr::RefinementResult res = tr::refineMesh(rp, *p.refinement, &log);
  r.refinement = SubRunRefinement{tr::toString(res.status), res.rounds};
  r.knots = res.knots();
  for (const auto& round : res.rounds) {
    r.iterations += round.iterations;
    r.cpu_seconds += round.cpu_seconds;
    r.wall_seconds += round.wall_seconds;
  }
  SubRunSolve out{std::move(res.transcription), {std::move(res.solve), res.success(), "ok"}};
  const int last = static_cast<int>(res.rounds.size()) - 1;
  if (res.status == tr::RefinementStatus::kEstimateFailed) {
    out.solve.status = "refinement_estimate_failed";
    out.solve.result.message += " (" + res.message + ")";
  } else if (res.status == tr::RefinementStatus::kSolveFailed) {  // round 0 keeps the plain status
    out.solve.status = (last == 0 ? "" : "refinement round " + std::to_string(last) + ": ") + res.rounds[last].status;
  }
  return out;
}

SubRunSolve solvePlain(const TrajectoryProblem& p, const SubRunSpec& spec, const trajectory::Trajectory* seed_plan,
                       std::ostream& log, SubRunResult& r) {
  SubRunSolve out{buildTranscription(p, spec.method), {}};
  seedSubRun(p, spec, seed_plan, *out.T, log);
  out.solve = solveOnce(p, *out.T);
  r.iterations = out.solve.result.iterations;
  r.cpu_seconds = out.solve.result.cpu_total;
  r.wall_seconds = out.solve.result.seconds_total;
  return out;
}

}  // namespace

SubRunResult solveSubRun(const TrajectoryProblem& p, const SubRunSpec& spec, const trajectory::Trajectory* seed_plan) {
  SubRunResult r;
  r.spec = spec;
  std::ostringstream log;
  log << spec.label() << ": ";
  const SubRunSolve s = p.refinement ? solveRefined(p, spec, seed_plan, log, r) : solvePlain(p, spec, seed_plan, log, r);
  const nlp::SolveResult& sol = s.solve.result;
  r.ipopt_status = nlp::toString(sol.status);
  r.message = sol.message;
  r.max_violation = sol.max_violation;
  r.cost = sol.cost;
  r.success = s.solve.success;
  r.status = s.solve.status;
  std::optional<trajectory::Trajectory> plan;
  if (r.success) {
    plan = tr::planTrajectory(*s.T, sol.z);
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
  const auto T = r.knots.empty() ? buildTranscription(p, r.spec.method)
                                 : buildTranscription(p, r.spec.method, tr::withKnots(p.modes, r.knots));
  if (r.z.size() != T->problem().numVariables())
    throw ArgumentError("subRunPlan: " + r.spec.label() + " has " + std::to_string(r.z.size()) +
                        " values, its transcription " + std::to_string(T->problem().numVariables()) + " variables");
  return tr::planTrajectory(*T, r.z);
}

}  // namespace dircon::experiment
