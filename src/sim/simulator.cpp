#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "multibody/dynamics.h"

namespace dircon::sim {

using multibody::Data;
using multibody::Model;
using integration::IntegratorStatus;

const char* toString(SimStatus status) {
  switch (status) {
    case SimStatus::kSuccess: return "success";
    case SimStatus::kIntegratorFailure: return "integrator failure";
    case SimStatus::kNoConsistentImpact: return "no consistent impact";
    case SimStatus::kNoConsistentMode: return "no consistent contact mode";
    case SimStatus::kZeno: return "too many events at one time (Zeno)";
    case SimStatus::kControllerError: return "controller error";
  }
  return "unknown status";
}

const char* toString(EndReason reason) {
  switch (reason) {
    case EndReason::kTimeReached: return "time reached";
    case EndReason::kFell: return "fell";
    case EndReason::kFailure: return "failure";
  }
  return "unknown end reason";
}

std::string SimResult::endDescription() const {
  std::ostringstream os;
  const double t_last = t.size() ? t(t.size() - 1) : 0.0;
  switch (end_reason) {
    case EndReason::kTimeReached: os << "time reached (t = " << t_last << " s)"; break;
    case EndReason::kFell: os << "fell at t = " << t_last << " s: " << toString(fall.reason) << " (" << fall.detail << ")"; break;
    case EndReason::kFailure: os << "failed: " << toString(status) << ": " << message; break;
  }
  return os.str();
}

const char* toString(EventKind kind) {
  switch (kind) {
    case EventKind::kTouchdown: return "touchdown";
    case EventKind::kLiftOff: return "lift-off";
    case EventKind::kSlipStart: return "slip start";
    case EventKind::kSlipStop: return "slip stop";
    case EventKind::kImpulse: return "impulse";
    case EventKind::kStart: return "start";
  }
  return "unknown event";
}

const SimResult& SimResult::orThrow() const {
  if (!ok())
    throw integration::IntegrationError(integrator_status,
                                        std::string("Simulator: ") + toString(status) + ": " + message);
  return *this;
}

double totalEnergy(const Model& model, Data<double>& data, const Eigen::VectorXd& x) {
  const auto q = x.head(model.nq());
  multibody::forwardKinematics(model, data, q, x.tail(model.nv()));
  return multibody::kineticEnergy(model, data) + multibody::potentialEnergy(model, data, q);
}

Simulator::Simulator(const Model& model, const SimOptions& options) : model_(model), options_(options) {
  const char* where = "Simulator";
  if (!(options.control_rate > 0.0) || !std::isfinite(options.control_rate)) {
    std::ostringstream os;
    os << where << ": argument 'options.control_rate' = " << options.control_rate
       << " Hz must be positive and finite";
    throw ArgumentError(os.str());
  }
  integration::checkStepperOptions(where, options.ida);
  checkContactOptions(where, options.contact);
  if (options.max_events_at_one_time <= 0)
    throw ArgumentError(std::string(where) + ": argument 'options.max_events_at_one_time' must be positive");
  if (options.fall) {
    const FallDetector validated(model, *options.fall);  // throws on bad criteria
    (void)validated;
  }
  for (size_t i = 0; i < options.impulses.size(); ++i) {
    const Impulse& p = options.impulses[i];
    const std::string name = "options.impulses[" + std::to_string(i) + "]";
    if (!std::isfinite(p.t)) throw ArgumentError(std::string(where) + ": argument '" + name + ".t' is not finite");
    checkFinite(where, (name + ".p_W").c_str(), p.p_W);
    try {
      impulse_bodies_.push_back(model.bodyIndex(p.body));
    } catch (const ArgumentError& e) {
      throw ArgumentError(std::string(where) + ": argument '" + name + ".body': " + e.what());
    }
  }
}

namespace {

bool sameMode(const Mode& a, const Mode& b) {
  for (size_t c = 0; c < a.size(); ++c) {
    if (a[c].state != b[c].state) return false;
    if (a[c].state == ContactState::kSlide && (a[c].slip_W - b[c].slip_W).norm() > 1e-12) return false;
  }
  return true;
}

/// One simulation's mutable state.
struct Run {
  const Model& model;
  const SimOptions& opt;
  const Controller& controller;
  const std::vector<int>& impulse_bodies;
  Data<double> data;
  integration::IdaStepper stepper;
  Mode mode;
  Eigen::VectorXd u_hold;
  Eigen::VectorXd x;
  double t = 0.0;
  bool need_start = true;
  SimResult res;
  std::vector<double> ts;
  std::vector<Eigen::VectorXd> xs, us;
  double last_event_t = -INFINITY;
  int events_here = 0;

