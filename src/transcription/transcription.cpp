#include "transcription/transcription.h"

#include <limits>
#include <set>
#include <sstream>

#include "common/error.h"
#include "transcription/collocation_guards.h"
#include "transcription/costs.h"

namespace dircon::transcription {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
/// How far [m] a contact that touches down at a jump may be from its surface
/// at the new mode's nominal pose.
constexpr double kTouchTolerance = 1e-6;

void validate(const multibody::Model& model, const ModeSpec& s) {
  const std::string where = "mode '" + s.name + "': ";
  if (s.num_knots < 2)
    throw ArgumentError(where + "num_knots must be >= 2, got " + std::to_string(s.num_knots));
  if (!(s.h > 0.0) || !std::isfinite(s.h)) throw ArgumentError(where + "h must be positive and finite");
  if (s.free_time_step && !(s.h_min > 0.0 && s.h_min <= s.h_max))
    throw ArgumentError(where + "need 0 < h_min <= h_max for a free time step");
  if (s.q_nominal.size() != 0 && s.q_nominal.size() != model.nq())
    throw ArgumentError(where + "q_nominal has size " + std::to_string(s.q_nominal.size()) + ", expected " +
                        std::to_string(model.nq()));
  if (!s.q_nominal.allFinite()) throw ArgumentError(where + "q_nominal is not finite");
  if (s.q_nominal.size() == 0 && model.q_home.size() != model.nq())
    throw ArgumentError(where + "no q_nominal given and the model has no home pose");
  auto active = [&](const std::string& c) {
    return std::find(s.contacts.begin(), s.contacts.end(), c) != s.contacts.end();
  };
  for (const auto& [c, f] : s.friction) {
    if (!active(c)) throw ArgumentError(where + "friction given for contact '" + c + "', which is not active");
    if (!(f.mu > 0.0)) throw ArgumentError(where + "friction coefficient of '" + c + "' must be positive");
    if (f.model == FrictionModel::kPolyhedral && f.facets < 3 && model.pointDim() == 3)
      throw ArgumentError(where + "polyhedral friction of '" + c + "' needs at least 3 facets");
  }
  for (const auto& [c, hgt] : s.surface_height) {
    if (!active(c)) throw ArgumentError(where + "surface_height given for '" + c + "', which is not active");
    if (!std::isfinite(hgt)) throw ArgumentError(where + "surface_height of '" + c + "' is not finite");
  }
  for (const auto& [c, gap] : s.clearance) {
    model.contactIndex(c);  // unknown name: ArgumentError
    if (active(c)) throw ArgumentError(where + "clearance given for '" + c + "', which is active in the mode");
    if (!std::isfinite(gap)) throw ArgumentError(where + "clearance of '" + c + "' is not finite");
    if (gap < 0) throw ArgumentError(where + "clearance of '" + c + "' is negative (a gap below the terrain)");
  }
}

/// The constraint-axis slot of a contact's normal row: the terrain's normal at
/// the contact must be the model's last constraint axis (world z), the axis
/// the friction models and the λ_n >= 0 bound take as normal.
int normalSlot(const multibody::Model& model, const multibody::Terrain& terrain, const Eigen::Vector3d& p_W,
               const std::string& where) {
  const Eigen::Vector3d n_W = terrain.normal(p_W.x(), p_W.y());
  const int slot = model.pointDim() - 1;
  if (!(std::abs(n_W(model.constraint_axes[slot]) - 1.0) < 1e-12))
    throw ArgumentError(where + ": the terrain normal (" + std::to_string(n_W.x()) + ", " + std::to_string(n_W.y()) +
                        ", " + std::to_string(n_W.z()) + ") is not the model's last constraint axis; contact rows "
                        "along other normals are not supported");
  return slot;
}

/// The pose a mode's rows are chosen and its guess is made at: q_nominal, by
/// default the robot's home pose.
const Eigen::VectorXd& nominalPose(const multibody::Model& model, const ModeSpec& s) {
  return s.q_nominal.size() ? s.q_nominal : model.q_home;
}

/// What knot k of a mode of K knots holds (ModeSpec::start_rest, end_rest).
Rest restAt(const ModeSpec& s, int K, int k) { return k == 0 ? s.start_rest : k == K - 1 ? s.end_rest : Rest::kFree; }

/// The error for a mode whose active set has lost rank at its nominal pose.
std::string rankDeficiency(const multibody::Model& model, const ModeSpec& s, int d, int rank, int rank_home) {
  std::ostringstream msg;
  msg << "mode '" << s.name << "' (contacts: [";
  for (size_t i = 0; i < s.contacts.size(); ++i) msg << (i ? ", " : "") << s.contacts[i];
  msg << "], loops: [";
  for (size_t i = 0; i < model.loops.size(); ++i) msg << (i ? ", " : "") << model.loops[i].name;
  msg << "]): the constraint Jacobian has rank " << rank << " of " << d << " rows at "
      << (s.q_nominal.size() ? "q_nominal" : "the home pose") << " (rank " << std::max(rank, rank_home)
      << " at the home pose); choosing rows there would silently drop manifold constraints. "
      << "Give a q_nominal where the active set has its full rank.";
  return msg.str();
}

}  // namespace

std::string toString(Method m) {
  switch (m) {
    case Method::kDircon: return "dircon";
    case Method::kNaiveHermiteSimpson: return "naive_hs";
    case Method::kBackwardEuler: return "backward_euler";
    case Method::kBaumgarteHermiteSimpson: return "baumgarte_hs";
  }
  return "unknown";
}

Method parseMethod(const std::string& s) {
  for (Method m : {Method::kDircon, Method::kNaiveHermiteSimpson, Method::kBackwardEuler,
                   Method::kBaumgarteHermiteSimpson})
    if (toString(m) == s) return m;
  throw ArgumentError("unknown transcription method '" + s +
                      "' (known: dircon, naive_hs, backward_euler, baumgarte_hs)");
}

Transcription::Transcription(const multibody::Model& model, std::vector<ModeSpec> modes,
                             TranscriptionOptions options)
    : model_(model), modes_(std::move(modes)), options_(options) {
  if (modes_.empty()) throw ArgumentError("Transcription: needs at least one mode");
  std::set<std::string> names;
  for (const auto& s : modes_) {
    validate(model_, s);
    if (!names.insert(s.name).second)
      throw ArgumentError("Transcription: mode name '" + s.name + "' is used twice; modes of a sequence need "
                          "distinct names");
  }
  for (int j = 0; j < static_cast<int>(modes_.size()); ++j) {
    buildMode(j);
    if (j > 0) buildJump(j);
    addGuards(j);
    addCollocationGuards(j);
  }
  if (options_.initial_state.size()) checkAndFixInitialState();
}

