// Closed-loop tracking of a DIRCON plan (paper §III-B, §III-C): the
// four-bar linkage (robots/four_bar, a closed chain with one actuated crank,
// |u| ≤ 20 N m) plans a minimum-effort half turn of its crank, from the home
// pose at rest to crank + π at rest in T = 1.5 s (DIRCON, 31 knots, the
// post-solve manifold check); the constrained TVLQR (eqs. 19–22, the
// paper's planar weights 100 / 1, R = 0.01) is solved along it; and the
// hybrid simulator (src/sim, IDA on the index-2 form, loops held) runs the
// plan at 1 kHz with zero-order hold, with an impulse on the coupler at
// t = 0.5 s, three times:
//   closed loop   u = QP controller of eq. (24) (src/control), perturbed;
//   open loop     u = u₀(t) (the plan's input, no feedback), perturbed;
//   nominal       closed loop without the impulse.
// Checks (exit status 1 if one fails, each printed with its number):
//   - closed loop, perturbed: final error ‖x(T) − x₀(T)‖∞ < 1e-3, and below
//     a tenth of its own peak after the impulse (the perturbation is rejected);
//   - open loop does worse: its final error > 5 × the closed loop's;
//   - nominal: final error < 1e-3 (zero-order hold of a first-order-hold plan);
//   - every torque within the limit, every QP solved (a failed QP stops the
//     simulation with kControllerError, it never becomes a torque).
//
// usage: four_bar_tracking   (no arguments; prints the numbers)
#include <cmath>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "control/qp_controller.h"
#include "transcription/manifold_check.h"
#include "transcription/plan_trajectory.h"
#include "transcription/transcription.h"
#include "multibody/dynamics.h"
#include "lqr/tvlqr.h"
#include "multibody/model.h"
#include "sim/simulator.h"

namespace {

namespace mb = dircon::multibody;
namespace tr = dircon::transcription;
namespace nlp = dircon::nlp;
using Eigen::VectorXd;

constexpr int kKnots = 31;
constexpr double kDuration = 1.5;          // s
constexpr double kImpulseTime = 0.5;       // s
constexpr double kImpulse = 0.5;           // N s, world x, on the coupler's centre of mass

/// The loop closed at crank angle `theta`: Gauss–Newton on the other
/// coordinates from q (least-norm steps on their columns of J), and the
/// velocity with crank rate `rate` and J v = 0. For the initial guess.
VectorXd closedState(const mb::Model& model, int crank, double theta, double rate, VectorXd q) {
  const int n = model.nq();
  mb::Data<double> data(model);
  const mb::ConstraintSet loops = mb::makeConstraintSet(model, {});
  Eigen::MatrixXd J;
  VectorXd phi;
  q(crank) = theta;
  auto others = [&](const Eigen::MatrixXd& M) {
    Eigen::MatrixXd O(M.rows(), n - 1);
    for (int i = 0, k = 0; i < n; ++i)
      if (i != crank) O.col(k++) = M.col(i);
    return O;
  };
  auto addOthers = [&](VectorXd& y, const VectorXd& dy) {
    for (int i = 0, k = 0; i < n; ++i)
      if (i != crank) y(i) += dy(k++);
  };
  for (int it = 0; it < 50; ++it) {
    mb::forwardKinematics(model, data, q);
    mb::constraintKinematics<double>(model, data, loops, &phi, &J, nullptr);
    if (phi.lpNorm<Eigen::Infinity>() < 1e-13) break;
    addOthers(q, -others(J).completeOrthogonalDecomposition().solve(phi));
  }
  VectorXd x = VectorXd::Zero(2 * n);
  x.head(n) = q;
  x(n + crank) = rate;
  VectorXd v_others = -others(J).completeOrthogonalDecomposition().solve(J.col(crank) * rate);
  VectorXd v = x.tail(n);
  addOthers(v, v_others);
  x.tail(n) = v;
  return x;
}

/// The DIRCON plan of the half turn. Throws if Ipopt or the manifold check fails.
dircon::trajectory::Trajectory planHalfTurn(const mb::Model& model) {
  const int n = model.nq();
  tr::ModeSpec mode;
  mode.name = "half_turn";
  mode.num_knots = kKnots;
  mode.h = kDuration / (kKnots - 1);
  tr::Transcription dircon(model, {mode}, tr::TranscriptionOptions{});
  VectorXd x_start = VectorXd::Zero(model.nx());
  x_start.head(n) = model.q_home;
  dircon.fixState(0, 0, x_start);
  // The end: crank at home + π, every velocity zero; the other two angles
  // follow from the loop (DIRCON imposes φ = 0 at every knot).
  const int crank = model.jointIndex("crank");
  const double crank_end = model.q_home(crank) + M_PI;
  const tr::ModeLayout& L = dircon.layout(0);
  dircon.problem().setBounds(L.x[kKnots - 1] + crank, crank_end, crank_end);
  for (int i = 0; i < n; ++i) dircon.problem().setBounds(L.x[kKnots - 1] + n + i, 0.0, 0.0);
  VectorXd q_guess = model.q_home;
  for (int k = 0; k < kKnots; ++k) {  // guess: the crank turns at a constant rate, the loop closed
    const VectorXd x = closedState(model, crank, model.q_home(crank) + M_PI * k / (kKnots - 1.0),
                                   M_PI / kDuration, q_guess);
    q_guess = x.head(n);
    dircon.setStateGuess(0, k, x);
  }
  dircon.addEffortCost(VectorXd::Ones(model.nu()));
  nlp::IpoptOptions ipopt;
  ipopt.tol = 1e-8;
  ipopt.limited_memory_max_history = 20;
  const nlp::SolveResult result = tr::solveAndCheck(dircon, ipopt);
  std::printf("plan: DIRCON, %d knots, Ipopt %s after %d iterations, effort %.6g\n", kKnots,
              nlp::toString(result.status).c_str(), result.iterations, result.cost);
  if (!nlp::isSuccess(result.status)) throw std::runtime_error("no plan: " + result.message);
  return tr::planTrajectory(dircon, result.z);
}

struct Run {
  dircon::sim::SimResult sim;
  double final_error = 0.0;     // ‖x(T) − x₀(T)‖∞
  double peak_after = 0.0;      // max over t ≥ t_impulse of ‖x − x₀‖∞
  double peak_torque = 0.0;
  int qp_steps = 0;
};

Run simulate(const mb::Model& model, const dircon::trajectory::Trajectory& plan, bool perturb,
             const dircon::sim::Controller& controller) {
  dircon::sim::SimOptions o;
  o.control_rate = 1000.0;
  if (perturb) o.impulses = {{kImpulseTime, "coupler", Eigen::Vector3d(kImpulse, 0.0, 0.0)}};
  Run r;
  r.sim = dircon::sim::Simulator(model, o).run(plan.state(0.0), 0.0, kDuration, controller);
  if (!r.sim.ok()) throw std::runtime_error(std::string("simulation failed: ") + r.sim.message);
  const Eigen::Index last = r.sim.t.size() - 1;
  r.final_error = (r.sim.x.col(last) - plan.state(kDuration)).cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i <= last; ++i) {
    if (r.sim.t(i) >= kImpulseTime)
      r.peak_after = std::max(r.peak_after, (r.sim.x.col(i) - plan.state(r.sim.t(i))).cwiseAbs().maxCoeff());
  }
  r.peak_torque = r.sim.u.cwiseAbs().maxCoeff();
  return r;
}

