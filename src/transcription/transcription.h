#pragma once
// Builds the trajectory NLP (paper eq. 9) for a sequence of contact modes
// (hybrid collocation, §III-A.2, eqs. 15-16), with DIRCON or one of the
// baseline transcriptions on the same code:
//
//   kDircon                  eq. (8) defect with λ̄, γ̄; φ = ψ = α = 0 at knots
//   kNaiveHermiteSimpson     eq. (6) defect; α = 0 at knots and collocation
//                            points, plus φ = ψ = 0 at knots (over-constrained,
//                            §III-A: the formulation the paper warns about)
//   kBackwardEuler           first-order implicit Euler with explicit forces,
//                            φ = 0 at the knots (as in contact-implicit methods)
//   kBaumgarteHermiteSimpson eq. (6) on the Baumgarte-stabilised ODE
//                            α + 2aψ + a²(φ − φ_target) = 0, no manifold
//                            constraints; φ_target from the constraint's
//                            definition (loops 0, contacts their surface; no
//                            a² term on tangential contact rows)
//
// Decision variables per mode (K knots): x_k (2n), u_k (m), λ_k (d) for every
// knot; λ̄_k and, for DIRCON, γ̄_k for every segment (d rows, or for DIRCON
// the r independent rows, ModeLayout::slack_rows); the tangential
// positions of the contacts (anchors) that first need one in this mode; and
// h, if the time step is free (the mode's duration is (K − 1) h, bounded by
// (K − 1) h_min and (K − 1) h_max). After mode j ≥ 1 come the impulse Λ of
// the jump into it, if that jump adds contacts.
//
// Anchors are keyed by contact: one variable per tangential axis of a
// contact's stance (the consecutive modes in which it stays active), shared
// by every mode of the stance, so a stance foot stays where it is across
// mode changes. Normal rows are held at the terrain's height under the
// contact at the stance's first nominal pose (or ModeSpec::surface_height);
// which row is the normal one comes from the terrain's normal there.
//
// Between modes j − 1 and j (hybrid_constraints.h): q⁺ = q⁻ (eq. 15), and
//   - the new active set adds contacts (impact): H(q⁻)(v⁺ − v⁻) = J_j(q⁻)ᵀΛ
//     (eq. 16), J_j v⁺ = 0 on the independent rows, Λ_n ≥ 0 (if unilateral)
//     and Λ in the contact's friction model of mode j; at x⁺ only the rows
//     of the new contacts that are independent of those already held are
//     imposed on φ (the others follow from q⁺ = q⁻ and the shared anchors);
//   - it only releases contacts (or keeps them): v⁺ = v⁻, no impulse, and
//     nothing of φ, ψ is imposed again at x⁺.
// Guards (TranscriptionOptions::inactive_contacts_above_terrain): every
// model contact inactive in a mode keeps a terrain gap ≥ 0 at the mode's
// knots, except at the jump knot where it touches down or lifts off.
//
// The Model must outlive the Transcription.
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "transcription/collocation_defect.h"
#include "transcription/friction.h"
#include "transcription/hybrid_constraints.h"
#include "transcription/manifold_constraints.h"
#include "nlp/problem.h"
#include "transcription/quadrature.h"