void Transcription::checkAndFixInitialState() {
  const Eigen::VectorXd& x = options_.initial_state;
  const std::string where = "TranscriptionOptions::initial_state";
  checkSize(where.c_str(), "initial_state", x.size(), model_.nx());
  checkFinite(where.c_str(), "initial_state", x);
  const ModeLayout& L = layouts_.front();
  multibody::Data<double> data(model_);
  multibody::forwardKinematics(model_, data, x.head(model_.nq()));
  Eigen::VectorXd phi;
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model_, data, L.set, &phi, &J, nullptr);
  const Eigen::VectorXd psi = J * x.tail(model_.nv());
  for (int row = 0; row < L.d; ++row) {
    const double off = L.rows[row].tangential ? 0.0 : phi(row) - L.rows[row].value;
    if (!(std::abs(off) <= kTouchTolerance) || !(std::abs(psi(row)) <= kTouchTolerance))
      throw ArgumentError(where + ": the state is off the manifold of mode '" + modes_.front().name + "' at row " +
                          std::to_string(row) + " (phi off its target by " + std::to_string(off) + " m, J v = " +
                          std::to_string(psi(row)) + " m/s; tolerance 1e-6): a state from another plan must lie "
                          "on this mode's constraints (take it at a knot)");
  }
  fixState(0, 0, x);
}

std::string Transcription::costPrefix(int j) const { return modes_.size() > 1 ? modes_[j].name + "." : ""; }

bool Transcription::activeIn(int j, int c) const {
  if (j < 0 || j >= static_cast<int>(modes_.size())) return false;
  const auto& cs = modes_[j].contacts;
  return std::find(cs.begin(), cs.end(), model_.contacts[c].name) != cs.end();
}

int Transcription::stanceStart(int j, int c) const {
  while (activeIn(j - 1, c)) --j;
  return j;
}

const JumpLayout& Transcription::jump(int i) const {
  if (i < 0 || i >= numJumps())
    throw ArgumentError("Transcription: jump index " + std::to_string(i) + " out of range");
  return jumps_[i];
}

Eigen::VectorXd Transcription::impulse(int i, const Eigen::VectorXd& z) const {
  const JumpLayout& J = jump(i);
  checkSize("Transcription::impulse", "z", z.size(), problem_.numVariables());
  if (J.impulse < 0) return {};
  return z.segment(J.impulse, layouts_[J.to].d);
}

const ModeLayout& Transcription::layout(int mode) const {
  if (mode < 0 || mode >= numModes())
    throw ArgumentError("Transcription: mode index " + std::to_string(mode) + " out of range");
  return layouts_[mode];
}

std::vector<int> Transcription::range(int start, int size) const {
  std::vector<int> r(size);
  for (int i = 0; i < size; ++i) r[i] = start + i;
  return r;
}

std::vector<int> Transcription::knotPair(const std::vector<int>& starts, int k, int size) const {
  std::vector<int> v = range(starts[k], size);
  const auto v1 = range(starts[k + 1], size);
  v.insert(v.end(), v1.begin(), v1.end());
  return v;
}

std::vector<int> Transcription::segmentVars(const ModeLayout& L, int k, bool with_gamma) const {
  std::vector<int> v = knotPair(L.x, k, 2 * L.n + L.m + L.d);  // (x, u, λ) of knots k and k + 1
  if (L.lambda_c[k] >= 0) {
    const auto lc = range(L.lambda_c[k], L.numSlack());
    v.insert(v.end(), lc.begin(), lc.end());
  }
  if (with_gamma && L.gamma_c[k] >= 0) {
    const auto gc = range(L.gamma_c[k], L.numSlack());
    v.insert(v.end(), gc.begin(), gc.end());
  }
  if (L.h >= 0) v.push_back(L.h);
  return v;
}

/// What choosing a mode's rows (buildMode's first stages) hands its variables and terms.
struct Transcription::ModeRows {
  Eigen::VectorXd phi_nom;  ///< φ at the nominal pose
  Eigen::MatrixXd J_nom;    ///< its Jacobian
  /// The mode's anchors, one per (stance, contact, tangential axis), and their initial guesses.
  std::vector<std::tuple<int, int, int>> anchor_keys;
  std::vector<double> anchor_guess;
  std::vector<RowTarget> first_targets;  ///< what the mode's first knot holds
  bool impact = false;                   ///< the jump into the mode activates a contact
};

void Transcription::buildMode(int j) {
  const ModeSpec& s = modes_[j];
  ModeLayout L;
  L.set = multibody::makeConstraintSet(model_, s.contacts);
  L.K = s.num_knots;
  L.n = model_.nv();
  L.m = model_.nu();
  L.d = multibody::constraintRows(model_, L.set);
  ModeRows r;
  chooseRows(j, L, r);
  chooseTargets(j, L, r);
  chooseFirstKnotTargets(j, L, r);
  addKnotVariables(j, L);
  addSlackVariables(j, L);
  addAnchorVariables(j, L, r);
  if (s.free_time_step) {
    L.h = problem_.addVariables(costPrefix(j) + "h", 1, Eigen::VectorXd::Constant(1, s.h_min),
                                Eigen::VectorXd::Constant(1, s.h_max), Eigen::VectorXd::Constant(1, s.h))
              .start;
  }
  addModeTerms(j, L, r);
  layouts_.push_back(L);
  // Friction cones on the knot forces.
  addFrictionCones(j, L.lambda, "");
}

void Transcription::chooseRows(int j, ModeLayout& L, ModeRows& r) {
  const ModeSpec& s = modes_[j];
  // The rows are chosen at q_nominal, by default the robot's home pose.
  const Eigen::VectorXd& q_nom = nominalPose(model_, s);

  // Which rows of φ are independent at the nominal configuration, and what each is held at.
  multibody::Data<double> data(model_);
  auto rankAt = [&](const Eigen::VectorXd& q, std::vector<int>& rows) {
    multibody::forwardKinematics(model_, data, q);
    multibody::constraintKinematics<double>(model_, data, L.set, &r.phi_nom, &r.J_nom, nullptr);
    return multibody::independentRows(r.J_nom, rows);  // the same choice as the constrained dynamics
  };
  std::vector<int> home_rows;
  const int rank_home = s.q_nominal.size() ? rankAt(model_.q_home, home_rows) : -1;
  const int rank = rankAt(q_nom, L.selected_rows);
  if (L.d > 0 && (rank == 0 || rank < rank_home))  // rank_home −1: q_nom is the home pose
    throw ArgumentError(rankDeficiency(model_, s, L.d, rank, rank_home));
  const int loop_rows = multibody::constraintRows(model_, multibody::ConstraintSet{{}, true});
  const int pd = model_.pointDim();
  // Every row's definition: loops at 0, a contact's normal at its surface (the
  // terrain under it at its stance's first nominal pose, or surface_height),
  // its tangential rows free but constant over its stance. `data` is at q_nom.
  L.rows.resize(L.d);
  for (int row = loop_rows; row < L.d; ++row) {
    const int c = L.set.contacts[(row - loop_rows) / pd];
    const int slot = (row - loop_rows) % pd;
    const std::string& name = model_.contacts[c].name;
    const Eigen::Vector3d p_W = multibody::pointPosition(data, model_.contacts[c]);
    const std::string where = "mode '" + s.name + "', contact '" + name + "'";
    if (slot != normalSlot(model_, options_.terrain, p_W, where)) {
      L.rows[row].tangential = true;
      continue;
    }
    L.rows[row].value = normalRowValue(j, c, p_W, r.phi_nom(row), where);
  }
}