bool check(bool ok, const char* what) {
  std::printf("  [%s] %s\n", ok ? "ok" : "FAILED", what);
  return ok;
}

}  // namespace

int main() {
  try {
    const mb::Model model = mb::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/four_bar/model.yaml");
    const dircon::trajectory::Trajectory plan = planHalfTurn(model);

    dircon::lqr::TvlqrOptions lqr_options;
    lqr_options.weights = dircon::lqr::LqrWeights::paperPlanar(model.nq(), model.nu());
    // Q_f = 0.01 I, not Q: with Q_f = Q the four-bar's light crank starts the
    // Riccati equation with a transient of ~1e-7 s (README, TVLQR), which the
    // stored samples of S(t) (two per spline interval) cannot represent: their
    // cubic Hermite interpolant then swings through wrong signs in the last
    // sample interval and the QP drives the crank the wrong way.
    lqr_options.weights.qf_diag.setConstant(0.01);
    std::vector<dircon::lqr::TvlqrSolution> lqr{dircon::lqr::solveConstrainedTvlqr(model, plan, 0, lqr_options)};
    if (!lqr[0].ok()) throw std::runtime_error("TVLQR failed: " + lqr[0].message);
    std::printf("TVLQR: %ld CVODE steps, max |PP^T - I| %.2g, max |PF^T| %.2g\n", lqr[0].steps,
                lqr[0].orthonormality_error.maxCoeff(), lqr[0].nullspace_error.maxCoeff());

    dircon::control::QpControllerOptions qp_options;
    qp_options.control_rate = 1000.0;
    auto closedLoop = [&](dircon::control::QpController& ctl, int& steps) {
      return [&ctl, &steps](double t, const VectorXd& x) {
        const dircon::control::ControlStep s = ctl.step(t, x);
        if (!s.ok()) throw std::runtime_error(s.message);  // the simulator reports kControllerError
        ++steps;
        return s.u;
      };
    };
    dircon::control::QpController ctl(model, plan, lqr, lqr_options.weights, qp_options);
    int steps = 0;
    Run closed = simulate(model, plan, true, closedLoop(ctl, steps));
    closed.qp_steps = steps;
    Run open = simulate(model, plan, true, [&](double t, const VectorXd&) { return plan.input(std::min(t, kDuration)); });
    ctl.reset();
    steps = 0;
    Run nominal = simulate(model, plan, false, closedLoop(ctl, steps));
    nominal.qp_steps = steps;

    std::printf("impulse %.3g N s on the coupler at t = %.2f s; 1 kHz zero-order hold; |u| <= %.0f N m\n", kImpulse,
                kImpulseTime, model.torque_limit(0));
    std::printf("%-24s %14s %16s %12s %9s\n", "run", "final |x - x0|", "peak after imp.", "peak |u|", "QP steps");
    for (const auto& [name, r] : {std::pair<const char*, const Run&>{"closed loop (QP + LQR)", closed},
                                  {"open loop (u0 only)", open},
                                  {"closed loop, no impulse", nominal}}) {
      std::printf("%-24s %14.3e %16.3e %12.4g %9d\n", name, r.final_error, r.peak_after, r.peak_torque, r.qp_steps);
    }
    bool ok = true;
    ok &= check(closed.final_error < 1e-3, "closed loop: final error < 1e-3");
    ok &= check(closed.final_error < 0.1 * closed.peak_after, "closed loop: final error < 0.1 x its peak after the impulse");
    ok &= check(open.final_error > 5.0 * closed.final_error, "open loop: final error > 5 x the closed loop's");
    ok &= check(nominal.final_error < 1e-3, "closed loop without impulse: final error < 1e-3");
    const double limit = model.torque_limit(0) * (1 + 1e-9);
    ok &= check(closed.peak_torque <= limit && nominal.peak_torque <= limit, "torques within the limit");
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "four_bar_tracking: " << e.what() << "\n";
    return 1;
  }
}
