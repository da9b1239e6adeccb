#pragma once
// The QP feedback controller of the paper (§III-C, eq. 24): at every control
// step, one dense convex QP in the accelerations, inputs and contact forces
// whose cost is the time-varying LQR's (§III-B, eqs. 17–22) one-step HJB
// cost, solved with the Goldfarb–Idnani solver of src/qp.
//
// Notation. n = nq = nv, m = nu, state x = (q, v) (2n), plan x₀(t), u₀(t)
// (trajectory::Trajectory), x̃ = x − x₀(t), ũ = u − u₀(t); S(t) (2n x 2n)
// the cost-to-go matrix of the constrained TVLQR of the plan's mode
// (lqr::TvlqrSolution), R = diag(LqrWeights::r_diag) (m x m).
//
// Decision variables z = (v̇, λ_L, u, β, η), in this order:
//   v̇   n      the accelerations;
//   λ_L  r_L    the loop forces on the r_L independent rows of the model's
//               loops (pinned once at the model's home pose, multibody::
//               pinIndependentRows; loops are bilateral, so they are hard);
//   u    m      the inputs;
//   β    n_β    friction-polyhedron coefficients, N_d per contact in the QP
//               (planar: N_d = 2, the generators n ± μ x̂; spatial: N_d =
//               QpControllerOptions::friction_directions, n + μ d_i with
//               d_i = (cos 2πi/N_d, sin 2πi/N_d, 0)); λ_c = W_c β_c, the
//               force of contact c along the model's constraint axes, W_c
//               (pointDim x N_d) the axis components of the generators
//               w_ic = n_c + μ d_ic (paper §III-C), n_c = +z (terrain.h);
//   η    n_η    the no-slip slack (below).
//
// Cost (eq. 24 with the actual accelerations): the paper's
//   ũᵀRũ + 2 x̃ᵀS (A x̃ + B ũ)
// is the HJB expansion of d/dt (x̃ᵀSx̃) along the linearisation d/dt x̃ =
// A x̃ + B ũ (eq. 18). Here d/dt x̃ is written with the actual accelerations,
// d/dt x̃ = (v − v₀, v̇ − v̇₀), of which only v̇ is a decision; dropping the
// terms constant in z,
//   J(z) = ũᵀRũ + 2 (S x̃)_vᵀ v̇ + w_η ‖η‖² + ε_β ‖β‖²,
// (S x̃)_v the last n entries of S x̃; w_η = slack_weight, ε_β =
// force_regularization (a small Tikhonov term: with N_d > pointDim or a
// rank-deficient contact Jacobian the forces are not unique, and the QP
// must be strictly convex on the null space of its equalities). As ½zᵀHz + gᵀz:
//   H = blkdiag(0_n, 0, 2R, 2ε_β I, 2w_η I),  g = (2 (S x̃)_v, 0, −2R u₀, 0, 0).
// H is only semidefinite (no weight on v̇, λ_L), but definite on the null
// space of the equalities below (they fix v̇ and λ_L given u and β).
//
// Scaling. Both forms below are posed in z̃ = D⁻¹z, D = diag(H)^(−½) on
// (u, β, η) and 1 on (v̇, λ_L): that block of the Hessian is then the
// identity whatever R, ε_β and w_η are, so the weight ratio w_η/ε_β does not
// enter the Hessian's conditioning (src/control/README.md). After the solve
// η is taken from the returned v̇ (η = J v̇ + J̇v on the no-slip rows).
//
// Two forms are handed to the solver, with the same minimiser
// (QpControllerOptions::eliminate_dynamics; tests/control checks they agree):
//   reduced (default)  the dynamics and loop rows, [H_q −J_Lᵀ; J_L 0] (v̇, λ_L)
//     = (B u + Σ J_cᵀW β_c − C, −J̇_L v), are solved for (v̇, λ_L) = a + G y,
//     y = (u, β, η) (one LU of the (n + r_L)-square KKT matrix), and the QP is
//     posed in y: diagonal definite Hessian blkdiag(2R, 2ε_β I, 2w_η I),
//     g_y + Gᵀ g_(v̇, λ_L), the no-slip rows and inequalities composed with
//     a + G y. It has n + r_L fewer variables and equalities (biped3d: 68 and
//     24 instead of 86 and 42), which is what the Goldfarb–Idnani solve scales
//     with (bench/README.md: control step);
//   augmented  all of z, with H + ρÂᵀÂ and g − ρÂᵀb̂ (ρ = max(1, max diag H);
//     Â, b̂ the equality rows scaled to unit norm): the added
//     (ρ/2)(‖Âz − b̂‖² − ‖b̂‖²) is constant on the feasible set and makes the
//     Hessian definite, so the solver factors it once instead of detecting
//     the semidefinite H (a failed Cholesky and an LDLᵀ) and augmenting it
//     itself (qp/solver.h, (b)).
//
// Constraints:
//   dynamics (n rows)   H_q v̇ − B u − J_Lᵀ λ_L − Σ_c J_cᵀ W_c β_c = −C(q, v)
//                       (H_q the mass matrix, C the bias forces, dynamics.h);
//   loops (r_L rows)    J_L v̇ = −J̇_L v;
//   no slip (eq. 24's second line, softened as §III-C does):
//     a contact the plan's mode holds ("planned"): all pointDim rows
//                       J_c v̇ + J̇_c v = η_c;
//     a contact in touch that the plan's mode does not hold ("unplanned",
//     e.g. a foot that lands before the impact window below, or one being
//     lifted as planned): its tangential rows J_t v̇ + J̇_t v = η_t, and its
//     normal row as the inequality J_n v̇ + J̇_n v ≥ 0 (it may leave, it may
//     not accelerate into the terrain). Complementarity (no force while
//     leaving) is not imposed, as in the paper's QP: the QP may plan a push
//     β > 0 on a point it lets accelerate away, which the contact cannot give;
//   torque limits       −τ_max ≤ u ≤ τ_max (Model::torque_limit; ±∞ if none);
//   forces              β ≥ 0.
// With no contact and no active torque limit, eliminating v̇ by the
// dynamics and the loop rows gives v̇ = a(x) + M(x) u with M the lower half
// of the constrained B(x), and the stationarity of J in u reads
//   u = u₀ − R⁻¹ M(x)ᵀ (S x̃)_v = u₀ − R⁻¹ B(x)ᵀ S x̃,
// the TVLQR input u₀ − K x̃ (K = R⁻¹ B(x₀)ᵀ S) up to B(x) − B(x₀) = O(|x̃|):
// the QP and the TVLQR inputs differ by O(|x̃|²) (tests/control).
//
// Which points enter the QP: every model contact that touches the terrain
// (gap ≤ contact_gap_tolerance) and is not separating (normal velocity ≤
// separation_velocity), planned or not (paper §III-C).
//
// Impact timing (which mode's S, x₀, u₀ are used). Let j be the plan's mode
// at t (Trajectory::modeAt) and call mode k an impact mode if it holds a
// contact that mode k − 1 does not (its "new" contacts).
//   early   t ≥ t_end(j) − impact_window_steps / control_rate, mode j + 1 is
//           an impact mode and one of its new contacts already touches: the
//           impact has happened early, so mode j + 1 is used, evaluated at
//           its start t_start(j + 1) (its S, post-impact x₀ and u₀), as the
//           paper does ("if an impact occurs early, within a few timesteps
//           of the planned impact, S is evaluated from the next mode"): after
//           the impact the state is a post-impact one, and measuring it
//           against the pre-impact plan would read the impact's velocity
//           change as a large velocity error and command large torques
//           against it;
//   late    mode j is an impact mode and none of its new contacts touches
//           yet: the impact is late, so mode j − 1 is kept, evaluated at its
//           end t_end(j − 1) (its S, pre-impact x₀ and u₀), until touchdown.
//           We chose this over switching on time because the post-impact
//           x₀(t) carries the velocity the impact will produce; before the
//           impact the robot cannot have it, so the post-impact S would
//           again see a large velocity error and fight it, while the
//           pre-impact end point steers the swinging contact to its planned
//           touchdown state. Lateness is not bounded here: the caller sees
//           ControlStep::timing and the plan time t_eval used;
//   on time otherwise: mode j at t.
// After the plan's end the controller tracks its final point (t_eval =
// T_end, S(T_end), x₀(T_end)).
//
// Failures. Bad arguments (a NaN or wrong-sized state, t before the plan, a
// plan of another robot, TVLQR solutions that failed or do not cover their
// mode, a control period longer than a mode of the plan) throw
// ArgumentError naming the argument. A QP that is not solved to optimality
// is a reported ControlStatus with the solver's message and no input (u is
// empty): it is never turned into a torque.
//
// A QpController is a per-run object (Model/Data style): it holds its own
// multibody::Data, QP workspace and the previous step's active set (the warm
// start), so one controller serves one simulation at a time; the model, the
// plan and the TVLQR solutions are shared, immutable and must outlive it.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "lqr/tvlqr.h"
#include "lqr/weights.h"
#include "multibody/data.h"
#include "multibody/linearization.h"
#include "multibody/model.h"
#include "multibody/terrain.h"
#include "qp/solver.h"
#include "trajectory/trajectory.h"

