// The hybrid systems of the convergence-order experiment (see
// convergence_hybrid.h): flight, impact at a known time, stance.
#include "experiment/convergence_hybrid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/random.h"
#include "transcription/manifold_check.h"
#include "transcription/plan_trajectory.h"
#include "experiment/convergence_analysis.h"
#include "multibody/dynamics.h"
#include "multibody/impact_map.h"

namespace dircon::experiment {
namespace {

namespace mb = multibody;
namespace tr = transcription;

const std::string kStateUnit = "m|rad (q), m/s|rad/s (v)";

/// The reference: IDA over each mode, the impact map between.
struct HybridReference {
  reference::IdaResult flight, stance;  ///< outputs at the Nmax + 1 knots of each mode
  Eigen::VectorXd impulse;              ///< Λ (d of the stance set)
  std::string failure;                  ///< empty on success
};

double maxAbs(const Eigen::VectorXd& v) { return v.size() ? v.cwiseAbs().maxCoeff() : 0.0; }

double contactHeight(const mb::Model& m, mb::Data<double>& d, const std::string& contact, const Eigen::VectorXd& q) {
  mb::forwardKinematics(m, d, q);
  return mb::pointPosition(d, m.contacts[m.contactIndex(contact)]).z();
}

HybridReference integrateHybrid(const HybridSystem& s, const reference::IdaOptions& ida, int Nmax) {
  HybridReference r;
  r.flight = reference::integrateIda(s.model, s.flight_set, *s.flight_input, s.x0,
                                     Eigen::VectorXd::LinSpaced(Nmax + 1, 0.0, s.T0), ida);
  if (!r.flight.ok()) {
    r.failure = std::string("flight: ") + reference::toString(r.flight.status) + ": " + r.flight.message;
    return r;
  }
  const Eigen::VectorXd x_minus = r.flight.x.col(Nmax);
  mb::Data<double> data(s.model);
  const mb::ImpactMapResult<double> impact =
      mb::impactMap(s.model, data, s.stance_set, x_minus.head(s.model.nq()), x_minus.tail(s.model.nv()));
  r.impulse = impact.impulse;
  Eigen::VectorXd x_plus = x_minus;
  x_plus.tail(s.model.nv()) = impact.v_plus;
  r.stance = reference::integrateIda(s.model, s.stance_set, *s.stance_input, x_plus,
                                     Eigen::VectorXd::LinSpaced(Nmax + 1, s.T0, s.T0 + s.T1), ida);
  if (!r.stance.ok())
    r.failure = std::string("stance: ") + reference::toString(r.stance.status) + ": " + r.stance.message;
  return r;
}

/// One entry of `hybrid_systems`, read and checked (robot, contact, the
/// height coordinate); x0 and the inputs are drawn by drawStart.
HybridSystem readSystem(const Config& c) {
  HybridSystem s;
  const std::string robot = c.getRobot("robot");
  s.name = c.has("name") ? c.getString("name") : c.robotName(robot);
  s.model_file = c.robotModelFile(robot);
  s.model = mb::loadModel(s.model_file);
  const mb::Model& m = s.model;
  s.landing = c.getString("landing_contact");
  try {
    s.flight_set = mb::makeConstraintSet(m, {});
    s.stance_set = mb::makeConstraintSet(m, {s.landing});
  } catch (const ArgumentError& e) {
    c.invalid("landing_contact", "", e.what());
  }
  if (mb::constraintRows(m, s.flight_set) != 0)
    c.invalid("robot", "", "the flight must be unconstrained, but robot '" + m.name + "' has loops");
  s.T0 = c.getDouble("flight_time", Sign::kPositive);
  s.T1 = c.getDouble("stance_time", Sign::kPositive);
  // The start-height coordinate must translate the whole robot vertically.
  const std::string height = c.getString("height_coordinate");
  const auto names = m.coordinateNames();
  for (int i = 0; i < m.nq(); ++i)
    if (names[i] == height) s.height_index = i;
  if (s.height_index < 0) c.invalid("height_coordinate", "", "robot '" + m.name + "' has no coordinate '" + height + "'");
  mb::Data<double> d(m);
  Eigen::VectorXd q_up = m.q_home;
  q_up(s.height_index) += 1.0;
  for (const auto& contact : m.contacts) {
    mb::forwardKinematics(m, d, m.q_home);
    const Eigen::Vector3d p0 = mb::pointPosition(d, contact);
    mb::forwardKinematics(m, d, q_up);
    if ((mb::pointPosition(d, contact) - p0 - Eigen::Vector3d::UnitZ()).norm() > 1e-12)
      c.invalid("height_coordinate", "", "'" + height + "' does not translate contact '" + contact.name +
                                             "' vertically: it must be a vertical base coordinate (e.g. base_z)");
  }
  s.input_amplitude = c.getDouble("input_amplitude", Sign::kNonNegative);
  s.velocity_scale = c.getDouble("velocity_scale", Sign::kNonNegative);
  return s;
}

/// x0 = (q_home, v0), v0 random; input random, input_segments per mode;
/// the start height from one IDA run of the flight.
void drawStart(HybridSystem& s, int input_segments, const reference::IdaOptions& ida, std::mt19937_64& rng,
               std::ostream& log) {
  const mb::Model& m = s.model;
  s.x0 = Eigen::VectorXd::Zero(m.nx());
  s.x0.head(m.nq()) = m.q_home;
  for (int i = 0; i < m.nv(); ++i) s.x0(m.nq() + i) = s.velocity_scale * standardNormal(rng);
  Eigen::MatrixXd U(m.nu(), 2 * input_segments + 1);
  for (int k = 0; k < U.cols(); ++k)
    for (int i = 0; i < m.nu(); ++i) U(i, k) = s.input_amplitude * standardNormal(rng);
  s.flight_input = std::make_unique<reference::FirstOrderHold>(
      Eigen::VectorXd::LinSpaced(input_segments + 1, 0.0, s.T0), U.leftCols(input_segments + 1));
  s.stance_input = std::make_unique<reference::FirstOrderHold>(
      Eigen::VectorXd::LinSpaced(input_segments + 1, s.T0, s.T0 + s.T1), U.rightCols(input_segments + 1));
  // Start height: the flight is translation invariant, so one run from
  // q_home gives the shift that puts the contact on z = 0 at T0.
  const reference::IdaResult probe = reference::integrateIda(m, s.flight_set, *s.flight_input, s.x0,
                                                             Eigen::VectorXd::LinSpaced(2, 0.0, s.T0), ida);
  probe.orThrow();
  mb::Data<double> d(m);
  const double z_touch = contactHeight(m, d, s.landing, probe.x.col(1).head(m.nq()));
  s.x0(s.height_index) -= z_touch;
  log << s.name << ": hybrid, nq=" << m.nq() << ", flight " << s.T0 << " s, impact on '" << s.landing << "', stance "
      << s.T1 << " s, start height " << s.x0(s.height_index) << " (|v0| = " << s.x0.tail(m.nv()).norm() << ")\n";
}

/// Per-method accumulators of the sweep.
struct Series {
  std::vector<double> h0, h1, before, after, impulse;
  double check_knot = 0.0;
  int solved = 0;
};

void fitAndRecord(RunContext& ctx, const std::string& key, const std::vector<double>& h, const std::vector<double>& e,
                  double floor) {
  const PowerFit f = fitPowerLaw(h, e, floor);
  if (f.points < 2) {
    ctx.fail(key, "fewer than two errors above the floor " + std::to_string(floor));
    return;
  }
  ctx.metric(key, f.order);
  if (std::isfinite(f.stderr_order)) ctx.metric(key + "_stderr", f.stderr_order);
  ctx.metric(key + "_fit_points", f.points);
}

void runSystem(const HybridSystem& s, RunContext& ctx, Table& table, const HybridSweep& sw, int Nmax) {
  const mb::Model& m = s.model;
  const HybridReference ref = integrateHybrid(s, sw.ida, Nmax);
  if (!ref.failure.empty()) return ctx.fail(s.name + ".reference", ref.failure);
  const HybridReference chk = integrateHybrid(s, sw.ida_check, Nmax);
  if (!chk.failure.empty()) return ctx.fail(s.name + ".reference_check", chk.failure);
  // Tolerance refinement per phase (check_rtol = rtol / 10 bounds the rtol run's error).
  const double acc_before = (ref.flight.x - chk.flight.x).cwiseAbs().maxCoeff();
  const double acc_after = (ref.stance.x - chk.stance.x).cwiseAbs().maxCoeff();
  const double acc_impulse = maxAbs(ref.impulse - chk.impulse);
  ctx.metric(s.name + ".reference.tolerance_refinement_before", acc_before);
  ctx.metric(s.name + ".reference.tolerance_refinement_after", acc_after);
  ctx.metric(s.name + ".reference.impulse_refinement", acc_impulse);
  const double floor_before = sw.floor_factor * acc_before, floor_after = sw.floor_factor * acc_after,
               floor_impulse = sw.floor_factor * acc_impulse;
  ctx.metric(s.name + ".reference.error_floor_before", floor_before);
  ctx.metric(s.name + ".reference.error_floor_after", floor_after);
  ctx.metric(s.name + ".reference.start_height", s.x0(s.height_index));
  ctx.metric(s.name + ".reference.impulse_norm", maxAbs(ref.impulse));
  ctx.log() << s.name << ": impulse " << ref.impulse.transpose() << ", refinement before " << acc_before << " after "
            << acc_after << " impulse " << acc_impulse << "\n";

  const Eigen::VectorXd q_impact = ref.flight.x.col(Nmax).head(m.nq());
  for (tr::Method method : sw.methods) {
    const std::string key = s.name + "." + tr::toString(method);
    Series se;
    for (int N : sw.Ns) {
      const int stride = Nmax / N;
      tr::ModeSpec flight;
      flight.name = "flight";
      flight.num_knots = N + 1;
      flight.h = s.T0 / N;
      flight.unilateral = false;
      flight.q_nominal = s.x0.head(m.nq());
      tr::ModeSpec stance = flight;
      stance.name = "stance";
      stance.contacts = {s.landing};
      stance.h = s.T1 / N;
      stance.q_nominal = q_impact;
      stance.surface_height[s.landing] = 0.0;
      tr::TranscriptionOptions topt;
      topt.method = method;
      topt.baumgarte_rate = sw.fpo.baumgarte_rate;
      topt.joint_limits = topt.torque_limits = topt.velocity_limits = false;
      topt.inactive_contacts_above_terrain = false;  // an integrator: the given contacts only
      tr::Transcription T(m, {flight, stance}, topt);
      if (sw.fpo.force_regularization > 0) T.addForceRegularization(sw.fpo.force_regularization);
      // Inputs fixed at every knot; the reference's states as the initial
      // guess (the NLP's solution does not depend on it); x0 fixed except its
      // start height, which the touchdown guard at T0 determines.
      for (int k = 0; k <= N; ++k) {
        T.fixInput(0, k, s.flight_input->value(s.T0 * k / N));
        T.fixInput(1, k, s.stance_input->value(s.T0 + s.T1 * k / N));
        T.setStateGuess(0, k, ref.flight.x.col(k * stride));
        T.setStateGuess(1, k, ref.stance.x.col(k * stride));
        T.setForceGuess(1, k, ref.stance.lambda.col(k * stride));
      }
      T.fixState(0, 0, s.x0);
      const double inf = std::numeric_limits<double>::infinity();
      T.problem().setBounds(T.layout(0).x[0] + s.height_index, -inf, inf);
      tr::IpoptOptions io = sw.fpo.ipopt;
      io.bound_relax_factor = 0.0;  // x0 and u are fixed exactly: keep them so
      tr::ManifoldCheck check;
      const tr::SolveResult sol = tr::solveAndCheck(T, io, sw.fpo.check, &check);
      const double h0 = s.T0 / N, h1 = s.T1 / N;
      if (!acceptedSolve(sol, sw.fpo, sw.accept_acceptable)) {
        ctx.fail(key + ".N=" + std::to_string(N), tr::toString(sol.status) + ": " + sol.message);
        table.addRow({s.name, tr::toString(method), N, h0, h1, tr::toString(sol.status), NAN, NAN, NAN, NAN, NAN,
                      sol.iterations, sol.seconds_total, tr::toString(sol.status), check.knot_residual});
        ctx.log() << key << " N=" << N << ": FAILED " << sol.message << "\n";
        continue;
      }
      const tr::ModeTrajectory A = T.extract(0, sol.z), B = T.extract(1, sol.z);
      double before = 0.0, after = 0.0;
      for (int k = 0; k <= N; ++k) {
        before = std::max(before, maxAbs(A.x.col(k) - ref.flight.x.col(k * stride)));
        after = std::max(after, maxAbs(B.x.col(k) - ref.stance.x.col(k * stride)));
      }
      const double final_err = maxAbs(B.x.col(N) - ref.stance.x.col(Nmax));
      const double impulse_err = maxAbs(T.impulse(0, sol.z) - ref.impulse);
      const double height_err = std::abs(A.x(s.height_index, 0) - s.x0(s.height_index));
      table.addRow({s.name, tr::toString(method), N, h0, h1, "ok", before, after, final_err, impulse_err, height_err,
                    sol.iterations, sol.seconds_total, tr::toString(sol.status), check.knot_residual});
      ctx.log() << key << " N=" << N << ": state error before " << before << ", after " << after << ", impulse "
                << impulse_err << " (" << sol.iterations << " it)\n";
      ++se.solved;
      se.h0.push_back(h0);
      se.h1.push_back(h1);
      se.before.push_back(before);
      se.after.push_back(after);
      se.impulse.push_back(impulse_err);
      se.check_knot = std::max(se.check_knot, check.knot_residual);
      if (method == tr::Method::kDircon && N == sw.Ns.front()) {  // the first (coarsest) N: a small file
        // The landing contact's surface is z = 0 (stance.surface_height above).
        const auto path = ctx.saveTrajectory(key + ".N" + std::to_string(N), tr::planTrajectory(T, sol.z), s.model_file,
                                             multibody::Terrain::flat(0.0));
        ctx.log() << key << " N=" << N << ": plan written to " << path.filename().string() << "\n";
      }
    }
    ctx.metric(key + ".solved_runs", se.solved);
    if (se.solved == 0) continue;
    ctx.metric(key + ".check.knot_residual_max", se.check_knot);
    fitAndRecord(ctx, key + ".order_before_impact", se.h0, se.before, floor_before);
    fitAndRecord(ctx, key + ".order_after_impact", se.h1, se.after, floor_after);
    fitAndRecord(ctx, key + ".impulse_order", se.h0, se.impulse, floor_impulse);
    ctx.metric(key + ".max_state_error_before_finest", se.before.back());
    ctx.metric(key + ".max_state_error_after_finest", se.after.back());
    ctx.metric(key + ".impulse_error_finest", se.impulse.back());
  }
}

}  // namespace

bool acceptedSolve(const tr::SolveResult& solve, const tr::ForwardPredictionOptions& fpo, bool accept_acceptable) {
  return tr::isSuccess(solve.status) ||
         (accept_acceptable && solve.status == tr::SolverStatus::kSolvedToAcceptableLevel &&
          solve.max_violation <= 10.0 * fpo.ipopt.constr_viol_tol);
}

ParamSpec hybridSystemsParam() {
  return ParamSpec("hybrid_systems", ParamType::kMapList,
                   "flight, an impact at a known time, stance (convergence_hybrid.h); optional")
      .optional()
      .distinctBy({"name", "robot"})
      .withFields({ParamSpec("name", ParamType::kString, "label in metric names (default: the robot's name)")
                       .optional()
                       .metricName(),
                   ParamSpec("robot", ParamType::kRobot, "robot name or directory (no loops)").metricName(),
                   ParamSpec("landing_contact", ParamType::kString,
                             "the contact that touches z = 0 at flight_time and is held after it"),
                   ParamSpec("flight_time", ParamType::kDouble, "T0 [s], the impact time").positive(),
                   ParamSpec("stance_time", ParamType::kDouble, "T1 [s] after the impact").positive(),
                   ParamSpec("height_coordinate", ParamType::kString,
                             "vertical base coordinate of x0 left free so that the contact lands at T0"),
                   ParamSpec("input_amplitude", ParamType::kDouble, "std. dev. of the random input").nonNegative(),
                   ParamSpec("velocity_scale", ParamType::kDouble, "std. dev. of the random v0").nonNegative()});
}

TableSpec hybridTable() {
  return {"convergence_hybrid",
          {{"system", "", "hybrid system label (its name, else the robot's name)"},
           {"method", "", "transcription"},
           {"N", "1", "segments per mode"},
           {"h_flight", "s", "flight knot spacing T0/N"},
           {"h_stance", "s", "stance knot spacing T1/N"},
           {"status", "", "ok, or why the sub-run failed (its numbers are then nan)"},
           {"state_error_before", kStateUnit, "max over the flight knots (x- at T0 included) of |x_k - x_ref(t_k)|"},
           {"state_error_after", kStateUnit, "max over the stance knots (x+ at T0 included) of |x_k - x_ref(t_k)|"},
           {"final_state_error", kStateUnit, "max over the entries of |x_N - x_ref(T0 + T1)|"},
           {"impulse_error", "N s", "max over the rows of |Lambda - Lambda_ref| of the impact"},
           {"start_height_error", "m", "|z0 - z0_ref| of the free start height"},
           {"iterations", "1", "Ipopt iterations"},
           {"solve_seconds", "s", "wall time of the solve"},
           {"ipopt_status", "", "the solver's status, after the post-solve manifold check"},
           {"check_knot_residual", "mixed", "manifold check: worst imposed row at a knot, jump rows included"}},
          "one hybrid forward prediction: one system, one method, one N"};
}

int largestN(const HybridSweep& sweep) { return *std::max_element(sweep.Ns.begin(), sweep.Ns.end()); }

std::vector<HybridSystem> readHybridSystems(const Config& cfg, const HybridSweep& sweep) {
  std::vector<HybridSystem> systems;
  if (!cfg.has("hybrid_systems")) return systems;
  const int Nmax = largestN(sweep);
  for (int N : sweep.Ns)
    if (Nmax % N != 0)
      cfg.invalid("N", "", "with hybrid_systems every N must divide the largest (" + std::to_string(Nmax) + ")");
  for (const Config& c : cfg.children("hybrid_systems")) systems.push_back(readSystem(c));
  return systems;
}

void startHybridSystems(std::vector<HybridSystem>& systems, RunContext& ctx, const HybridSweep& sweep) {
  for (HybridSystem& s : systems) {
    const std::uint64_t seed = systemSeed(ctx.seed(), s.name);
    std::mt19937_64 rng(seed);
    ctx.log() << "system seed " << seed << "\n";
    drawStart(s, sweep.input_segments, sweep.ida, rng, ctx.log());
  }
}

void runHybridSystems(const std::vector<HybridSystem>& systems, RunContext& ctx, const HybridSweep& sweep) {
  if (systems.empty()) return;
  Table& table = ctx.table("convergence_hybrid");
  for (const HybridSystem& s : systems) runSystem(s, ctx, table, sweep, largestN(sweep));
}

}  // namespace dircon::experiment