namespace dircon::transcription {

enum class Method { kDircon, kNaiveHermiteSimpson, kBackwardEuler, kBaumgarteHermiteSimpson };
std::string toString(Method method);
/// Parses "dircon", "naive_hs", "backward_euler", "baumgarte_hs"; throws ArgumentError.
Method parseMethod(const std::string& name);

struct ContactFriction {
  double mu = 1.0;
  FrictionModel model = FrictionModel::kCone;
  int facets = 4;  ///< N_d for kPolyhedral in 3D
};

/// A condition on the motion at a mode's first or last knot.
enum class Rest {
  kFree,    ///< none
  kAtRest,  ///< v = 0 (variable bounds); J v = 0 there is implied and not imposed
  /// v = 0 and v̇ = f̄(x, u, λ) = 0 (StaticEquilibrium, manifold_constraints.h):
  /// the knot's inputs and contact forces, inside their bounds and friction
  /// model, hold the robot still, so it can stay in that pose (statically
  /// stable). Replaces α = 0 at the knot, which it implies.
  kStatic,
};

/// One contact mode of the sequence.
struct ModeSpec {
  std::string name = "mode";
  std::vector<std::string> contacts;  ///< active contact names (model loops are always active)
  int num_knots = 10;                 ///< K >= 2
  double h = 0.05;                    ///< fixed time step, or initial guess if free
  bool free_time_step = false;
  double h_min = 1e-3, h_max = 0.2;   ///< bounds on a free time step
  /// Height of the surface each contact touches (its φ normal target). If a
  /// contact is absent: the terrain's height under it at the nominal pose of
  /// the first mode of its stance. Modes of one stance must agree.
  std::map<std::string, double> surface_height;
  /// Swing clearance: contact -> minimum terrain gap [m] at the mode's middle
  /// knot (K / 2); only for contacts inactive in the mode.
  std::map<std::string, double> clearance;
  /// Friction model per contact; contacts not listed have only λ_n >= 0.
  std::map<std::string, ContactFriction> friction;
  bool unilateral = true;  ///< bound λ_n >= 0 at knots (and λ̄ at collocation points)
  Rest start_rest = Rest::kFree;  ///< at the mode's first knot (e.g. starting at rest)
  Rest end_rest = Rest::kFree;    ///< at its last knot (e.g. ending statically stable)
  /// Configuration used to choose the independent constraint rows (constant
  /// rank over the mode is assumed, §II-A); contacts that touch down at the
  /// jump into the mode must touch their surface there (to 1e-6 m), else
  /// ArgumentError naming the mode and the contact. Empty: the robot's home pose
  /// (Model::q_home, the model file's `home:`). A configuration where the
  /// active set's Jacobian has lower rank than at the home pose, or rank 0
  /// for a non-empty set, is refused (ArgumentError naming the mode, its
  /// contacts and loops and the ranks): rows would silently drop out.
  Eigen::VectorXd q_nominal;
};

struct TranscriptionOptions {
  Method method = Method::kDircon;
  double baumgarte_rate = 10.0;  ///< a in α + 2aψ + a²φ (kBaumgarteHermiteSimpson)
  bool joint_limits = true;      ///< bound q by the model's joint limits
  bool torque_limits = true;     ///< bound u by the model's torque limits
  /// The ground: contact heights and normals, guards, clearance.
  multibody::Terrain terrain = multibody::Terrain::flat();
  /// In a sequence of two or more modes, keep every contact inactive in a mode
  /// at terrain gap ≥ 0 at its knots (a mode's nominal pose must not put one
  /// more than 1e-6 m below the terrain); a single mode has no such guards.
  bool inactive_contacts_above_terrain = true;
  /// Bound |v_i| by the model's joint speed limits (Model::velocity_limit, URDF
  /// <limit velocity>) at the knots, and, with collocation_guards, at the
  /// collocation points (MidpointVelocity).
  bool velocity_limits = true;
  /// At the collocation points of the Hermite–Simpson methods
  /// (collocation_guards.h): the joint limits (if joint_limits), the speed
  /// limits (if velocity_limits) and, in a sequence of two or more modes, the
  /// terrain gap ≥ 0 of every contact inactive in the mode, also in the
  /// segments that end in its touchdown or start at its lift-off.
  bool collocation_guards = true;
  /// If non-empty (2n), the state at the first knot of the first mode is
  /// fixed to it (e.g. another plan's state at a time: a halt from
  /// mid-swing). That knot then imposes only the position rows that define
  /// new contact anchors; its φ rows with fixed targets and ψ = J v would
  /// constrain fixed variables only (rows of zero gradient: Ipopt's equality
  /// Jacobian loses rank and its restoration fails). Instead the state is
  /// checked: every row of φ with a fixed target and every row of ψ of the
  /// first mode within 1e-6 (m, m/s), else ArgumentError naming the row.
  Eigen::VectorXd initial_state;
  /// DIRCON's collocation slack λ̄, γ̄ on the mode's independent rows only
  /// (ModeLayout::slack_rows = selected_rows; collocation_defect.h says why:
  /// the full J(q_c)ᵀ of a rank-deficient set has O(h⁴) singular values).
  /// false: all d rows, as before (identical where J has full row rank).
  bool slack_on_independent_rows = true;
};

/// What a row of φ (any of the d rows, selected or not) is held at, from
/// the constraint's definition, never from a reference pose: loops at 0; a
/// contact's normal row at its surface height; a contact's tangential row at
/// a free but constant position over the mode (no slip).
struct RowDefinition {
  bool tangential = false;
  double value = 0.0;  ///< the target of a non-tangential row
};

/// The decision variables of one mode, as global indices.
struct ModeLayout {
  int K = 0;
  int n = 0, m = 0, d = 0;
  std::vector<int> x, u, lambda;   ///< start of x_k, u_k, λ_k (k = 0..K-1)
  std::vector<int> lambda_c, gamma_c;  ///< start of λ̄_k, γ̄_k (k = 0..K-2; -1 if absent), numSlack() rows each
  /// The rows of φ that λ̄ and γ̄ hold (increasing): DIRCON's selected rows
  /// (TranscriptionOptions::slack_on_independent_rows), else all d.
  std::vector<int> slack_rows;
  int numSlack() const { return static_cast<int>(slack_rows.size()); }
  /// Global index of each anchor the mode's targets refer to (RowTarget::anchor
  /// indexes this list); shared with the other modes of a contact's stance.
  std::vector<int> anchor_vars;
  int num_anchors = 0;
  int h = -1;                      ///< index of a free h, or -1
  std::vector<int> selected_rows;  ///< independent rows of φ imposed at knots
  std::vector<RowTarget> targets;  ///< their targets
  std::vector<RowDefinition> rows;  ///< every row of φ (d), for the post-solve check
  Eigen::VectorXd lambda_lower;    ///< bounds of λ (d): 0 on unilateral normal rows, else −∞
  multibody::ConstraintSet set;
  /// Per-knot f̄ derivatives shared by the mode's dynamics terms (fast_jacobians.h).
  std::shared_ptr<KnotDynamicsCache> knot_cache;
};

/// The jump from mode `to` − 1 into mode `to` (eqs. 15-16).
struct JumpLayout {
  int to = 1;
  bool impact = false;  ///< mode `to` activates contacts inactive before it
  int impulse = -1;     ///< start of Λ (layout(to).d rows, as λ of mode `to`), or -1
  std::vector<std::string> new_contacts;  ///< contacts that touch down here
};

/// A solved (or guessed) trajectory of one mode, extracted from z.
struct ModeTrajectory {
  Eigen::VectorXd t;         ///< knot times, K (mode starts at 0)
  Eigen::MatrixXd x, u, lambda;  ///< 2n x K, m x K, d x K
  /// 2n x (K-1), d x (K-1), d x (K-1); λ̄, γ̄ scattered into all d rows
  /// (0 on rows outside ModeLayout::slack_rows).
  Eigen::MatrixXd x_c, lambda_c, gamma_c;
  double h = 0.0;
};

/// A cycle's periodicity (periodic.h, addPeriodicity): A z[vars] = 0 on
/// every row, kept for the post-solve check (manifold_check.h).
struct PeriodicityRows {
  Eigen::MatrixXd A;
  std::vector<int> vars;
  std::vector<std::string> row_names;  ///< per row of A, e.g. "q[left_knee]", "v[back]"
};

class Transcription {
 public:
  Transcription(const multibody::Model& model, std::vector<ModeSpec> modes, TranscriptionOptions options);