  enum class RootKind { kGap, kNormal, kCone, kSlip };
  struct RootSpec {
    int contact;
    RootKind kind;
    double offset = 0.0;  ///< added to g (kGap of a point that starts the phase touching)
  };
  std::vector<RootSpec> roots;

  Run(const Model& m, const SimOptions& o, const Controller& c, const std::vector<int>& ib)
      : model(m), opt(o), controller(c), impulse_bodies(ib), data(m), stepper(m, o.ida),
        mode(m.contacts.size()) {}

  bool failed() const { return res.status != SimStatus::kSuccess; }

  void fail(SimStatus status, const std::string& what) {
    std::ostringstream os;
    os.precision(17);
    os << what << " (t = " << t << ", mode: " << describe(model, mode) << ")";
    res.status = status;
    res.message = os.str();
  }

  /// u = controller(t, x), checked.
  bool sample() {
    Eigen::VectorXd u;
    try {
      u = controller(t, x);
    } catch (const std::exception& e) {
      fail(SimStatus::kControllerError, std::string("the controller threw: ") + e.what());
      return false;
    }
    if (u.size() != model.nu()) {
      fail(SimStatus::kControllerError, "the controller returned " + std::to_string(u.size()) +
                                            " inputs, the model '" + model.name + "' has nu = " +
                                            std::to_string(model.nu()));
      return false;
    }
    if (!u.allFinite()) {
      fail(SimStatus::kControllerError, "the controller returned a non-finite input");
      return false;
    }
    u_hold = u;
    return true;
  }

  void record() {
    ts.push_back(t);
    xs.push_back(x);
    us.push_back(u_hold);
    res.modes.push_back(mode);
  }

  /// Root functions of the current mode (simulator.h).
  void rootFunctions(const Eigen::VectorXd& xr, Eigen::Ref<Eigen::VectorXd> g) {
    const int n = model.nq();
    const auto ps = pointStates(model, data, opt.contact, xr.head(n), xr.tail(n));
    std::vector<Eigen::Vector3d> F;
    bool need_forces = false;
    for (const auto& r : roots) need_forces |= r.kind != RootKind::kGap;
    if (need_forces) {
      const auto acc = integration::modeDynamics(model, data, stepperMode(model, mode, opt.contact.mu), xr.head(n),
                                               xr.tail(n), u_hold);
      F = modeContactForces(model, data, opt.contact, mode, acc.lambda);
    }
    for (size_t i = 0; i < roots.size(); ++i) {
      const int c = roots[i].contact;
      switch (roots[i].kind) {
        case RootKind::kGap: g(i) = ps[c].gap + roots[i].offset; break;
        case RootKind::kNormal: g(i) = F[c].z(); break;
        case RootKind::kCone: g(i) = opt.contact.mu * F[c].z() - tangential(model, F[c]).norm(); break;
        case RootKind::kSlip: g(i) = tangential(model, ps[c].v_W).dot(mode[c].slip_W); break;
      }
    }
  }

