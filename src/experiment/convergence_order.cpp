// The convergence-order experiment (paper §III-A, Theorem 1, eq. 10):
// forward prediction with each transcription on a fixed x₀ and input signal,
// compared with a SUNDIALS IDA reference over a fixed horizon T, for a sweep
// of N. Writes convergence.csv (one row per system, method, N) and metrics
// "<system>.<method>.order" etc.
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "common/error.h"
#include "common/random.h"
#include "transcription/forward_prediction.h"
#include "experiment/convergence_analysis.h"
#include "experiment/convergence_hybrid.h"
#include "experiment/memory_budget.h"
#include "experiment/registry.h"
#include "multibody/dynamics.h"
#include "reference/ida_reference.h"

#include <nlohmann/json.hpp>

namespace dircon::experiment {
namespace {

namespace mb = multibody;
namespace tr = transcription;

const Schema kSchema = {
    ParamSpec("methods", ParamType::kStrings, "transcriptions to compare")
        .oneOf({"dircon", "naive_hs", "backward_euler", "baumgarte_hs"})
        .nonEmpty()
        .distinct(),
    ParamSpec("N", ParamType::kInts, "numbers of segments of the sweep (multiples of input_segments)")
        .positive()
        .nonEmpty()
        .distinct(),
    ParamSpec("input_segments", ParamType::kInt, "segments of the first-order-hold input signal").positive(),
    ParamSpec("error_floor_factor", ParamType::kDouble,
              "errors below this x |x_ref(rtol) - x_ref(check_rtol)| (the tolerance-refinement bound of the "
              "reference's own error) are left out of the order fits")
        .positive(),
    ParamSpec("baumgarte_rate", ParamType::kDouble, "a in α + 2aψ + a²φ for baumgarte_hs").positive(),
    ParamSpec("reference", ParamType::kMap, "IDA reference")
        .withFields({ParamSpec("rtol", ParamType::kDouble).positive(),
                     ParamSpec("check_rtol", ParamType::kDouble,
                               "second run for tolerance refinement (rtol / 10: the difference bounds the "
                               "reference's error)")
                         .positive(),
                     ParamSpec("stop_at_outputs", ParamType::kBool,
                               "stop IDA at every output time (else interpolate; it always stops at input knots)")}),
    ParamSpec("solver", ParamType::kMap, "Ipopt options")
        .withFields({ParamSpec("tol", ParamType::kDouble).positive(),
                     ParamSpec("constr_viol_tol", ParamType::kDouble).positive(),
                     ParamSpec("max_iter", ParamType::kInt).positive(),
                     ParamSpec("max_cpu_time", ParamType::kDouble).positive(),
                     ParamSpec("hessian", ParamType::kString,
                               "Hessian of the Lagrangian: Ipopt's L-BFGS (default) or exact from the terms' "
                               "second derivatives (nlp/hessian.h)")
                         .oneOf({"limited_memory", "exact"})
                         .optional(),
                     ParamSpec("accept_acceptable", ParamType::kBool,
                               "also take Ipopt's Solved_To_Acceptable_Level (forward prediction is a "
                               "feasibility problem: constraints still hold to constr_viol_tol)")}),
    ParamSpec("systems", ParamType::kMapList, "systems to predict")
        .nonEmpty()
        .distinctBy({"name", "robot"})
        .withFields({ParamSpec("name", ParamType::kString, "label in metric names (default: the robot's name)")
                         .optional()
                         .metricName(),
                     ParamSpec("robot", ParamType::kRobot, "robot name or directory").metricName(),
                     ParamSpec("contacts", ParamType::kStrings, "contacts held during the horizon"),
                     ParamSpec("horizon", ParamType::kDouble, "T [s]").positive(),
                     ParamSpec("input_amplitude", ParamType::kDouble, "std. dev. of the random input").nonNegative(),
                     ParamSpec("velocity_scale", ParamType::kDouble, "scale of the random v0 in null(J)")
                         .nonNegative()}),
    hybridSystemsParam(),
};

// The table, declared once: CSV header, convergence.schema.json and the
// plotting script (paper_figures/plot_convergence.py) take the columns from here.
const std::string kStateUnit = "m|rad (q), m/s|rad/s (v)";
const std::vector<TableSpec> kTables = {
    {"convergence",
     {{"system", "", "system label (its name, else the robot's name)"},
      {"method", "", "transcription"},
      {"N", "1", "number of segments"},
      {"h", "s", "knot spacing T/N"},
      {"status", "", "ok, or why the sub-run failed (its numbers are then nan)"},
      {"final_state_error", kStateUnit, "max over the entries of |x_N - x_ref(T)|"},
      {"max_state_error", kStateUnit, "max over the knots and entries of |x_k - x_ref(t_k)|"},
      {"force_error", "N|N m", "max over the knots of |lambda_k - lambda_ref(t_k)| (least-norm forces)"},
      {"phi_knot", "m|rad", "max over the knots of |phi(q_k) - phi(q_0)|"},
      {"phi_colloc", "m|rad", "max over the collocation points of |phi(q_c) - phi(q_0)|"},
      {"psi_knot", "m/s|rad/s", "max over the knots of |J(q_k) v_k|"},
      {"psi_colloc", "m/s|rad/s", "max over the collocation points of |J(q_c) v_c|"},
      {"iterations", "1", "Ipopt iterations"},
      {"solve_seconds", "s", "wall time of the solve"},
      {"ipopt_status", "", "the solver's status, after the post-solve manifold check (transcription/manifold_check.h)"},
      {"check_knot_residual", "mixed", "manifold check: worst imposed row (phi, psi, alpha, all rows) at a knot"},
      {"check_colloc_residual", "m|rad", "manifold check: worst |phi| row at a collocation point (chord midpoint for backward Euler)"},
      {"check_colloc_bound", "m|rad", "manifold check: its bound, 1e-6 + 100 x the median eq.-(10) prediction"},
      {"check_gamma_velocity_ratio", "1", "manifold check: max |J(q_k)^T gamma_k| / max |v_k| (DIRCON)"}},
     "one forward prediction: one system, one method, one N"},
    hybridTable(),
};

struct System {
  std::string name;
  mb::Model model;
  std::vector<std::string> contacts;
  mb::ConstraintSet set;
  double T = 1.0;
  double input_amplitude = 0.0, velocity_scale = 0.0;
  Eigen::VectorXd x0;  ///< drawn by drawStart
  std::unique_ptr<reference::FirstOrderHold> input;  ///< drawn by drawStart
};

double maxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

/// Torques that best hold q0 still: min |u| over B u + Jᵀλ = C(q0, 0).
Eigen::VectorXd holdingTorques(const System& s) {
  const mb::Model& m = s.model;
  if (m.nu() == 0) return Eigen::VectorXd(0);
  mb::Data<double> d(m);
  const Eigen::VectorXd q0 = s.x0.head(m.nq()), zero = Eigen::VectorXd::Zero(m.nv());
  mb::forwardKinematics(m, d, q0, zero);
  const Eigen::VectorXd C = mb::biasForces(m, d, q0, zero);
  Eigen::MatrixXd J;
  mb::constraintKinematics<double>(m, d, s.set, nullptr, &J, nullptr);
  Eigen::MatrixXd A(m.nv(), m.nu() + J.rows());
  A << m.B, J.transpose();
  return mb::leastNormSolution(A, C).head(m.nu());
}

/// Reference outputs per finest segment: knots, midpoints, stencils.
constexpr int kOutputsPerSegment = 4;

/// The sizes of the sweep, checked by checkSweepSize before anything is allocated.
struct SweepSize {
  std::int64_t N_max = 0, input_segments = 0, out_per_seg = 0;
  std::int64_t outputs() const { return out_per_seg * N_max + 1; }  ///< reference output times
};

/// Refuses a sweep whose indices overflow an int (Eigen sizes and Ipopt's
/// indices here are int) or whose estimated memory exceeds kMaxRunBytes:
/// the input signal, the two IDA runs and the largest NLP (its Jacobian
/// estimated dense per segment block).
void checkSweepSize(const Config& cfg, const Config& sys, const mb::Model& m, int d, const SweepSize& z) {
  const double nx = m.nx(), nu = m.nu(), vars_per_seg = nx + nu + 3.0 * d;
  const auto refuse = [&](const std::string& key, const std::string& what) {
    cfg.invalid(key, "", what + "; lower it (sized with the robot of " + sys.keyPath("robot") + ")");
  };
  if (z.input_segments + 1 > INT_MAX) refuse("input_segments", "too large: input_segments + 1 must fit an int");
  if (z.outputs() > INT_MAX)
    refuse("N", "largest N = " + std::to_string(z.N_max) + " is too large: the reference needs " +
                    std::to_string(z.out_per_seg) + "·N + 1 outputs, more than an int can count");
  if (static_cast<double>(z.N_max + 1) * vars_per_seg > INT_MAX)
    refuse("N", "largest N = " + std::to_string(z.N_max) + " is too large: the NLP would have more variables than Ipopt's int index allows");
  MemoryEstimate mem;
  mem.add("input signal", static_cast<double>(z.input_segments + 1) * (nu + 1), sizeof(double));
  mem.add("IDA reference (2 runs)", 2.0 * static_cast<double>(z.outputs()) * (1 + nx + d), sizeof(double));
  mem.add("NLP at the largest N", static_cast<double>(z.N_max) * (vars_per_seg + (nx + 3.0 * d) * 2 * vars_per_seg),
          sizeof(double) + 2 * sizeof(int));
  const std::string excess = mem.excess();
  if (!excess.empty())
    refuse(z.input_segments + 1 > z.outputs() ? "input_segments" : "N",
           "largest N = " + std::to_string(z.N_max) + ", input_segments = " + std::to_string(z.input_segments) + ": the run " + excess);
}

/// One entry of `systems`, read and checked (robot, contacts, the sweep's
/// size with its model); its x0 and input are drawn by drawStart.
System readSystem(const Config& c, const Config& cfg, const SweepSize& sweep) {
  System s;
  const std::string robot = c.getRobot("robot");
  s.name = c.has("name") ? c.getString("name") : c.robotName(robot);
  s.model = mb::loadModel(c.robotModelFile(robot));
  s.contacts = c.getStrings("contacts");
  try {
    s.set = mb::makeConstraintSet(s.model, s.contacts);
  } catch (const ArgumentError& e) {
    c.invalid("contacts", "", e.what());
  }
  checkSweepSize(cfg, c, s.model, mb::constraintRows(s.model, s.set), sweep);
  s.T = c.getDouble("horizon", Sign::kPositive);
  s.input_amplitude = c.getDouble("input_amplitude", Sign::kNonNegative);
  s.velocity_scale = c.getDouble("velocity_scale", Sign::kNonNegative);
  return s;
}

/// x0 = (q_home, v0) with v0 a random vector projected onto null(J(q_home)),
/// and the input: holding torques plus a seeded random first-order hold.
void drawStart(System& s, int input_segments, std::mt19937_64& rng, std::ostream& log) {
  const mb::Model& m = s.model;
  auto normal = [](std::mt19937_64& g) { return standardNormal(g); };  // portable (common/random.h)
  s.x0 = Eigen::VectorXd::Zero(m.nx());
  s.x0.head(m.nq()) = m.q_home;
  Eigen::VectorXd v(m.nv());
  for (int i = 0; i < m.nv(); ++i) v(i) = s.velocity_scale * normal(rng);
  mb::Data<double> d(m);
  mb::forwardKinematics(m, d, m.q_home);
  Eigen::MatrixXd J;
  mb::constraintKinematics<double>(m, d, s.set, nullptr, &J, nullptr);
  if (J.rows() > 0) v -= mb::leastNormSolution(J, J * v);
  s.x0.tail(m.nv()) = v;
  const Eigen::VectorXd u_hold = holdingTorques(s);
  Eigen::VectorXd times = Eigen::VectorXd::LinSpaced(input_segments + 1, 0.0, s.T);
  Eigen::MatrixXd U(m.nu(), input_segments + 1);
  for (int k = 0; k <= input_segments; ++k)
    for (int i = 0; i < m.nu(); ++i) U(i, k) = u_hold(i) + s.input_amplitude * normal(rng);
  s.input = std::make_unique<reference::FirstOrderHold>(times, U);
  log << s.name << ": nq=" << m.nq() << " d=" << mb::constraintRows(m, s.set) << " T=" << s.T
      << " |v0|=" << v.norm() << "\n";
}

struct Row {
  double final_err = NAN, max_err = NAN, force_err = NAN, phi_k = NAN, phi_c = NAN, psi_k = NAN, psi_c = NAN;
  double phi_c_over_h4 = NAN;
};

/// Errors of one forward prediction against the reference sampled every
/// `stride` output columns.
Row measure(const System& s, const tr::ForwardPrediction& fp, const reference::IdaResult& ref, int stride,
            tr::Method method) {
  const mb::Model& m = s.model;
  const auto& T = fp.traj;
  const int N = static_cast<int>(T.x.cols()) - 1;
  mb::Data<double> d(m);
  Eigen::VectorXd phi0;
  mb::forwardKinematics(m, d, s.x0.head(m.nq()));
  mb::constraintKinematics<double>(m, d, s.set, &phi0, nullptr, nullptr);
  Row r;
  r.max_err = r.force_err = r.phi_k = r.phi_c = r.psi_k = r.psi_c = 0.0;
  auto drift = [&](const Eigen::VectorXd& x, double& phi_max, double& psi_max) {
    Eigen::VectorXd phi;
    Eigen::MatrixXd J;
    mb::forwardKinematics(m, d, x.head(m.nq()));
    mb::constraintKinematics<double>(m, d, s.set, &phi, &J, nullptr);
    if (phi.size() == 0) return J;
    phi_max = std::max(phi_max, maxAbs(phi - phi0));
    psi_max = std::max(psi_max, maxAbs(J * x.tail(m.nv())));
    return J;
  };
  for (int k = 0; k <= N; ++k) {
    const Eigen::VectorXd e = T.x.col(k) - ref.x.col(k * stride);
    r.max_err = std::max(r.max_err, maxAbs(e));
    if (k == N) r.final_err = maxAbs(e);
    const Eigen::MatrixXd J = drift(T.x.col(k), r.phi_k, r.psi_k);
    const bool force_defined = !(method == tr::Method::kBackwardEuler && k == 0);
    if (J.rows() > 0 && force_defined)
      r.force_err = std::max(r.force_err, maxAbs(leastNormForce(J, T.lambda.col(k)) - ref.lambda.col(k * stride)));
  }
  if (method != tr::Method::kBackwardEuler)
    for (int k = 0; k < N; ++k) drift(T.x_c.col(k), r.phi_c, r.psi_c);
  r.phi_c_over_h4 = r.phi_c / std::pow(T.h, 4);
  return r;
}

/// max over the segments of the finest grid of |J(q) q⁽⁴⁾|∞ at the
/// collocation points, from second differences of v̇ along the reference.
double maxJq4(const System& s, const reference::IdaResult& ref, int Nmax, int stride) {
  const mb::Model& m = s.model;
  mb::Data<double> d(m);
  const double dt = ref.t(1) - ref.t(0);
  auto vdot = [&](int col) {
    const Eigen::VectorXd x = ref.x.col(col);
    return mb::constrainedForwardDynamics(m, d, s.set, x.head(m.nq()), x.tail(m.nv()), s.input->value(ref.t(col)))
        .vdot;
  };
  double worst = 0.0;
  for (int k = 0; k < Nmax; ++k) {
    const int c = k * stride + stride / 2;
    const Eigen::VectorXd q4 = (vdot(c + 1) - 2.0 * vdot(c) + vdot(c - 1)) / (dt * dt);
    Eigen::MatrixXd J;
    mb::forwardKinematics(m, d, ref.x.col(c).head(m.nq()));
    mb::constraintKinematics<double>(m, d, s.set, nullptr, &J, nullptr);
    worst = std::max(worst, maxAbs(J * q4));
  }
  return worst;
}

/// One tier, read and checked before anything is computed: the sweep
/// (shared with the hybrid systems) and the systems of both kinds.
struct Setup {
  HybridSweep sweep;
  std::vector<System> systems;
  std::vector<HybridSystem> hybrid_systems;
};

Setup readSetup(const Config& cfg) {
  Setup setup;
  HybridSweep& sw = setup.sweep;
  for (const auto& name : cfg.getStrings("methods")) sw.methods.push_back(tr::parseMethod(name));
  sw.Ns = cfg.getInts("N", Sign::kPositive);
  sw.input_segments = cfg.getInt("input_segments", Sign::kPositive);
  int Nmax = 0;
  for (size_t i = 0; i < sw.Ns.size(); ++i) {
    if (sw.Ns[i] % sw.input_segments != 0)
      cfg.invalid("N", "[" + std::to_string(i) + "]",
                  std::to_string(sw.Ns[i]) + " is not a multiple of input_segments = " + std::to_string(sw.input_segments));
    Nmax = std::max(Nmax, sw.Ns[i]);
  }
  sw.floor_factor = cfg.getDouble("error_floor_factor", Sign::kPositive);
  const Config rc = cfg.child("reference");
  sw.ida.rtol = rc.getDouble("rtol", Sign::kPositive);
  sw.ida.stop_at_outputs = rc.getBool("stop_at_outputs");
  sw.ida_check = sw.ida;
  sw.ida_check.rtol = rc.getDouble("check_rtol", Sign::kPositive);
  const Config sc = cfg.child("solver");
  sw.fpo.baumgarte_rate = cfg.getDouble("baumgarte_rate", Sign::kPositive);
  sw.fpo.ipopt.tol = sc.getDouble("tol", Sign::kPositive);
  sw.fpo.ipopt.constr_viol_tol = sc.getDouble("constr_viol_tol", Sign::kPositive);
  sw.fpo.ipopt.max_iter = sc.getInt("max_iter", Sign::kPositive);
  sw.fpo.ipopt.max_cpu_time = sc.getDouble("max_cpu_time", Sign::kPositive);
  if (sc.has("hessian"))
    sw.fpo.ipopt.hessian_approximation = sc.getString("hessian") == "exact" ? "exact" : "limited-memory";
  sw.accept_acceptable = sc.getBool("accept_acceptable");
  const SweepSize size{Nmax, sw.input_segments, kOutputsPerSegment};
  for (const Config& sys_cfg : cfg.children("systems")) setup.systems.push_back(readSystem(sys_cfg, cfg, size));
  setup.hybrid_systems = readHybridSystems(cfg, sw);
  return setup;
}

/// Every tier of a config, before any runs (validateTiers): the run's own reading.
void check(const Config& cfg) { readSetup(cfg); }

/// One sub-run: a forward prediction of one system by one method at one N,
/// solved in a worker (RunContext::subRuns) and sent back as JSON.
struct Prediction {
  bool accepted = false;
  std::string status, message;
  int iterations = 0;
  double seconds = NAN;
  tr::ManifoldCheck check;
  Row row;
};

/// A double through JSON (which has no NaN: null).
double number(const nlohmann::json& j, const char* key) {
  return j.at(key).is_null() ? NAN : j.at(key).get<double>();
}

std::string toJson(const Prediction& p) {
  const Row& r = p.row;
  return nlohmann::json{{"accepted", p.accepted}, {"status", p.status}, {"message", p.message},
                        {"iterations", p.iterations}, {"seconds", p.seconds},
                        {"knot_residual", p.check.knot_residual}, {"colloc_residual", p.check.colloc_residual},
                        {"colloc_bound", p.check.colloc_bound}, {"gamma_velocity_ratio", p.check.gamma_velocity_ratio},
                        {"checked_between", p.check.checked_between}, {"final_err", r.final_err},
                        {"max_err", r.max_err}, {"force_err", r.force_err}, {"phi_k", r.phi_k}, {"phi_c", r.phi_c},
                        {"psi_k", r.psi_k}, {"psi_c", r.psi_c}, {"phi_c_over_h4", r.phi_c_over_h4}}
      .dump();
}

Prediction predictionFromJson(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  Prediction p;
  p.accepted = j.at("accepted").get<bool>();
  p.status = j.at("status").get<std::string>();
  p.message = j.at("message").get<std::string>();
  p.iterations = j.at("iterations").get<int>();
  p.seconds = number(j, "seconds");
  p.check.knot_residual = number(j, "knot_residual");
  p.check.colloc_residual = number(j, "colloc_residual");
  p.check.colloc_bound = number(j, "colloc_bound");
  p.check.gamma_velocity_ratio = number(j, "gamma_velocity_ratio");
  p.check.checked_between = j.at("checked_between").get<bool>();
  Row& r = p.row;
  r.final_err = number(j, "final_err");
  r.max_err = number(j, "max_err");
  r.force_err = number(j, "force_err");
  r.phi_k = number(j, "phi_k");
  r.phi_c = number(j, "phi_c");
  r.psi_k = number(j, "psi_k");
  r.psi_c = number(j, "psi_c");
  r.phi_c_over_h4 = number(j, "phi_c_over_h4");
  return p;
}

/// A system with its IDA reference (tolerance-refined), the sub-runs' input.
struct Referenced {
  const System* system;
  reference::IdaResult ref;
  double floor = 0.0;  ///< errors below it are not fitted
};

/// The IDA reference of every system (a failed one is recorded and skipped).
std::vector<Referenced> computeReferences(const std::vector<System>& systems, const HybridSweep& sweep, int Nmax,
                                          RunContext& ctx) {
  std::vector<Referenced> out;
  for (const System& s : systems) {
    const Eigen::VectorXd t_out = Eigen::VectorXd::LinSpaced(kOutputsPerSegment * Nmax + 1, 0.0, s.T);
    reference::IdaResult ref = reference::integrateIda(s.model, s.set, *s.input, s.x0, t_out, sweep.ida);
    if (!ref.ok()) {
      ctx.fail(s.name + ".reference", std::string(integration::toString(ref.status)) + ": " + ref.message);
      continue;
    }
    const reference::IdaResult chk = reference::integrateIda(s.model, s.set, *s.input, s.x0, t_out, sweep.ida_check);
    if (!chk.ok()) {
      ctx.fail(s.name + ".reference_check", std::string(integration::toString(chk.status)) + ": " + chk.message);
      continue;
    }
    const double ref_acc = (ref.x - chk.x).cwiseAbs().maxCoeff();
    ctx.metric(s.name + ".reference.tolerance_refinement", ref_acc);
    // Tolerance refinement: with check_rtol = rtol / 10 the difference of
    // the two runs bounds the error of the rtol run (its error is about
    // 10/9 of the difference if the error scales with rtol). Errors within
    // error_floor_factor of that bound measure the reference, not the
    // method, and are not fitted.
    const double sys_floor = sweep.floor_factor * ref_acc;
    ctx.metric(s.name + ".reference.error_floor", sys_floor);
    ctx.log() << s.name << ": IDA " << ref.steps << " steps, |x(rtol " << sweep.ida_check.rtol << ") - x(rtol "
              << sweep.ida.rtol << ")| = " << ref_acc << ", drift phi " << ref.max_phi_drift << " psi "
              << ref.max_Jv_drift << "\n";
    out.push_back({&s, std::move(ref), sys_floor});
  }
  return out;
}

/// One forward prediction (the sub-run's task, in a worker).
Prediction predict(const Referenced& r, tr::Method method, int N, int Nmax, const HybridSweep& sweep) {
  const System& s = *r.system;
  tr::ForwardPredictionOptions fpo = sweep.fpo;
  fpo.method = method;
  Eigen::MatrixXd U(s.model.nu(), N + 1);
  for (int k = 0; k <= N; ++k) U.col(k) = s.input->value(s.T * k / N);
  const tr::ForwardPrediction fp = tr::forwardPredict(s.model, s.contacts, s.x0, U, s.T, fpo);
  Prediction p;
  p.accepted = acceptedSolve(fp.solve, fpo, sweep.accept_acceptable);
  p.status = nlp::toString(fp.solve.status);
  p.message = fp.solve.message;
  p.iterations = fp.solve.iterations;
  p.seconds = fp.solve.seconds_total;
  p.check = fp.check;
  if (p.accepted) p.row = measure(s, fp, r.ref, kOutputsPerSegment * Nmax / N, method);
  return p;
}

/// The sub-runs of one system and method, in N order, reduced to the fits and metrics.
void recordMethod(const Referenced& r, tr::Method method, const std::vector<int>& Ns,
                  const std::vector<const TaskOutcome*>& outcomes, const HybridSweep& sweep, RunContext& ctx,
                  Table& table) {
  const System& s = *r.system;
  const int Nmax = *std::max_element(Ns.begin(), Ns.end());
  const std::string key = s.name + "." + tr::toString(method);
  const bool constrained = mb::constraintRows(s.model, s.set) > 0;
  std::vector<double> hs, errs, ferrs, phics;
  double check_knot = 0.0, check_colloc_ratio = 0.0, check_gamma = 0.0, last_phi_c_h4 = NAN;
  int solved = 0;
  for (size_t n = 0; n < Ns.size(); ++n) {
    const int N = Ns[n];
    const double h = s.T / N;
    const std::string name = key + ".N=" + std::to_string(N);
    if (!outcomes[n]->ok) {  // the worker died, or the sub-run is missing (campaign.h)
      ctx.fail(name, "sub-run: " + outcomes[n]->error);
      table.addRow({s.name, tr::toString(method), N, h, "worker_failed", NAN, NAN, NAN, NAN, NAN, NAN, NAN, 0, NAN,
                    "worker_failed", NAN, NAN, NAN, NAN});
      continue;
    }
    const Prediction p = predictionFromJson(outcomes[n]->output);
    const tr::ManifoldCheck& c = p.check;
    if (!p.accepted) {
      ctx.fail(name, p.status + ": " + p.message);
      table.addRow({s.name, tr::toString(method), N, h, p.status, NAN, NAN, NAN, NAN, NAN, NAN, NAN, p.iterations,
                    p.seconds, p.status, c.knot_residual, c.colloc_residual, c.colloc_bound, c.gamma_velocity_ratio});
      ctx.log() << key << " N=" << N << ": FAILED " << p.message << "\n";
      continue;
    }
    ++solved;
    const Row& row = p.row;
    table.addRow({s.name, tr::toString(method), N, h, "ok", row.final_err, row.max_err,
                  constrained ? row.force_err : 0.0, row.phi_k, row.phi_c, row.psi_k, row.psi_c, p.iterations,
                  p.seconds, p.status, c.knot_residual, c.colloc_residual, c.colloc_bound, c.gamma_velocity_ratio});
    check_knot = std::max(check_knot, c.knot_residual);
    if (c.checked_between) check_colloc_ratio = std::max(check_colloc_ratio, c.colloc_residual / c.colloc_bound);
    check_gamma = std::max(check_gamma, c.gamma_velocity_ratio);
    ctx.log() << key << " N=" << N << ": max state error " << row.max_err << ", phi_c " << row.phi_c << " ("
              << p.iterations << " it, " << p.seconds << " s)\n";
    hs.push_back(h);
    errs.push_back(row.max_err);
    ferrs.push_back(row.force_err);
    phics.push_back(row.phi_c);
    last_phi_c_h4 = row.phi_c_over_h4;
  }
  ctx.metric(key + ".solved_runs", solved);
  if (solved == 0) return;
  // The post-solve manifold check (transcription/manifold_check.h) over the solved runs.
  if (constrained) {
    ctx.metric(key + ".check.knot_residual_max", check_knot);
    if (method != tr::Method::kBaumgarteHermiteSimpson)
      ctx.metric(key + ".check.colloc_residual_over_bound_max", check_colloc_ratio);
    if (method == tr::Method::kDircon) ctx.metric(key + ".check.gamma_velocity_ratio_max", check_gamma);
  }
  const PowerFit f = fitPowerLaw(hs, errs, r.floor);
  if (f.points >= 2) {
    ctx.metric(key + ".order", f.order);
    if (std::isfinite(f.stderr_order)) ctx.metric(key + ".order_stderr", f.stderr_order);
    ctx.metric(key + ".fit_points", f.points);
  } else {
    ctx.fail(key + ".order", "fewer than two errors above the floor " + std::to_string(r.floor));
  }
  ctx.metric(key + ".max_state_error_finest", errs.back());
  if (!constrained) return;
  const PowerFit ff = fitPowerLaw(hs, ferrs, r.floor);
  if (ff.points >= 2) ctx.metric(key + ".force_order", ff.order);
  if (method != tr::Method::kBackwardEuler) {
    // From the plan alone, not the reference: φ holds at the knots to
    // constr_viol_tol, so smaller φ(q_c) are not resolved.
    const PowerFit pf = fitPowerLaw(hs, phics, sweep.fpo.ipopt.constr_viol_tol);
    if (pf.points >= 2) ctx.metric(key + ".phi_colloc_order", pf.order);
  }
  if (method == tr::Method::kDircon && std::isfinite(last_phi_c_h4)) {
    // Eq. (10): φ(q_c) = c h⁴ d⁴φ/dt⁴. Our derivation gives c = 1/384
    // (the cubic Hermite interpolation error at the midpoint, h⁴/384 ·
    // q⁽⁴⁾, seen through J); the paper prints c = 233/1142.
    const double jq4 = maxJq4(s, r.ref, Nmax, kOutputsPerSegment);
    ctx.metric(key + ".phi_colloc_over_h4", last_phi_c_h4);
    ctx.metric(key + ".phi_colloc_over_h4_predicted_1_384", jq4 / 384.0);
    ctx.metric(key + ".phi_colloc_over_h4_predicted_paper", jq4 * 233.0 / 1142.0);
  }
}

void run(const Config& cfg, RunContext& ctx) {
  // Every system is read first, so a bad robot or contact name stops the
  // run before anything is computed. Each system draws from its own
  // stream, seeded from the run's seed and its name, so adding or editing
  // one system does not change the others.
  Setup setup = readSetup(cfg);
  const HybridSweep& sweep = setup.sweep;
  const std::vector<int>& Ns = sweep.Ns;
  const int Nmax = *std::max_element(Ns.begin(), Ns.end());
  for (System& s : setup.systems) {
    const std::uint64_t sys_seed = systemSeed(ctx.seed(), s.name);
    std::mt19937_64 rng(sys_seed);
    ctx.log() << "system seed " << sys_seed << "\n";
    drawStart(s, sweep.input_segments, rng, ctx.log());
  }
  startHybridSystems(setup.hybrid_systems, ctx, sweep);
  const std::vector<Referenced> refs = computeReferences(setup.systems, sweep, Nmax, ctx);
  // The sub-runs, system x method x N in this order, on the worker pool.
  struct Spec {
    size_t system;
    tr::Method method;
    int N;
  };
  std::vector<Spec> specs;
  for (size_t i = 0; i < refs.size(); ++i)
    for (tr::Method method : sweep.methods)
      for (int N : Ns) specs.push_back({i, method, N});
  ProgressLine progress(ctx.name() + " forward predictions", static_cast<int>(specs.size()));
  int failed = 0;
  const std::vector<TaskOutcome> outcomes = ctx.subRuns(
      static_cast<int>(specs.size()), 0,
      [&](int i) { return toJson(predict(refs[specs[i].system], specs[i].method, specs[i].N, Nmax, sweep)); },
      [&](int, const TaskOutcome& o, int done) {
        failed += !(o.ok && predictionFromJson(o.output).accepted);
        progress.update(done, failed);
      });
  progress.finish();
  Table& table = ctx.table("convergence");
  for (size_t i = 0, next = 0; i < refs.size(); ++i)
    for (tr::Method method : sweep.methods) {
      std::vector<const TaskOutcome*> mine;
      for (size_t n = 0; n < Ns.size(); ++n) mine.push_back(&outcomes[next++]);
      recordMethod(refs[i], method, Ns, mine, sweep, ctx, table);
    }
  runHybridSystems(setup.hybrid_systems, ctx, sweep);  // across an impact (convergence_hybrid.h)
}

}  // namespace

DIRCON_REGISTER_EXPERIMENT(convergence_order, kSchema, run, kTables, check);

}  // namespace dircon::experiment