  nlp::Problem& problem() { return problem_; }
  const nlp::Problem& problem() const { return problem_; }
  const ModeLayout& layout(int mode) const;
  int numModes() const { return static_cast<int>(layouts_.size()); }
  /// Jump i joins modes i and i + 1 (i = 0 .. numModes() − 2).
  const JumpLayout& jump(int i) const;
  int numJumps() const { return static_cast<int>(jumps_.size()); }
  /// Λ of jump i from z (empty without impact).
  Eigen::VectorXd impulse(int i, const Eigen::VectorXd& z) const;
  const multibody::Model& model() const { return model_; }
  Method method() const { return options_.method; }

  /// Pins x_k (bounds lower = upper) and sets the initial guess.
  void fixState(int mode, int k, const Eigen::VectorXd& x);
  void fixInput(int mode, int k, const Eigen::VectorXd& u);
  void setStateGuess(int mode, int k, const Eigen::VectorXd& x);
  void setInputGuess(int mode, int k, const Eigen::VectorXd& u);
  void setForceGuess(int mode, int k, const Eigen::VectorXd& lambda);

  /// w ∫ uᵀ R u dt over every mode (paper §IV), by quadrature().
  void addEffortCost(const Eigen::VectorXd& R_diag, double weight = 1.0);
  /// w ∫ |v̇|² dt with v̇ = f̄(x_k, u_k, λ_k) at the knots and the spline's
  /// v̇_s(t_c) at the collocation points (paper §IV-A's smoothing term), by
  /// quadrature().
  void addAccelerationCost(double weight);
  /// A small w ∫ |λ|² dt over knot and collocation forces (λ_k, λ̄_k), by
  /// quadrature(): picks the least-norm force where J is rank-deficient and
  /// λ is otherwise not unique. Also w |Λ|² on each impulse.
  void addForceRegularization(double weight);
  /// Average forward speed over the whole sequence ≥ v_min [m/s]:
  /// q_c(end) − q_c(start) − v_min Σ_j (K_j − 1) h_j ≥ 0 for coordinate c
  /// (e.g. "base_x"); linear in the variables.
  void addAverageSpeedBound(const std::string& coordinate, double v_min);
  /// Total duration of the sequence in [t_min, t_max] [s]: Σ_j (K_j − 1) h_j,
  /// linear in the free time steps (fixed ones add a constant). Throws
  /// ArgumentError if t_min > t_max, a bound is NaN, or [t_min, t_max] misses
  /// the durations the time steps allow (Σ (K_j − 1) h_min,j .. h_max,j).
  void addDurationBound(double t_min, double t_max);
  /// Scales of the variables for IpoptOptions::variable_scaling (Ipopt then
  /// iterates on s_i z_i): `force` on the contact forces λ_k, λ̄_k and the
  /// impulses Λ, `input` on the inputs u_k, 1 on everything else. E.g.
  /// 1/(M g) and 1/(torque limit) put newtons and radians on one scale for
  /// the L-BFGS Hessian (biped3d: 3000 iterations without, 140 with; README).
  /// Throws ArgumentError unless both are positive and finite.
  Eigen::VectorXd variableScaling(double force, double input) const;
  /// The running-cost rule of this transcription (see Quadrature).
  Quadrature quadrature() const;