double Transcription::normalRowValue(int j, int c, const Eigen::Vector3d& p_W, double phi_nom,
                                     const std::string& where) {
  const ModeSpec& s = modes_[j];
  auto it = s.surface_height.find(model_.contacts[c].name);
  const auto key = std::make_pair(stanceStart(j, c), c);
  auto known = stance_height_.find(key);
  if (known != stance_height_.end()) {
    if (it != s.surface_height.end() && it->second != known->second)
      throw ArgumentError(where + ": surface_height " + std::to_string(it->second) + " differs from " +
                          std::to_string(known->second) + " of the same stance in mode '" +
                          modes_[key.first].name + "'");
    return known->second;
  }
  const double value = it == s.surface_height.end() ? options_.terrain.height(p_W.x(), p_W.y()) : it->second;
  stance_height_[key] = value;
  // A touchdown: the rows are chosen and the guess is made at the nominal
  // pose, so the new contact must touch its surface there.
  const double off = phi_nom - value;
  if (j > 0 && !(std::abs(off) <= kTouchTolerance))
    throw ArgumentError(where + ": touches down at the jump into this mode, but its nominal pose (" +
                        (s.q_nominal.size() ? "q_nominal" : "the home pose") + ") puts it " +
                        std::to_string(std::abs(off)) + " m " + (off > 0 ? "above" : "below") +
                        " its surface (height " + std::to_string(value) + ", " + options_.terrain.describe() +
                        "); give the mode a q_nominal where its contacts touch the terrain");
  return value;
}

void Transcription::chooseTargets(int j, ModeLayout& L, ModeRows& r) const {
  const int loop_rows = multibody::constraintRows(model_, multibody::ConstraintSet{{}, true});
  const int pd = model_.pointDim();
  // Anchors: one per (stance, contact, tangential axis), shared over the stance.
  for (int row : L.selected_rows) {
    RowTarget t;
    t.row = row;
    t.value = L.rows[row].value;
    if (L.rows[row].tangential) {
      t.free_position = true;
      // A free variable of the stance (DIRCON, naive HS, backward Euler, which
      // impose φ); Baumgarte only stabilises ψ on this row.
      if (options_.method != Method::kBaumgarteHermiteSimpson) {
        const int c = L.set.contacts[(row - loop_rows) / pd];
        const auto key = std::make_tuple(stanceStart(j, c), c, (row - loop_rows) % pd);
        auto it = std::find(r.anchor_keys.begin(), r.anchor_keys.end(), key);
        t.anchor = static_cast<int>(it - r.anchor_keys.begin());
        if (it == r.anchor_keys.end()) {
          r.anchor_keys.push_back(key);
          r.anchor_guess.push_back(r.phi_nom(row));
        }
      }
      t.value = r.phi_nom(row);  // the anchor's initial guess
    }
    L.targets.push_back(t);
  }
  L.num_anchors = static_cast<int>(r.anchor_keys.size());
}

void Transcription::chooseFirstKnotTargets(int j, const ModeLayout& L, ModeRows& r) const {
  // After a jump, the first knot holds only what q⁺ = q⁻ does not already
  // give: the rows held at x⁻ are the previous mode's selected rows (and
  // loops) of contacts still active, with their shared anchors. Of the
  // others, a row whose anchor is new in this mode is always held (it
  // defines the anchor; without it the contact could slide to the anchor by
  // the next knot: a flat foot's corner row left out as dependent in the
  // previous mode), and the remaining rows only where they are independent
  // of the held ones.
  r.first_targets = L.targets;
  r.impact = j > 0 && [&] {
    for (int c : L.set.contacts)
      if (!activeIn(j - 1, c)) return true;
    return false;
  }();
  if (j == 0) return;
  const int loop_rows = multibody::constraintRows(model_, multibody::ConstraintSet{{}, true});
  const int pd = model_.pointDim();
  const ModeLayout& A = layouts_[j - 1];
  std::vector<int> held, candidates, candidate_targets;
  for (int row : A.selected_rows) {
    if (row < loop_rows) {
      held.push_back(row);
      continue;
    }
    const int c = A.set.contacts[(row - loop_rows) / pd];
    const auto it = std::find(L.set.contacts.begin(), L.set.contacts.end(), c);
    if (it != L.set.contacts.end())
      held.push_back(loop_rows + static_cast<int>(it - L.set.contacts.begin()) * pd + (row - loop_rows) % pd);
  }
  r.first_targets.clear();
  for (int i = 0; i < static_cast<int>(L.targets.size()); ++i) {
    const RowTarget& t = L.targets[i];
    if (std::find(held.begin(), held.end(), t.row) != held.end()) continue;
    if (t.anchor >= 0 && !anchor_index_.count(r.anchor_keys[t.anchor])) {
      r.first_targets.push_back(t);
      continue;
    }
    candidates.push_back(t.row);
    candidate_targets.push_back(i);
  }
  for (int i : multibody::independentRowsBeyond(r.J_nom, held, candidates))
    r.first_targets.push_back(L.targets[candidate_targets[i]]);
  std::sort(r.first_targets.begin(), r.first_targets.end(),
            [](const RowTarget& a, const RowTarget& b) { return a.row < b.row; });
}