namespace dircon::control {

struct QpControllerOptions {
  double control_rate = 1000.0;   ///< Hz; the period must not exceed any mode of the plan
  int impact_window_steps = 5;    ///< "a few timesteps" of the early-impact rule (≥ 0)
  double mu = 1.0;                ///< friction coefficient of the polyhedron (≥ 0)
  int friction_directions = 4;    ///< N_d for spatial models (≥ 3); planar models use 2
  multibody::Terrain terrain = multibody::Terrain::flat();
  double contact_gap_tolerance = 1e-6;  ///< m: a point with gap ≤ this touches
  double separation_velocity = 1e-3;    ///< m/s: a touching point with v_n above this is leaving
  double slack_weight = 1e4;            ///< w_η of the no-slip slack
  /// ε_β on ‖β‖² (> 0 when contacts enter the QP). It shifts u off u₀ even
  /// at x̃ = 0, in proportion to ε_β (README: 1.9e-3 N·m on planar_biped).
  double force_regularization = 1e-8;
  bool warm_start = true;               ///< start each QP from the previous step's active set
  /// Solve in (u, β, η) with v̇, λ_L eliminated (the reduced form of the file
  /// comment); false: in all of z, in the augmented form. Same minimiser.
  bool eliminate_dynamics = true;
  qp::Settings qp;
};

/// The outcome of one control step. Only kOk carries an input.
enum class ControlStatus {
  kOk,
  kQpInfeasible,     ///< qp::Status::kInfeasible (e.g. the torque limits cannot hold the dynamics)
  kQpUnbounded,      ///< qp::Status::kUnbounded
  kQpMaxIterations,  ///< qp::Status::kMaxIterations
  kQpNonConvex,      ///< qp::Status::kNonConvex
  kQpInvalidInput,   ///< qp::Status::kInvalidInput (a bug here: the QP is built by this class)
  kQpNumericalError, ///< qp::Status::kNumericalError, and kNotRun
};
const char* toString(ControlStatus status);
/// The controller status of a solver status.
ControlStatus statusFromQp(qp::Status status);

enum class ImpactTiming { kOnTime, kEarly, kLate };
const char* toString(ImpactTiming timing);

struct ControlStep {
  ControlStatus status = ControlStatus::kQpNumericalError;
  std::string message;  ///< empty if ok(); else the QP status and the solver's message, with t
  bool ok() const { return status == ControlStatus::kOk; }