  /// Records the periodicity rows that addPeriodicity imposed (for the check).
  void setPeriodicity(PeriodicityRows rows) { periodicity_ = std::move(rows); }
  const std::optional<PeriodicityRows>& periodicity() const { return periodicity_; }

  const ModeSpec& modeSpec(int mode) const;
  const TranscriptionOptions& options() const { return options_; }

  ModeTrajectory extract(int mode, const Eigen::VectorXd& z) const;

 private:
  void buildMode(int j);
  /// buildMode's stages, in this order; ModeRows carries what the row choice
  /// hands on to the variables and terms.
  struct ModeRows;
  /// The independent rows at the nominal pose (rank checked) and every row's definition.
  void chooseRows(int j, ModeLayout& L, ModeRows& r);
  /// The target of mode j's normal row of contact c: its stance's surface height.
  double normalRowValue(int j, int c, const Eigen::Vector3d& p_W, double phi_nom, const std::string& where);
  /// The selected rows' targets and the anchors they refer to.
  void chooseTargets(int j, ModeLayout& L, ModeRows& r) const;
  /// What the first knot holds after the jump into mode j (all targets in mode 0).
  void chooseFirstKnotTargets(int j, const ModeLayout& L, ModeRows& r) const;
  /// x_k, u_k, λ_k with their bounds; sets L.lambda_lower.
  void addKnotVariables(int j, ModeLayout& L);
  /// λ̄_k, γ̄_k on ModeLayout::slack_rows.
  void addSlackVariables(int j, ModeLayout& L);
  /// The contact positions first needed in mode j; L.anchor_vars for all of them.
  void addAnchorVariables(int j, ModeLayout& L, const ModeRows& r);
  /// The defects, the manifold terms and static equilibrium at rest.
  void addModeTerms(int j, ModeLayout& L, const ModeRows& r);
  void addManifoldTerms(int j, const ModeLayout& L, const ModeRows& r);
  void buildJump(int j);
  /// Friction cones of mode j's contacts on the force vectors starting at `starts`.
  void addFrictionCones(int j, const std::vector<int>& starts, const std::string& what);
  void addGuards(int j);
  /// TranscriptionOptions::collocation_guards of mode j.
  void addCollocationGuards(int j);
  /// TranscriptionOptions::initial_state: checked on mode 0's manifold, then fixed.
  void checkAndFixInitialState();
  /// First mode of the stance of contact c (model index) containing mode j.
  int stanceStart(int j, int c) const;
  bool activeIn(int j, int c) const;
  /// "<mode name>." in a sequence of several modes, else "".
  std::string costPrefix(int j) const;
  std::vector<int> range(int start, int size) const;
  /// range(starts[k], size) followed by range(starts[k + 1], size).
  std::vector<int> knotPair(const std::vector<int>& starts, int k, int size) const;
  std::vector<int> segmentVars(const ModeLayout& L, int k, bool with_gamma) const;

  const multibody::Model& model_;
  std::vector<ModeSpec> modes_;
  TranscriptionOptions options_;
  nlp::Problem problem_;
  std::vector<ModeLayout> layouts_;
  std::vector<JumpLayout> jumps_;
  /// (stance start mode, contact, axis slot) -> global anchor index.
  std::map<std::tuple<int, int, int>, int> anchor_index_;
  /// (stance start mode, contact) -> normal target (surface height).
  std::map<std::pair<int, int>, double> stance_height_;
  std::optional<PeriodicityRows> periodicity_;
};

}  // namespace dircon::transcription