  bool startPhase() {
    roots.clear();
    const int n = model.nq();
    const auto ps = pointStates(model, data, opt.contact, x.head(n), x.tail(n));
    for (size_t c = 0; c < mode.size(); ++c) {
      const int ci = static_cast<int>(c);
      switch (mode[c].state) {
        case ContactState::kOff:
          // A point that leaves (or grazes) the terrain starts at g ≈ 0: its
          // touchdown root waits for half the gap tolerance of penetration,
          // so round-off at the start is not taken for a new touchdown.
          roots.push_back({ci, RootKind::kGap,
                           ps[c].gap <= opt.contact.gap_tolerance ? 0.5 * opt.contact.gap_tolerance : 0.0});
          break;
        case ContactState::kStick:
          roots.push_back({ci, RootKind::kNormal});
          roots.push_back({ci, RootKind::kCone});
          break;
        case ContactState::kSlide:
          roots.push_back({ci, RootKind::kNormal});
          roots.push_back({ci, RootKind::kSlip});
          break;
      }
    }
    const std::vector<int> directions(roots.size(), -1);
    IntegratorStatus s;
    try {
      s = stepper.start(
          t, x, stepperMode(model, mode, opt.contact.mu), [this](double) { return u_hold; },
          static_cast<int>(roots.size()),
          [this](double, const Eigen::VectorXd& xr, Eigen::Ref<Eigen::VectorXd> g) { rootFunctions(xr, g); },
          directions);
    } catch (const std::exception& e) {
      fail(SimStatus::kIntegratorFailure, std::string("phase start failed: ") + e.what());
      res.integrator_status = IntegratorStatus::kOther;
      return false;
    }
    if (s != IntegratorStatus::kSuccess) {
      res.integrator_status = s;
      fail(SimStatus::kIntegratorFailure, "phase start: " + stepper.message());
      return false;
    }
    x = stepper.state();  // projected onto the held rows
    need_start = false;
    ++res.phase_starts;
    return true;
  }

  bool countEvent() {
    if (t - last_event_t < 1e-12) {
      if (++events_here > opt.max_events_at_one_time) {
        fail(SimStatus::kZeno, std::to_string(events_here) + " events without time advancing");
        return false;
      }
    } else {
      events_here = 1;
      last_event_t = t;
    }
    return true;
  }

  /// Impact with external generalized impulse tau_ext, then the mode choice.
  bool impact(EventKind kind, int contact, const Eigen::VectorXd& tau_ext) {
    if (!countEvent()) return false;
    const int n = model.nq();
    SimEvent ev;
    ev.t = t;
    ev.kind = kind;
    ev.contact = contact;
    ev.energy_before = totalEnergy(model, data, x);
    ev.x_before = x;
    const ImpactResult imp = solveImpact(model, data, opt.contact, x.head(n), x.tail(n), tau_ext);
    if (!imp.ok) {
      fail(SimStatus::kNoConsistentImpact, imp.message);
      return false;
    }
    x.tail(n) = imp.v_plus;
    ev.impulse_W = imp.impulse_W;
    mode = imp.mode;
    if (!choose(-1, true)) return false;
    ev.energy_after = totalEnergy(model, data, x);
    ev.x_after = x;
    ev.mode_after = mode;
    res.events.push_back(ev);
    need_start = true;
    return true;
  }

  /// chooseMode at (t, x); sets need_start if the mode changed.
  bool choose(int trigger, bool prefer_current) {
    const int n = model.nq();
    const ModeChoice ch =
        chooseMode(model, data, opt.contact, x.head(n), x.tail(n), u_hold, mode, trigger, prefer_current);
    if (!ch.ok) {
      fail(SimStatus::kNoConsistentMode, ch.message);
      return false;
    }
    if (!sameMode(ch.mode, mode)) need_start = true;
    mode = ch.mode;
    return true;
  }