  Eigen::VectorXd u;  ///< m; EMPTY unless ok()
  // The QP's solution (empty unless ok()).
  Eigen::VectorXd vdot, lambda_loop, beta, eta;
  /// Forces of the contacts in the QP along the constraint axes (pointDim each, W_c β_c).
  Eigen::VectorXd contact_force;
  /// Model contact indices in the QP, and whether the plan's mode holds each.
  std::vector<int> contacts;
  std::vector<bool> planned;
  int plan_mode = 0;      ///< the mode whose S, x₀, u₀ were used
  double t_eval = 0.0;    ///< the plan time they were evaluated at
  ImpactTiming timing = ImpactTiming::kOnTime;
  Eigen::VectorXd x_err;  ///< x̃ = x − x₀(t_eval)
  Eigen::VectorXd u_lqr;  ///< the TVLQR input u₀ − K x̃ at the same point (for comparison)
  int qp_iterations = 0;
  bool warm_started = false;
};

class QpController {
 public:
  /// `lqr[j]` is the constrained TVLQR of plan mode j (lqr::solveConstrainedTvlqr),
  /// `weights` the weights it was solved with (R is used). Keeps references
  /// to model, plan and lqr. Throws ArgumentError for a plan of another
  /// robot, a wrong number of TVLQR solutions, a failed one (its status and
  /// message), one whose samples do not cover its mode or whose sizes
  /// differ, bad weights, invalid options, or a control period longer than
  /// the shortest mode of the plan.
  QpController(const multibody::Model& model, const trajectory::Trajectory& plan,
               const std::vector<lqr::TvlqrSolution>& lqr, const lqr::LqrWeights& weights,
               const QpControllerOptions& options = {});

