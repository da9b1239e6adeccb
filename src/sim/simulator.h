#pragma once
// A hybrid rigid-contact simulator (issue 8): continuous phases of the
// constrained dynamics of the active contacts integrated with SUNDIALS IDA on
// the index-2 GGL form (integration::IdaStepper), events found as roots, an
// inelastic impact at every touchdown, a controller sampled at a fixed rate
// with zero-order hold, and impulsive disturbances. Contact laws, the impact
// map and the active-set choice are in contact.h.
//
// Phases. Between events the contact mode is fixed; the stepper integrates
//   H v̇ + C = B u_k + Wᵀ Λ,  G v̇ + Ġ v = 0   (held rows, ida_stepper.h)
// with u_k = controller(t_k, x(t_k)) held on [t_k, t_k + 1/rate). Root
// functions, per contact and mode (directions: all decreasing through 0):
//   off    g = gap (touchdown; g = gap + gap_tolerance/2 for a point that
//          starts the phase touching, so its round-off is no new touchdown);
//   stick  g = λ_n (lift-off) and g = μ λ_n - ‖λ_t‖ (the force leaves the cone);
//   slide  g = λ_n (lift-off) and g = v_t · e (the slip stops or reverses);
// with λ from integration::modeDynamics at the root's (q, v), not from IDA's
// un-error-controlled algebraic unknowns.
//
// Events. Touchdown: solveImpact (v⁻ → v⁺, impulses in the cone), then
// chooseMode at (q, v⁺). Other roots: chooseMode with the triggering contact
// (its old state tried last). An impulse p_W on a body at time t_d (applied
// at the body's centre of mass, τ = J_COMᵀ p) is an impact with the touching
// contacts (so it respects them: held points do not move, none pulls), then
// chooseMode. After an event with a new mode the stepper starts afresh at
// the event's state; an unchanged mode continues the integration. A spatial
// sliding contact keeps the slip direction of its phase start; the mode
// choice at every controller sample refreshes it (a new phase). More than
// max_events_at_one_time events without time advancing by 1e-12 s is Zeno
// and reported (kZeno), as is any event with no consistent choice.
//
// Sampling. At every sample t_k = t0 + k / rate (and at t_end) the state is
// recorded, the controller called and u_k validated (size nu, finite: else
// kControllerError); the stepper restarts there if u_k differs from u_(k-1)
// (v̇ jumps with u). Each restart begins again at order 1, so the global
// error grows with the number of restarts (measured: src/sim/README.md).
//
// Per-run state: a Simulator holds only its options and a reference to the
// immutable Model; run() builds its own stepper and workspaces, so one
// Simulator (or several) may run on many threads at once.
//
// Failures are never results: SimResult::status says what failed
// (kIntegratorFailure carries the IDA-derived integration::IntegratorStatus in
// integrator_status), the message names the time and the mode, and the
// trajectory up to the failure is kept but flagged by !ok().
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "integration/ida_stepper.h"
#include "multibody/model.h"
#include "sim/contact.h"
#include "sim/fall_detector.h"