void Transcription::addKnotVariables(int j, ModeLayout& L) {
  const ModeSpec& s = modes_[j];
  const std::string prefix = costPrefix(j);
  // Variables: per knot x_k, u_k, λ_k contiguously.
  const int n = L.n, m = L.m, d = L.d;
  Eigen::VectorXd q_lo = options_.joint_limits ? model_.q_lower : Eigen::VectorXd::Constant(n, -kInf);
  Eigen::VectorXd q_hi = options_.joint_limits ? model_.q_upper : Eigen::VectorXd::Constant(n, kInf);
  Eigen::VectorXd x_lo(2 * n), x_hi(2 * n), x0(2 * n);
  const Eigen::VectorXd v_lim = options_.velocity_limits ? model_.velocity_limit : Eigen::VectorXd::Constant(n, kInf);
  x_lo << q_lo, -v_lim;
  x_hi << q_hi, v_lim;
  x0 << nominalPose(model_, s).cwiseMax(q_lo).cwiseMin(q_hi), Eigen::VectorXd::Zero(n);
  const Eigen::VectorXd u_lim =
      options_.torque_limits ? model_.torque_limit : Eigen::VectorXd::Constant(m, kInf);
  Eigen::VectorXd l_lo = Eigen::VectorXd::Constant(d, -kInf);
  if (s.unilateral) {
    for (int c = 0; c < static_cast<int>(L.set.contacts.size()); ++c) {
      const int off = multibody::contactRowOffset(model_, L.set, c);
      l_lo(off + model_.pointDim() - 1) = 0.0;  // normal (z) component
    }
  }
  const Eigen::VectorXd l_hi = Eigen::VectorXd::Constant(d, kInf);
  for (int k = 0; k < L.K; ++k) {
    const std::string kk = "[" + std::to_string(k) + "]";
    Eigen::VectorXd xk_lo = x_lo, xk_hi = x_hi;
    if (restAt(s, L.K, k) != Rest::kFree) xk_lo.tail(n).setZero(), xk_hi.tail(n).setZero();  // v = 0
    L.x.push_back(problem_.addVariables(prefix + "x" + kk, 2 * n, xk_lo, xk_hi, x0).start);
    L.u.push_back(problem_.addVariables(prefix + "u" + kk, m, -u_lim, u_lim, Eigen::VectorXd::Zero(m)).start);
    L.lambda.push_back(
        problem_.addVariables(prefix + "lambda" + kk, d, l_lo, l_hi, l_lo.cwiseMax(0.0).cwiseMin(0.0)).start);
  }
  L.lambda_lower = l_lo;
}

void Transcription::addSlackVariables(int j, ModeLayout& L) {
  const Method method = options_.method;
  const bool hs = method != Method::kBackwardEuler;
  const std::string prefix = costPrefix(j);
  // DIRCON's λ̄, γ̄ on the independent rows only (collocation_defect.h);
  // the baselines pin all d rows of λ̄ by their midpoint acceleration.
  if (method == Method::kDircon && options_.slack_on_independent_rows) {
    L.slack_rows = L.selected_rows;
  } else {
    for (int i = 0; i < L.d; ++i) L.slack_rows.push_back(i);
  }
  const int ds = L.numSlack();
  Eigen::VectorXd lc_lo(ds);
  for (int i = 0; i < ds; ++i) lc_lo(i) = L.lambda_lower(L.slack_rows[i]);
  for (int k = 0; k + 1 < L.K; ++k) {
    const std::string kk = "[" + std::to_string(k) + "]";
    L.lambda_c.push_back(hs ? problem_.addVariables(prefix + "lambda_c" + kk, ds, lc_lo,
                                                        Eigen::VectorXd::Constant(ds, kInf), Eigen::VectorXd::Zero(ds))
                                  .start
                            : -1);
    L.gamma_c.push_back(method == Method::kDircon ? problem_.addVariables(prefix + "gamma_c" + kk, ds).start : -1);
  }
}

void Transcription::addAnchorVariables(int j, ModeLayout& L, const ModeRows& r) {
  std::vector<int> fresh_anchors;  // anchors first needed in this mode
  for (int i = 0; i < L.num_anchors; ++i)
    if (!anchor_index_.count(r.anchor_keys[i])) fresh_anchors.push_back(i);
  if (!fresh_anchors.empty()) {
    const int na = static_cast<int>(fresh_anchors.size());
    Eigen::VectorXd a0(na), a_lo = Eigen::VectorXd::Constant(na, -kInf), a_hi = Eigen::VectorXd::Constant(na, kInf);
    for (int i = 0; i < na; ++i) {
      a0(i) = r.anchor_guess[fresh_anchors[i]];
      // On a step, a contact stays on the side (ground or top) it starts on:
      // its normal target is that side's height.
      const auto& terrain = options_.terrain;
      if (terrain.kind == multibody::Terrain::Kind::kStep &&
          model_.constraint_axes[std::get<2>(r.anchor_keys[fresh_anchors[i]])] == 0)
        (a0(i) >= terrain.step_x ? a_lo(i) : a_hi(i)) = terrain.step_x;
    }
    const int start = problem_.addVariables(costPrefix(j) + "contact_position", na, a_lo, a_hi, a0).start;
    for (int i = 0; i < na; ++i) anchor_index_[r.anchor_keys[fresh_anchors[i]]] = start + i;
  }
  for (const auto& key : r.anchor_keys) L.anchor_vars.push_back(anchor_index_.at(key));
}

void Transcription::addModeTerms(int j, ModeLayout& L, const ModeRows& r) {
  const ModeSpec& s = modes_[j];
  const Method method = options_.method;
  const std::string prefix = costPrefix(j);
  // Terms, created once per mode and bound at every knot / segment.
  const DefectKind kind = method == Method::kDircon          ? DefectKind::kDircon
                          : method == Method::kBackwardEuler ? DefectKind::kBackwardEuler
                                                             : DefectKind::kHermiteSimpson;
  L.knot_cache = std::make_shared<KnotDynamicsCache>(L.K + 2, 2 * L.n);
  auto defect = std::make_shared<CollocationDefect>(model_, L.set, kind, s.free_time_step, s.h, L.knot_cache,
                                                    kind == DefectKind::kDircon ? L.slack_rows : std::vector<int>{});
  for (int k = 0; k + 1 < L.K; ++k)
    problem_.addEquality(defect, segmentVars(L, k, true), prefix + defect->name() + "[" + std::to_string(k) + "]");
  if (!L.selected_rows.empty()) addManifoldTerms(j, L, r);
  for (int k : {0, L.K - 1}) {
    if (restAt(s, L.K, k) != Rest::kStatic) continue;
    auto still = std::make_shared<StaticEquilibrium>(model_, L.set);
    problem_.addEquality(still, range(L.x[k], 2 * L.n + L.m + L.d),
                         prefix + still->name() + "[" + std::to_string(k) + "]");
  }
}