  /// A non-impact root of contact c.
  bool modeEvent(const RootSpec& r) {
    if (!countEvent()) return false;
    SimEvent ev;
    ev.t = t;
    ev.contact = r.contact;
    ev.kind = r.kind == RootKind::kNormal ? EventKind::kLiftOff
              : r.kind == RootKind::kCone ? EventKind::kSlipStart
                                          : EventKind::kSlipStop;
    ev.energy_before = ev.energy_after = totalEnergy(model, data, x);
    ev.x_before = ev.x_after = x;
    if (!choose(r.contact, true)) return false;
    ev.mode_after = mode;
    res.events.push_back(ev);
    return true;
  }

  /// Integrates from t to t_stop (> t), handling the roots on the way.
  bool integrateTo(double t_stop) {
    while (t < t_stop) {
      if (need_start && !startPhase()) return false;
      const integration::StepOutcome out = stepper.step(t_stop);
      if (!out.ok()) {
        res.integrator_status = out.status;
        t = out.t;
        fail(SimStatus::kIntegratorFailure, stepper.message());
        return false;
      }
      t = out.t;
      x = stepper.state();
      if (out.roots.empty()) {
        if (out.reached_stop) break;
        continue;
      }
      // Touchdowns first (one impact resolves every touching point).
      const auto td = std::find_if(out.roots.begin(), out.roots.end(),
                                   [&](int i) { return roots[i].kind == RootKind::kGap; });
      if (td != out.roots.end()) {
        if (!impact(EventKind::kTouchdown, roots[*td].contact, Eigen::VectorXd::Zero(model.nv()))) return false;
      } else if (!modeEvent(roots[out.roots.front()])) {
        return false;
      }
      if (out.reached_stop) break;
    }
    t = t_stop;
    return true;
  }

  /// The result: the recorded samples, the steps, and kFailure as the end reason of a failed run.
  SimResult finish() {
    const Eigen::Index nt = static_cast<Eigen::Index>(ts.size());
    res.t.resize(nt);
    res.x.resize(model.nx(), nt);
    res.u.resize(model.nu(), nt);
    for (Eigen::Index k = 0; k < nt; ++k) {
      res.t(k) = ts[k];
      res.x.col(k) = xs[k];
      res.u.col(k) = us[k];
    }
    res.steps = stepper.counters().steps;
    if (!res.ok()) res.end_reason = EndReason::kFailure;
    return res;
  }

  /// The impulse's generalized force J_COMᵀ p.
  Eigen::VectorXd impulseForce(size_t i) {
    const Impulse& p = opt.impulses[i];
    const int b = impulse_bodies[i];
    multibody::forwardKinematics(model, data, x.head(model.nq()));
    const multibody::PointOnBody com{"impulse", b, model.bodies[b].com_B};
    Eigen::Matrix3Xd J(3, model.nv());
    multibody::pointJacobian(model, data, com, J);
    return J.transpose() * p.p_W;
  }
};

/// Simulator::run's x0: loops closed (and their velocity), no contact below the terrain.
void checkStartState(const Model& model, multibody::Data<double>& data, const SimOptions& options,
                     const Eigen::VectorXd& x0, const char* where) {
  const int n = model.nq();
  multibody::ConstraintSet loops;
  Eigen::VectorXd phi;
  Eigen::MatrixXd J;
  multibody::forwardKinematics(model, data, x0.head(n));
  multibody::constraintKinematics<double>(model, data, loops, &phi, &J, nullptr);
  if (phi.size() > 0 && (phi.lpNorm<Eigen::Infinity>() > 1e-9 || (J * x0.tail(n)).lpNorm<Eigen::Infinity>() > 1e-9)) {
    std::ostringstream os;
    os << where << ": argument 'x0' does not close the loops of model '" << model.name
       << "': |phi_loops| = " << phi.lpNorm<Eigen::Infinity>() << ", |J_loops v| = "
       << (J * x0.tail(n)).lpNorm<Eigen::Infinity>() << " (tolerance 1e-9)";
    throw ArgumentError(os.str());
  }
  const auto ps = pointStates(model, data, options.contact, x0.head(n), x0.tail(n));
  for (size_t c = 0; c < ps.size(); ++c) {
    if (ps[c].gap < -options.contact.gap_tolerance) {
      std::ostringstream os;
      os << where << ": argument 'x0': contact '" << model.contacts[c].name << "' is " << -ps[c].gap
         << " m below the terrain (" << options.contact.terrain.describe() << ")";
      throw ArgumentError(os.str());
    }
  }
}

/// The impulses' indices in time order (stable: equal times keep their order).
std::vector<size_t> impulseOrder(const std::vector<Impulse>& impulses) {
  std::vector<size_t> order(impulses.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return impulses[a].t < impulses[b].t; });
  return order;
}

}  // namespace