namespace dircon::sim {

enum class SimStatus {
  kSuccess,
  kIntegratorFailure,  ///< an IDA call failed; see SimResult::integrator_status
  kNoConsistentImpact, ///< solveImpact found no complementary choice
  kNoConsistentMode,   ///< chooseMode found no consistent mode
  kZeno,               ///< too many events at one time
  kControllerError,    ///< the controller threw, or returned a wrong size or a non-finite value
};
const char* toString(SimStatus status);

/// u = controller(t, x), x = (q, v); nu entries.
using Controller = std::function<Eigen::VectorXd(double t, const Eigen::VectorXd& x)>;

/// An impulse p_W (N·s, world) on a named body at time t, applied at the
/// body's centre of mass. Impulses outside [t0, t_end] of a run are not
/// applied; several at one time are applied in their given order.
struct Impulse {
  double t = 0.0;
  std::string body;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

struct SimOptions {
  double control_rate = 1000.0;  ///< Hz, controller samples (zero-order hold)
  integration::IdaStepperOptions ida = defaultIda();
  ContactOptions contact;
  std::vector<Impulse> impulses;
  int max_events_at_one_time = 50;
  /// If set, checked at every sample: a fall ends the run (EndReason::kFell).
  std::optional<FallCriteria> fall;
  /// The stepper defaults of the simulator: rtol = atol = 1e-10.
  static integration::IdaStepperOptions defaultIda() {
    integration::IdaStepperOptions o;
    o.rtol = 1e-10;
    o.atol = 1e-10;
    return o;
  }
};

/// Why a run ended (SimResult::end_reason).
enum class EndReason {
  kTimeReached,  ///< t_end reached
  kFell,         ///< the fall detector fired (SimResult::fall); status kSuccess
  kFailure,      ///< status is not kSuccess
};
const char* toString(EndReason reason);

enum class EventKind { kTouchdown, kLiftOff, kSlipStart, kSlipStop, kImpulse, kStart };
const char* toString(EventKind kind);

struct SimEvent {
  double t = 0.0;
  EventKind kind = EventKind::kStart;
  int contact = -1;              ///< model contact index (-1 for impulses and the start)
  double energy_before = 0.0;    ///< J, kinetic + potential
  double energy_after = 0.0;
  Mode mode_after;
  std::vector<Eigen::Vector3d> impulse_W;  ///< per contact (impacts only)
  Eigen::VectorXd x_before, x_after;       ///< state (q, v) just before and after the event
};

struct SimResult {
  SimStatus status = SimStatus::kSuccess;
  integration::IntegratorStatus integrator_status = integration::IntegratorStatus::kSuccess;
  std::string message;  ///< empty on success
  EndReason end_reason = EndReason::kTimeReached;
  FallCheck fall;       ///< the criterion that fired (end_reason kFell), with its detail
  /// One line: "time reached", "fell at t = 0.31 s: pelvis low (…)" or
  /// "failed at …: <status>: <message>".
  std::string endDescription() const;

  Eigen::VectorXd t;  ///< sample times t_k and the end time (or the failure time)
  Eigen::MatrixXd x;  ///< nx x nt, the state at t
  Eigen::MatrixXd u;  ///< nu x nt, the input held from t (last column: the input at the end)
  std::vector<Mode> modes;  ///< the contact mode at each t (after any event there)
  std::vector<SimEvent> events;
  long steps = 0;       ///< IDA internal steps
  int phase_starts = 0; ///< stepper starts (phases)

  bool ok() const { return status == SimStatus::kSuccess; }
  /// Returns *this if ok(), else throws integration::IntegrationError.
  const SimResult& orThrow() const;
};

class Simulator {
 public:
  /// Keeps a reference to `model`. Throws ArgumentError on invalid options:
  /// a rate that is not positive and finite, bad tolerances, an impulse on an
  /// unknown body or with a non-finite value, fall criteria that name an
  /// unknown body.
  Simulator(const multibody::Model& model, const SimOptions& options = {});

  /// Simulates from x0 = (q0, v0) at t0 to t_end. x0 must close the loops
  /// (|φ_loops| ≤ 1e-9) and penetrate no contact by more than the gap
  /// tolerance; touching contacts that approach are resolved by an impact at
  /// t0. Throws ArgumentError on bad sizes, NaN, t_end ≤ t0, an empty
  /// controller or an infeasible x0; a failed run returns !ok().
  SimResult run(const Eigen::VectorXd& x0, double t0, double t_end, const Controller& controller) const;

  const SimOptions& options() const { return options_; }

 private:
  const multibody::Model& model_;
  SimOptions options_;
  std::vector<int> impulse_bodies_;
};

/// Kinetic plus potential energy at x (J).
double totalEnergy(const multibody::Model& model, multibody::Data<double>& data, const Eigen::VectorXd& x);

}  // namespace dircon::sim