void Transcription::addManifoldTerms(int j, const ModeLayout& L, const ModeRows& r) {
  const ModeSpec& s = modes_[j];
  const Method method = options_.method;
  const std::string prefix = costPrefix(j);
  const int n = L.n, m = L.m, d = L.d;
  auto withAnchors = [&](std::vector<int> v) {
    v.insert(v.end(), L.anchor_vars.begin(), L.anchor_vars.end());
    return v;
  };
  const bool pos = method != Method::kBaumgarteHermiteSimpson;
  const bool vel = method == Method::kDircon || method == Method::kNaiveHermiteSimpson;
  const bool acc = method != Method::kBackwardEuler;
  auto position = std::make_shared<PositionConstraint>(model_, L.set, L.targets, L.num_anchors);
  auto position_first = j == 0 ? position
                               : std::make_shared<PositionConstraint>(model_, L.set, r.first_targets, L.num_anchors);
  auto velocity = std::make_shared<VelocityConstraint>(model_, L.set, L.selected_rows, L.knot_cache);
  const double a = method == Method::kBaumgarteHermiteSimpson ? options_.baumgarte_rate : 0.0;
  auto accel = std::make_shared<AccelerationConstraint>(model_, L.set, L.targets, a, L.knot_cache);
  // A fixed initial state (TranscriptionOptions::initial_state): only the rows defining anchors.
  const bool fixed_start = j == 0 && options_.initial_state.size() > 0;
  if (fixed_start) {
    std::vector<RowTarget> anchored;
    for (const RowTarget& t : L.targets)
      if (t.anchor >= 0) anchored.push_back(t);
    position_first = std::make_shared<PositionConstraint>(model_, L.set, anchored, L.num_anchors);
  }
  for (int k = 0; k < L.K; ++k) {
    const std::string kk = "[" + std::to_string(k) + "]";
    const Rest rest = restAt(s, L.K, k);
    const auto& pos_k = k == 0 ? position_first : position;
    if (pos && pos_k->rows() > 0)
      problem_.addEquality(pos_k, withAnchors(range(L.x[k], n)), prefix + position->name() + kk);
    // After a jump without impact, v⁺ = v⁻ and ψ(x⁺) = 0 follows from ψ(x⁻) = 0;
    // at rest, v = 0 gives ψ = 0, and static equilibrium (below) gives α = 0;
    // a fixed initial state is checked instead (checkAndFixInitialState).
    if (vel && (k > 0 || j == 0 || r.impact) && rest == Rest::kFree && !(k == 0 && fixed_start))
      problem_.addEquality(velocity, range(L.x[k], 2 * n), prefix + velocity->name() + kk);
    if (acc && rest != Rest::kStatic)
      problem_.addEquality(accel, range(L.x[k], 2 * n + m + d), prefix + accel->name() + kk);
  }
  if (method == Method::kNaiveHermiteSimpson || method == Method::kBaumgarteHermiteSimpson) {
    auto mid = std::make_shared<MidpointAcceleration>(model_, L.set, L.targets, a, s.free_time_step, s.h,
                                                      L.knot_cache);
    for (int k = 0; k + 1 < L.K; ++k)
      problem_.addEquality(mid, segmentVars(L, k, false), prefix + mid->name() + "[" + std::to_string(k) + "]");
  }
}

void Transcription::addFrictionCones(int j, const std::vector<int>& starts, const std::string& what) {
  const ModeLayout& L = layouts_[j];
  const ModeSpec& s = modes_[j];
  const std::string prefix = modes_.size() > 1 ? s.name + "." : "";
  for (int c = 0; c < static_cast<int>(L.set.contacts.size()); ++c) {
    const std::string& name = model_.contacts[L.set.contacts[c]].name;
    auto it = s.friction.find(name);
    if (it == s.friction.end() || it->second.model == FrictionModel::kNone) continue;
    const int dim = model_.pointDim();
    auto cone = std::make_shared<FrictionCone>(dim, it->second.mu, it->second.model, it->second.facets);
    const int off = multibody::contactRowOffset(model_, L.set, c);
    for (int k = 0; k < static_cast<int>(starts.size()); ++k) {
      problem_.addConstraint(cone, range(starts[k] + off, dim), Eigen::VectorXd::Zero(cone->rows()),
                             Eigen::VectorXd::Constant(cone->rows(), kInf),
                             prefix + what + cone->name() + "[" + name + "][" + std::to_string(k) + "]");
    }
  }
}

void Transcription::buildJump(int j) {
  const ModeLayout& A = layouts_[j - 1];
  const ModeLayout& L = layouts_[j];
  const ModeSpec& s = modes_[j];
  const int n = L.n;
  JumpLayout jl;
  jl.to = j;
  for (int c : L.set.contacts)
    if (!activeIn(j - 1, c)) jl.new_contacts.push_back(model_.contacts[c].name);
  jl.impact = !jl.new_contacts.empty();
  const std::string label = "jump[" + modes_[j - 1].name + "->" + s.name + "]";
  const int x_minus = A.x[A.K - 1], x_plus = L.x[0];
  // Eq. (15): q⁺ = q⁻; without impact also v⁺ = v⁻.
  const int cont = jl.impact ? n : 2 * n;
  Eigen::MatrixXd I2(cont, 2 * cont);
  I2 << Eigen::MatrixXd::Identity(cont, cont), -Eigen::MatrixXd::Identity(cont, cont);
  auto continuity = std::make_shared<LinearTerm>(I2, jl.impact ? "jump_position" : "jump_state");
  std::vector<int> cv = range(x_plus, cont);
  const auto cm = range(x_minus, cont);
  cv.insert(cv.end(), cm.begin(), cm.end());
  problem_.addEquality(continuity, cv, label + "." + continuity->name());
  if (jl.impact) {
    // Eq. (16) with the impulse of every constraint of mode j.
    const Eigen::VectorXd l_hi = Eigen::VectorXd::Constant(L.d, kInf);
    jl.impulse = problem_.addVariables(s.name + ".impulse", L.d, L.lambda_lower, l_hi, Eigen::VectorXd::Zero(L.d)).start;
    auto map = std::make_shared<ImpactMap>(model_, L.set);
    std::vector<int> v = range(x_minus, 2 * n);
    const auto vp = range(x_plus + n, n), lam = range(jl.impulse, L.d);
    v.insert(v.end(), vp.begin(), vp.end());
    v.insert(v.end(), lam.begin(), lam.end());
    problem_.addEquality(map, v, label + "." + map->name());
    addFrictionCones(j, {jl.impulse}, "impulse_");
    const Method method = options_.method;
    // DIRCON and naive HS impose J v⁺ = 0 at the mode's first knot already.
    if (method == Method::kBackwardEuler || method == Method::kBaumgarteHermiteSimpson) {
      auto velocity = std::make_shared<VelocityConstraint>(model_, L.set, L.selected_rows);
      problem_.addEquality(velocity, range(x_plus, 2 * n), label + "." + velocity->name());
    }
    // Baumgarte holds no φ at the knots: the new contacts touch the terrain here.
    if (method == Method::kBaumgarteHermiteSimpson) {
      std::vector<int> fresh;
      for (const auto& c : jl.new_contacts) fresh.push_back(model_.contactIndex(c));
      auto touch = std::make_shared<TerrainGap>(model_, fresh, options_.terrain);
      problem_.addEquality(touch, range(x_plus, n), label + ".touchdown_" + touch->name());
    }
  }
  jumps_.push_back(jl);
}