  /// One control step at time t and state x = (q, v): builds and solves
  /// the QP of eq. (24). Throws ArgumentError for a wrong size or non-finite
  /// x, a non-finite t or t before the plan's start; a failed QP is
  /// returned as a non-ok step without input (and forgets the warm start).
  ControlStep step(double t, const Eigen::VectorXd& x);

  /// The QP of eq. (24) of the last step in all of z (valid after step(),
  /// also a failed one), and the one handed to the solver (reduced or augmented).
  const qp::Problem& lastProblem() const { return full_; }
  const qp::Problem& lastSolverProblem() const { return problem_; }
  /// Forgets the warm start.
  void reset() { warm_valid_ = false; }

  const QpControllerOptions& options() const { return options_; }
  /// The number of QP variables n + r_L + m + n_β + n_η (the full z) for a set of contacts
  /// in touch, `planned` of which the plan's mode holds.
  int numVariables(int contacts, int planned) const;

 private:
  struct Choice {
    int mode = 0;
    double t_eval = 0.0;
    ImpactTiming timing = ImpactTiming::kOnTime;
  };
  Choice chooseMode(double t, const std::vector<bool>& touching) const;
  /// scaled_ = full_ in z̃ = D⁻¹z (scale_ = diag D, scaleProblem() says which D).
  void scaleProblem();
  void formSolverProblem();
  void buildProblem(const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& Sx_v,
                    const Eigen::VectorXd& u0, const std::vector<int>& contacts, const std::vector<bool>& planned);

  const multibody::Model& model_;
  const trajectory::Trajectory& plan_;
  const std::vector<lqr::TvlqrSolution>& lqr_;
  QpControllerOptions options_;
  Eigen::VectorXd r_diag_;
  int nd_ = 2;                            ///< generators per contact
  Eigen::MatrixXd W_;                     ///< pointDim x N_d generators (axis components)
  multibody::ConstraintSet loop_set_;     ///< the model's loops only
  multibody::PinnedRows loop_rows_;       ///< their independent rows
  std::vector<std::vector<int>> mode_contacts_;  ///< model contact indices held by each plan mode
  std::vector<bool> impact_mode_;         ///< mode j holds a contact mode j − 1 does not

  // Per-run workspace.
  multibody::Data<double> data_;
  qp::Problem full_;     ///< eq. (24) in z = (v̇, u, λ_L, β, η)
  qp::Problem scaled_;   ///< full_ in the scaled variables z̃ = D⁻¹z
  Eigen::VectorXd scale_;  ///< diag D
  qp::Problem problem_;  ///< what the solver gets (reduced or augmented, in z̃)
  Eigen::PartialPivLU<Eigen::MatrixXd> lu_;  ///< of E_e = [H_q −J_Lᵀ; J_L 0]
  Eigen::VectorXd elim_a_;
  Eigen::MatrixXd elim_G_;    ///< (v̇, λ_L) = a + G (u, β, η)
  Eigen::MatrixXd A_hat_;     ///< the equality rows, normalised (augmented form)
  Eigen::VectorXd row_scale_; ///< 1 / their norms
  qp::Workspace qp_ws_;
  qp::ActiveSet warm_;
  bool warm_valid_ = false;
  std::vector<int> warm_contacts_;
  std::vector<bool> warm_planned_;
};

}  // namespace dircon::control