SimResult Simulator::run(const Eigen::VectorXd& x0, double t0, double t_end, const Controller& controller) const {
  const char* where = "Simulator::run";
  const Model& model = model_;
  checkSize(where, "x0", x0.size(), model.nx());
  checkFinite(where, "x0", x0);
  if (!std::isfinite(t0) || !std::isfinite(t_end) || !(t_end > t0)) {
    std::ostringstream os;
    os << where << ": arguments 't0' = " << t0 << ", 't_end' = " << t_end << " must be finite with t_end > t0";
    throw ArgumentError(os.str());
  }
  if (!controller) throw ArgumentError(std::string(where) + ": argument 'controller' is empty");
  Run R(model, options_, controller, impulse_bodies_);
  R.t = t0;
  R.x = x0;
  checkStartState(model, R.data, options_, x0, where);
  const std::vector<size_t> order = impulseOrder(options_.impulses);
  size_t next_impulse = 0;
  while (next_impulse < order.size() && options_.impulses[order[next_impulse]].t < t0) ++next_impulse;

  // Start: an impact if touching points approach, then the mode.
  R.u_hold = Eigen::VectorXd::Zero(model.nu());
  if (!R.impact(EventKind::kStart, -1, Eigen::VectorXd::Zero(model.nv()))) return R.finish();
  const double dt = 1.0 / options_.control_rate;
  std::optional<FallDetector> fall;
  if (options_.fall) fall.emplace(model, *options_.fall);
  for (long k = 0;; ++k) {
    // Impulses due now.
    while (next_impulse < order.size() && options_.impulses[order[next_impulse]].t <= R.t) {
      const size_t i = order[next_impulse++];
      if (!R.impact(EventKind::kImpulse, -1, R.impulseForce(i))) return R.finish();
    }
    const Eigen::VectorXd u_before = R.u_hold;
    if (!R.sample()) return R.finish();
    // The new input may change the consistent mode (a contact let go).
    if (!R.choose(-1, true)) return R.finish();
    R.record();
    if (fall) {
      R.res.fall = fall->check(R.data, options_.contact.terrain, R.x);
      if (R.res.fall.fell()) {
        R.res.end_reason = EndReason::kFell;
        break;
      }
    }
    if (R.t >= t_end) break;
    const double t_next = std::min(t0 + static_cast<double>(k + 1) * dt, t_end);
    // Restart for a new input unless a new phase starts anyway (an unchanged
    // input keeps IDA's history: restarts at order 1 cost accuracy).
    if (!R.need_start && R.u_hold != u_before) {
      const IntegratorStatus s = R.stepper.restart();
      if (s != IntegratorStatus::kSuccess) {
        R.res.integrator_status = s;
        R.fail(SimStatus::kIntegratorFailure, R.stepper.message());
        return R.finish();
      }
    }
    while (next_impulse < order.size() && options_.impulses[order[next_impulse]].t < t_next) {
      const size_t i = order[next_impulse];
      if (!R.integrateTo(options_.impulses[i].t)) return R.finish();
      ++next_impulse;
      if (!R.impact(EventKind::kImpulse, -1, R.impulseForce(i))) return R.finish();
    }
    if (!R.integrateTo(t_next)) return R.finish();
  }
  return R.finish();
}

}  // namespace dircon::sim