void Transcription::addGuards(int j) {
  const ModeLayout& L = layouts_[j];
  const ModeSpec& s = modes_[j];
  const std::string prefix = modes_.size() > 1 ? s.name + "." : "";
  const Eigen::VectorXd q_nom = s.q_nominal.size() ? s.q_nominal : model_.q_home;
  multibody::Data<double> data(model_);
  multibody::forwardKinematics(model_, data, q_nom);
  std::map<std::vector<int>, std::shared_ptr<TerrainGap>> terms;
  auto bind = [&](const std::vector<int>& contacts, int k, double lower, const std::string& what) {
    if (contacts.empty()) return;
    auto& term = terms[contacts];
    if (!term) term = std::make_shared<TerrainGap>(model_, contacts, options_.terrain);
    problem_.addConstraint(term, range(L.x[k], L.n), Eigen::VectorXd::Constant(term->rows(), lower),
                           Eigen::VectorXd::Constant(term->rows(), kInf),
                           prefix + what + "[" + std::to_string(k) + "]");
  };
  const int mid = L.K / 2;
  // A single mode keeps its problem as it was before mode sequences (a
  // robot's contact points need not be above any ground there).
  const bool guards = options_.inactive_contacts_above_terrain && modes_.size() > 1;
  for (int k = 0; k < L.K && guards; ++k) {
    std::vector<int> above;
    for (int c = 0; c < static_cast<int>(model_.contacts.size()); ++c) {
      if (activeIn(j, c)) continue;
      const std::string& name = model_.contacts[c].name;
      if (k == 0) {
        const double gap = options_.terrain.gap<double>(multibody::pointPosition(data, model_.contacts[c]));
        if (gap < -1e-6)
          throw ArgumentError("mode '" + s.name + "': contact '" + name + "', inactive in the mode, is " +
                              std::to_string(-gap) + " m below the terrain (" + options_.terrain.describe() +
                              ") at the mode's nominal pose (" + (s.q_nominal.size() ? "q_nominal" : "home pose") +
                              ")");
      }
      if ((k == 0 && activeIn(j - 1, c)) || (k == L.K - 1 && activeIn(j + 1, c))) continue;  // lift-off, touchdown
      if (k == mid && s.clearance.count(name)) continue;
      above.push_back(c);
    }
    bind(above, k, 0.0, "terrain_gap");
  }
  for (const auto& [name, gap] : s.clearance) bind({model_.contactIndex(name)}, mid, gap, "clearance_" + name);
  // On a step: each contact whose stance starts here stands on its side of
  // the riser (the side of its nominal position, whose height its normal row
  // holds). Contacts with an x anchor have that as the anchor's bound
  // (buildMode); the others (a flat foot's heel) get RiserSide at knot 0.
  if (options_.terrain.kind != multibody::Terrain::Kind::kStep || L.d == 0) return;
  const int loop_rows = multibody::constraintRows(model_, multibody::ConstraintSet{{}, true});
  const int pd = model_.pointDim();
  std::vector<int> contacts;
  std::vector<double> sides;
  for (int c : L.set.contacts) {
    if (stanceStart(j, c) != j) continue;
    bool anchored = false;
    for (const RowTarget& t : L.targets)
      if (t.anchor >= 0 && L.set.contacts[(t.row - loop_rows) / pd] == c &&
          model_.constraint_axes[(t.row - loop_rows) % pd] == 0)
        anchored = true;
    if (anchored) continue;
    contacts.push_back(c);
    sides.push_back(multibody::pointPosition(data, model_.contacts[c]).x() >= options_.terrain.step_x ? 1.0 : -1.0);
  }
  if (contacts.empty()) return;
  auto side = std::make_shared<RiserSide>(model_, contacts, sides, options_.terrain.step_x);
  problem_.addConstraint(side, range(L.x[0], L.n), Eigen::VectorXd::Zero(side->rows()),
                         Eigen::VectorXd::Constant(side->rows(), kInf), prefix + "riser_side[0]");
}

void Transcription::addCollocationGuards(int j) {
  const ModeLayout& L = layouts_[j];
  const ModeSpec& s = modes_[j];
  if (!options_.collocation_guards || options_.method == Method::kBackwardEuler) return;  // no collocation point
  const std::string prefix = costPrefix(j);
  auto limited = [&](bool on, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    std::vector<int> rows;
    for (int i = 0; on && i < L.n; ++i)
      if (std::isfinite(lo(i)) || std::isfinite(hi(i))) rows.push_back(i);
    return rows;
  };
  auto pick = [](const Eigen::VectorXd& v, const std::vector<int>& rows) {
    Eigen::VectorXd out(rows.size());
    for (size_t i = 0; i < rows.size(); ++i) out(i) = v(rows[i]);
    return out;
  };
  const std::vector<int> q_rows = limited(options_.joint_limits, model_.q_lower, model_.q_upper);
  const std::vector<int> v_rows = limited(options_.velocity_limits, -model_.velocity_limit, model_.velocity_limit);
  std::vector<int> above;
  for (int c = 0; c < static_cast<int>(model_.contacts.size()) && modes_.size() > 1; ++c)
    if (options_.inactive_contacts_above_terrain && !activeIn(j, c)) above.push_back(c);
  auto coords = std::make_shared<MidpointCoordinates>(model_, q_rows, s.free_time_step, s.h);
  auto gap = std::make_shared<MidpointTerrainGap>(model_, above, options_.terrain, s.free_time_step, s.h);
  auto speed = std::make_shared<MidpointVelocity>(model_, L.set, v_rows, s.free_time_step, s.h, L.knot_cache);
  for (int k = 0; k + 1 < L.K; ++k) {
    const std::string kk = "[" + std::to_string(k) + "]";
    std::vector<int> states = knotPair(L.x, k, 2 * L.n);
    if (L.h >= 0) states.push_back(L.h);
    if (!q_rows.empty())
      problem_.addConstraint(coords, states, pick(model_.q_lower, q_rows), pick(model_.q_upper, q_rows),
                             prefix + "midpoint_joint_limits" + kk);
    if (!above.empty())
      problem_.addConstraint(gap, states, Eigen::VectorXd::Zero(gap->rows()),
                             Eigen::VectorXd::Constant(gap->rows(), kInf), prefix + "midpoint_terrain_gap" + kk);
    if (v_rows.empty()) continue;
    std::vector<int> segment = knotPair(L.x, k, 2 * L.n + L.m + L.d);
    if (L.h >= 0) segment.push_back(L.h);
    problem_.addConstraint(speed, segment, -pick(model_.velocity_limit, v_rows), pick(model_.velocity_limit, v_rows),
                           prefix + "midpoint_velocity_limits" + kk);
  }
}

