#pragma once
// The QP feedback controller of the paper (§III-C, eq. 24): at every control
// step, one dense convex QP in the accelerations, inputs and contact forces
// whose cost is the time-varying LQR's (§III-B, eqs. 17–22) one-step HJB
// cost, solved with the Goldfarb–Idnani solver of src/qp.
//
// Decision variables z = (v̇, λ_L, u, β, η): accelerations, loop forces,
// inputs, friction-polyhedron coefficients, no-slip slack. Cost ũᵀRũ +
// 2 (S x̃)_vᵀ v̇ + w_η ‖η‖² + ε_β ‖β‖² (eq. 24 with the actual
// accelerations); constraints: the dynamics, the loops, no slip on the
// planned contacts (softened by η) and no penetration on unplanned ones in
// touch, torque limits, β ≥ 0. Impact timing: an early impact switches to
// the next mode's S at its start, a late one keeps the pre-impact mode's end
// point until touchdown. A QP not solved to optimality is a ControlStatus
// with no input. The full derivation (notation, scaling, the reduced and
// augmented forms, which points enter, the impact policy and why, the
// failures): src/control/README.md, "The QP in full".
//
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "lqr/hybrid_tvlqr.h"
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
  /// Track the plan translated horizontally (base_x, base_y) by the mean
  /// offset of the planned contacts in touch from where the plan has them
  /// at t_eval: a foot that landed off its planned spot is not an error the
  /// controller can remove, and measured in the plan's coordinates the
  /// offset reads as a tilt the QP then holds (README, "Through an impact").
  /// Floating-base models only (else ArgumentError).
  bool track_foothold_offset = false;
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
  Eigen::VectorXd x_err;  ///< x̃ = x − x₀(t_eval) (x₀ translated by foothold_offset)
  double cost_to_go = 0.0; ///< x̃ᵀ S x̃ with the S the QP used (plan_mode at t_eval)
  /// World horizontal (x, y) translation applied to x₀ (track_foothold_offset; else 0).
  Eigen::Vector2d foothold_offset = Eigen::Vector2d::Zero();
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

  /// The controller on a hybrid plan: `lqr` is the hybrid TVLQR of `plan`
  /// (lqr::solveHybridConstrainedTvlqr, the jump Riccati update at every
  /// transition), so each mode's S ends in the next mode's S⁻ and the
  /// early/late impact rule above switches between consistent cost-to-go
  /// matrices. Keeps a reference to lqr.modes. Throws ArgumentError for a
  /// failed hybrid solution (its status and message) and everything the
  /// per-mode constructor refuses.
  QpController(const multibody::Model& model, const trajectory::Trajectory& plan,
               const lqr::HybridTvlqrSolution& lqr, const lqr::LqrWeights& weights,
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
  /// x₀ translated by the mean horizontal offset of the planned contacts in
  /// touch (their positions p_W at x from step()); sets out.foothold_offset.
  Eigen::VectorXd shiftToFootholds(Eigen::VectorXd x0, const std::vector<Eigen::Vector3d>& p_W,
                                   ControlStep& out);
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
  multibody::Data<double> plan_data_;  ///< kinematics of x₀ (track_foothold_offset)
  int base_x_ = -1, base_y_ = -1;      ///< q indices of the world translations (-1: none)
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