void Transcription::fixState(int mode, int k, const Eigen::VectorXd& x) {
  const ModeLayout& L = layout(mode);
  checkSize("Transcription::fixState", "x", x.size(), 2 * L.n);
  checkFinite("Transcription::fixState", "x", x);
  if (k < 0 || k >= L.K) throw ArgumentError("Transcription::fixState: knot " + std::to_string(k) + " out of range");
  for (int i = 0; i < 2 * L.n; ++i) {
    problem_.setBounds(L.x[k] + i, x(i), x(i));
    problem_.setInitialGuess(L.x[k] + i, x(i));
  }
}

void Transcription::fixInput(int mode, int k, const Eigen::VectorXd& u) {
  const ModeLayout& L = layout(mode);
  checkSize("Transcription::fixInput", "u", u.size(), L.m);
  checkFinite("Transcription::fixInput", "u", u);
  if (k < 0 || k >= L.K) throw ArgumentError("Transcription::fixInput: knot " + std::to_string(k) + " out of range");
  for (int i = 0; i < L.m; ++i) {
    problem_.setBounds(L.u[k] + i, u(i), u(i));
    problem_.setInitialGuess(L.u[k] + i, u(i));
  }
}

void Transcription::setStateGuess(int mode, int k, const Eigen::VectorXd& x) {
  const ModeLayout& L = layout(mode);
  checkSize("Transcription::setStateGuess", "x", x.size(), 2 * L.n);
  if (k < 0 || k >= L.K) throw ArgumentError("Transcription::setStateGuess: knot out of range");
  for (int i = 0; i < 2 * L.n; ++i) problem_.setInitialGuess(L.x[k] + i, x(i));
}

void Transcription::setInputGuess(int mode, int k, const Eigen::VectorXd& u) {
  const ModeLayout& L = layout(mode);
  checkSize("Transcription::setInputGuess", "u", u.size(), L.m);
  if (k < 0 || k >= L.K) throw ArgumentError("Transcription::setInputGuess: knot out of range");
  for (int i = 0; i < L.m; ++i) problem_.setInitialGuess(L.u[k] + i, u(i));
}

void Transcription::setForceGuess(int mode, int k, const Eigen::VectorXd& lambda) {
  const ModeLayout& L = layout(mode);
  checkSize("Transcription::setForceGuess", "lambda", lambda.size(), L.d);
  if (k < 0 || k >= L.K) throw ArgumentError("Transcription::setForceGuess: knot out of range");
  for (int i = 0; i < L.d; ++i) problem_.setInitialGuess(L.lambda[k] + i, lambda(i));
  if (k + 1 < L.K && L.lambda_c[k] >= 0) {
    // λ̄_S with J_Sᵀλ̄_S = Jᵀλ at the mode's nominal rank (least squares on the selected rows).
    if (L.numSlack() == L.d) {
      for (int i = 0; i < L.d; ++i) problem_.setInitialGuess(L.lambda_c[k] + i, lambda(i));
    } else {
      multibody::Data<double> data(model_);
      const Eigen::VectorXd x = problem_.initialGuess().segment(L.x[k], 2 * L.n);
      multibody::forwardKinematics(model_, data, Eigen::VectorXd(x.head(L.n)));
      Eigen::MatrixXd J;
      multibody::constraintKinematics<double>(model_, data, L.set, nullptr, &J, nullptr);
      const Eigen::MatrixXd J_S = J(L.slack_rows, Eigen::all);
      const Eigen::VectorXd lc = J_S.transpose().colPivHouseholderQr().solve(J.transpose() * lambda);
      for (int i = 0; i < L.numSlack(); ++i) problem_.setInitialGuess(L.lambda_c[k] + i, lc(i));
    }
  }
}

Quadrature Transcription::quadrature() const {
  return options_.method == Method::kBackwardEuler ? Quadrature::trapezoid() : Quadrature::simpson();
}

const ModeSpec& Transcription::modeSpec(int mode) const {
  layout(mode);  // range check
  return modes_[mode];
}

void Transcription::addEffortCost(const Eigen::VectorXd& R_diag, double weight) {
  for (int j = 0; j < numModes(); ++j) {
    const ModeLayout& L = layouts_[j];
    checkSize("Transcription::addEffortCost", "R_diag", R_diag.size(), L.m);
    checkFinite("Transcription::addEffortCost", "R_diag", R_diag);
    auto cost = std::make_shared<QuadraticSegmentCost>("effort", R_diag, quadrature(), false, L.h >= 0,
                                                       modes_[j].h, weight);
    for (int k = 0; k + 1 < L.K; ++k) {
      auto v = knotPair(L.u, k, L.m);
      if (L.h >= 0) v.push_back(L.h);
      problem_.addCost(cost, v, costPrefix(j) + "effort[" + std::to_string(k) + "]");
    }
  }
}

void Transcription::addAccelerationCost(double weight) {
  for (int j = 0; j < numModes(); ++j) {
    const ModeLayout& L = layouts_[j];
    auto cost = std::make_shared<AccelerationCost>(model_, L.set, weight, quadrature(), L.h >= 0, modes_[j].h,
                                                   L.knot_cache);
    const int knot = 2 * L.n + L.m + L.d;
    for (int k = 0; k + 1 < L.K; ++k) {
      auto v = knotPair(L.x, k, knot);  // x_k starts each knot's contiguous (x, u, λ)
      if (L.h >= 0) v.push_back(L.h);
      problem_.addCost(cost, v, costPrefix(j) + "acceleration[" + std::to_string(k) + "]");
    }
  }
}

void Transcription::addForceRegularization(double weight) {
  for (int j = 0; j < numModes(); ++j) {
    const ModeLayout& L = layouts_[j];
    if (L.d == 0) continue;
    const Quadrature rule = quadrature();
    const bool mid = rule.wc > 0.0 && L.lambda_c[0] >= 0;
    auto cost = std::make_shared<QuadraticSegmentCost>("force_regularization", Eigen::VectorXd::Ones(L.d), rule, mid,
                                                       L.h >= 0, modes_[j].h, weight,
                                                       L.numSlack() < L.d ? L.slack_rows : std::vector<int>{});
    for (int k = 0; k + 1 < L.K; ++k) {
      auto v = knotPair(L.lambda, k, L.d);
      if (mid) {
        const auto vc = range(L.lambda_c[k], L.numSlack());
        v.insert(v.end(), vc.begin(), vc.end());
      }
      if (L.h >= 0) v.push_back(L.h);
      problem_.addCost(cost, v, costPrefix(j) + "force_regularization[" + std::to_string(k) + "]");
    }
  }
  for (const JumpLayout& J : jumps_) {
    if (J.impulse < 0) continue;
    const int d = layouts_[J.to].d;
    auto cost = std::make_shared<SquaredNormCost>(d, weight, "impulse_regularization");
    problem_.addCost(cost, range(J.impulse, d), modes_[J.to].name + ".impulse_regularization");
  }
}

void Transcription::addDurationBound(double t_min, double t_max) {
  if (std::isnan(t_min) || std::isnan(t_max) || t_min > t_max)
    throw ArgumentError("Transcription::addDurationBound: need t_min <= t_max, got [" + std::to_string(t_min) + ", " +
                        std::to_string(t_max) + "]");
  std::vector<int> vars;
  std::vector<double> coeffs;
  double fixed_time = 0.0, shortest = 0.0, longest = 0.0;  // the durations the time steps allow
  for (int j = 0; j < numModes(); ++j) {
    const ModeLayout& L = layouts_[j];
    if (L.h >= 0) {
      vars.push_back(L.h);
      coeffs.push_back(L.K - 1);
      shortest += (L.K - 1) * problem_.variableLower()(L.h);
      longest += (L.K - 1) * problem_.variableUpper()(L.h);
    } else {
      fixed_time += (L.K - 1) * modes_[j].h;
    }
  }
  shortest += fixed_time;
  longest += fixed_time;
  const double slack = 1e-9 * std::max(1.0, shortest);  // round-off in the sums
  if (shortest > t_max + slack || longest < t_min - slack)
    throw ArgumentError("Transcription::addDurationBound: [" + std::to_string(t_min) + ", " + std::to_string(t_max) +
                        "] s cannot be met: the modes' time steps allow a duration in [" + std::to_string(shortest) +
                        ", " + std::to_string(longest) + "] s (sum of (K - 1) h_min and (K - 1) h_max" +
                        (vars.empty() ? "; every time step is fixed)" : ")"));
  if (vars.empty()) return;
  Eigen::MatrixXd A(1, vars.size());
  for (size_t i = 0; i < coeffs.size(); ++i) A(0, i) = coeffs[i];
  problem_.addConstraint(std::make_shared<LinearTerm>(A, "duration"), vars,
                         Eigen::VectorXd::Constant(1, t_min - fixed_time),
                         Eigen::VectorXd::Constant(1, t_max - fixed_time), "duration");
}

void Transcription::addAverageSpeedBound(const std::string& coordinate, double v_min) {
  if (!std::isfinite(v_min)) throw ArgumentError("Transcription::addAverageSpeedBound: v_min is not finite");
  const int c = model_.jointIndex(coordinate);
  const ModeLayout& first = layouts_.front();
  const ModeLayout& last = layouts_.back();
  std::vector<int> vars = {first.x[0] + c, last.x[last.K - 1] + c};
  std::vector<double> coeffs = {-1.0, 1.0};
  double fixed_time = 0.0;
  for (int j = 0; j < numModes(); ++j) {
    const ModeLayout& L = layouts_[j];
    if (L.h >= 0) {
      vars.push_back(L.h);
      coeffs.push_back(-v_min * (L.K - 1));
    } else {
      fixed_time += (L.K - 1) * modes_[j].h;
    }
  }
  Eigen::MatrixXd A(1, vars.size());
  for (size_t i = 0; i < coeffs.size(); ++i) A(0, i) = coeffs[i];
  problem_.addConstraint(std::make_shared<LinearTerm>(A, "average_speed"), vars,
                         Eigen::VectorXd::Constant(1, v_min * fixed_time), Eigen::VectorXd::Constant(1, kInf),
                         "average_speed[" + coordinate + "]");
}

Eigen::VectorXd Transcription::variableScaling(double force, double input) const {
  if (!(force > 0.0) || !(input > 0.0) || !std::isfinite(force) || !std::isfinite(input))
    throw ArgumentError("Transcription::variableScaling: the force and input scales must be positive and finite, got " +
                        std::to_string(force) + " and " + std::to_string(input));
  Eigen::VectorXd s = Eigen::VectorXd::Ones(problem_.numVariables());
  for (const ModeLayout& L : layouts_)
    for (int k = 0; k < L.K; ++k) {
      s.segment(L.lambda[k], L.d).setConstant(force);
      s.segment(L.u[k], L.m).setConstant(input);
      if (k + 1 < L.K && L.lambda_c[k] >= 0) s.segment(L.lambda_c[k], L.numSlack()).setConstant(force);
    }
  for (const JumpLayout& J : jumps_)
    if (J.impulse >= 0) s.segment(J.impulse, layouts_[J.to].d).setConstant(force);
  return s;
}

ModeTrajectory Transcription::extract(int mode, const Eigen::VectorXd& z) const {
  const ModeLayout& L = layout(mode);
  checkSize("Transcription::extract", "z", z.size(), problem_.numVariables());
  ModeTrajectory T;
  T.h = L.h >= 0 ? z(L.h) : modes_[mode].h;
  T.t = Eigen::VectorXd::LinSpaced(L.K, 0.0, T.h * (L.K - 1));
  T.x.resize(2 * L.n, L.K);
  T.u.resize(L.m, L.K);
  T.lambda.resize(L.d, L.K);
  for (int k = 0; k < L.K; ++k) {
    T.x.col(k) = z.segment(L.x[k], 2 * L.n);
    T.u.col(k) = z.segment(L.u[k], L.m);
    T.lambda.col(k) = z.segment(L.lambda[k], L.d);
  }
  T.x_c.resize(2 * L.n, L.K - 1);
  T.lambda_c.setZero(L.d, L.K - 1);
  T.gamma_c.setZero(L.d, L.K - 1);
  multibody::Data<double> data(model_);
  for (int k = 0; k + 1 < L.K; ++k) {
    for (int i = 0; i < L.numSlack(); ++i) {  // scattered into the d rows
      if (L.lambda_c[k] >= 0) T.lambda_c(L.slack_rows[i], k) = z(L.lambda_c[k] + i);
      if (L.gamma_c[k] >= 0) T.gamma_c(L.slack_rows[i], k) = z(L.gamma_c[k] + i);
    }
    const std::vector<int> vars = segmentVars(L, k, false);
    Eigen::VectorXd zl(vars.size());
    for (size_t i = 0; i < vars.size(); ++i) zl(i) = z(vars[i]);
    Eigen::VectorXd xc, xdc, uc;
    hermiteSegment<double>(model_, L.set, data, zl, T.h, xc, xdc, uc);
    T.x_c.col(k) = xc;
  }
  return T;
}

}  // namespace dircon::transcription
