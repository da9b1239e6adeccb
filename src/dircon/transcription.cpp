#include "dircon/transcription.h"

#include <limits>
#include <sstream>

#include "common/error.h"
#include "dircon/costs.h"

namespace dircon::transcription {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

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
  if (modes_.size() > 1)
    throw ArgumentError("Transcription: hybrid mode sequences (jump conditions, eqs. 15-16) are not built yet; "
                        "give exactly one mode");
  for (const auto& s : modes_) validate(model_, s);
  for (int j = 0; j < static_cast<int>(modes_.size()); ++j) buildMode(j);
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
    const auto lc = range(L.lambda_c[k], L.d);
    v.insert(v.end(), lc.begin(), lc.end());
  }
  if (with_gamma && L.gamma_c[k] >= 0) {
    const auto gc = range(L.gamma_c[k], L.d);
    v.insert(v.end(), gc.begin(), gc.end());
  }
  if (L.h >= 0) v.push_back(L.h);
  return v;
}

void Transcription::buildMode(int j) {
  const ModeSpec& s = modes_[j];
  ModeLayout L;
  L.set = multibody::makeConstraintSet(model_, s.contacts);
  L.K = s.num_knots;
  L.n = model_.nv();
  L.m = model_.nu();
  L.d = multibody::constraintRows(model_, L.set);
  const Method method = options_.method;
  const bool hs = method != Method::kBackwardEuler;
  const std::string prefix = modes_.size() > 1 ? s.name + "." : "";
  // The rows are chosen at q_nominal, by default the robot's home pose.
  const Eigen::VectorXd q_nom = s.q_nominal.size() ? s.q_nominal : model_.q_home;

  // Which rows of φ are independent at the nominal configuration, and what each is held at.
  multibody::Data<double> data(model_);
  Eigen::VectorXd phi_nom;
  Eigen::MatrixXd J_nom;
  auto rankAt = [&](const Eigen::VectorXd& q, std::vector<int>& rows) {
    multibody::forwardKinematics(model_, data, q);
    multibody::constraintKinematics<double>(model_, data, L.set, &phi_nom, &J_nom, nullptr);
    return multibody::independentRows(J_nom, rows);  // the same choice as the constrained dynamics
  };
  std::vector<int> home_rows;
  const int rank_home = s.q_nominal.size() ? rankAt(model_.q_home, home_rows) : -1;
  const int rank = rankAt(q_nom, L.selected_rows);
  if (L.d > 0 && (rank == 0 || rank < rank_home)) {  // rank_home −1: q_nom is the home pose
    std::ostringstream msg;
    msg << "mode '" << s.name << "' (contacts: [";
    for (size_t i = 0; i < s.contacts.size(); ++i) msg << (i ? ", " : "") << s.contacts[i];
    msg << "], loops: [";
    for (size_t i = 0; i < model_.loops.size(); ++i) msg << (i ? ", " : "") << model_.loops[i].name;
    msg << "]): the constraint Jacobian has rank " << rank << " of " << L.d << " rows at "
        << (s.q_nominal.size() ? "q_nominal" : "the home pose") << " (rank " << std::max(rank, rank_home)
        << " at the home pose); choosing rows there would silently drop manifold constraints. "
        << "Give a q_nominal where the active set has its full rank.";
    throw ArgumentError(msg.str());
  }
  const int loop_rows = multibody::constraintRows(model_, multibody::ConstraintSet{{}, true});
  // Every row's definition: loops at 0, a contact's normal at its surface, its
  // tangential rows free but constant over the mode.
  L.rows.resize(L.d);
  for (int row = loop_rows; row < L.d; ++row) {
    const int c = (row - loop_rows) / model_.pointDim();
    const int axis = model_.constraint_axes[(row - loop_rows) % model_.pointDim()];
    const std::string& name = model_.contacts[L.set.contacts[c]].name;
    if (axis == 2) {
      auto it = s.surface_height.find(name);
      L.rows[row].value = it == s.surface_height.end() ? 0.0 : it->second;
    } else {
      L.rows[row].tangential = true;
    }
  }
  for (int row : L.selected_rows) {
    RowTarget t;
    t.row = row;
    t.value = L.rows[row].value;
    if (L.rows[row].tangential) {
      t.free_position = true;
      // A free variable of the mode (DIRCON, naive HS, backward Euler, which
      // impose φ); Baumgarte only stabilises ψ on this row.
      if (method != Method::kBaumgarteHermiteSimpson) t.anchor = L.num_anchors++;
      t.value = phi_nom(row);  // the anchor's initial guess
    }
    L.targets.push_back(t);
  }

  // Variables: per knot x_k, u_k, λ_k contiguously.
  const int n = L.n, m = L.m, d = L.d;
  Eigen::VectorXd q_lo = options_.joint_limits ? model_.q_lower : Eigen::VectorXd::Constant(n, -kInf);
  Eigen::VectorXd q_hi = options_.joint_limits ? model_.q_upper : Eigen::VectorXd::Constant(n, kInf);
  Eigen::VectorXd x_lo(2 * n), x_hi(2 * n), x0(2 * n);
  x_lo << q_lo, Eigen::VectorXd::Constant(n, -kInf);
  x_hi << q_hi, Eigen::VectorXd::Constant(n, kInf);
  x0 << q_nom.cwiseMax(q_lo).cwiseMin(q_hi), Eigen::VectorXd::Zero(n);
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
    L.x.push_back(problem_.addVariables(prefix + "x" + kk, 2 * n, x_lo, x_hi, x0).start);
    L.u.push_back(problem_.addVariables(prefix + "u" + kk, m, -u_lim, u_lim, Eigen::VectorXd::Zero(m)).start);
    L.lambda.push_back(
        problem_.addVariables(prefix + "lambda" + kk, d, l_lo, l_hi, l_lo.cwiseMax(0.0).cwiseMin(0.0)).start);
  }
  for (int k = 0; k + 1 < L.K; ++k) {
    const std::string kk = "[" + std::to_string(k) + "]";
    L.lambda_c.push_back(hs ? problem_.addVariables(prefix + "lambda_c" + kk, d, l_lo, l_hi,
                                                        Eigen::VectorXd::Zero(d)).start
                                : -1);
    L.gamma_c.push_back(method == Method::kDircon ? problem_.addVariables(prefix + "gamma_c" + kk, d).start : -1);
  }
  if (L.num_anchors > 0) {
    Eigen::VectorXd a0(L.num_anchors);
    for (const auto& t : L.targets)
      if (t.anchor >= 0) a0(t.anchor) = t.value;
    L.anchors = problem_.addVariables(prefix + "contact_position", L.num_anchors,
                                      Eigen::VectorXd::Constant(L.num_anchors, -kInf),
                                      Eigen::VectorXd::Constant(L.num_anchors, kInf), a0)
                    .start;
  }
  if (s.free_time_step) {
    L.h = problem_.addVariables(prefix + "h", 1, Eigen::VectorXd::Constant(1, s.h_min),
                                Eigen::VectorXd::Constant(1, s.h_max), Eigen::VectorXd::Constant(1, s.h))
              .start;
  }

  // Terms, created once per mode and bound at every knot / segment.
  const DefectKind kind = method == Method::kDircon          ? DefectKind::kDircon
                          : method == Method::kBackwardEuler ? DefectKind::kBackwardEuler
                                                             : DefectKind::kHermiteSimpson;
  L.knot_cache = std::make_shared<KnotDynamicsCache>(L.K + 2, 2 * L.n);
  auto defect = std::make_shared<CollocationDefect>(model_, L.set, kind, s.free_time_step, s.h, L.knot_cache);
  for (int k = 0; k + 1 < L.K; ++k)
    problem_.addEquality(defect, segmentVars(L, k, true), prefix + defect->name() + "[" + std::to_string(k) + "]");

  const bool constrained = !L.selected_rows.empty();
  if (constrained) {
    std::vector<int> anchor_vars = L.num_anchors > 0 ? range(L.anchors, L.num_anchors) : std::vector<int>{};
    auto withAnchors = [&](std::vector<int> v) {
      v.insert(v.end(), anchor_vars.begin(), anchor_vars.end());
      return v;
    };
    const bool pos = method != Method::kBaumgarteHermiteSimpson;
    const bool vel = method == Method::kDircon || method == Method::kNaiveHermiteSimpson;
    const bool acc = method != Method::kBackwardEuler;
    auto position = std::make_shared<PositionConstraint>(model_, L.set, L.targets, L.num_anchors);
    auto velocity = std::make_shared<VelocityConstraint>(model_, L.set, L.selected_rows, L.knot_cache);
    const double a = method == Method::kBaumgarteHermiteSimpson ? options_.baumgarte_rate : 0.0;
    auto accel = std::make_shared<AccelerationConstraint>(model_, L.set, L.targets, a, L.knot_cache);
    for (int k = 0; k < L.K; ++k) {
      const std::string kk = "[" + std::to_string(k) + "]";
      if (pos) problem_.addEquality(position, withAnchors(range(L.x[k], n)), prefix + position->name() + kk);
      if (vel) problem_.addEquality(velocity, range(L.x[k], 2 * n), prefix + velocity->name() + kk);
      if (acc) problem_.addEquality(accel, range(L.x[k], 2 * n + m + d), prefix + accel->name() + kk);
    }
    if (method == Method::kNaiveHermiteSimpson || method == Method::kBaumgarteHermiteSimpson) {
      auto mid = std::make_shared<MidpointAcceleration>(model_, L.set, L.targets, a, s.free_time_step, s.h,
                                                        L.knot_cache);
      for (int k = 0; k + 1 < L.K; ++k)
        problem_.addEquality(mid, segmentVars(L, k, false), prefix + mid->name() + "[" + std::to_string(k) + "]");
    }
  }
  // Friction cones on the knot forces.
  for (int c = 0; c < static_cast<int>(L.set.contacts.size()); ++c) {
    const std::string& name = model_.contacts[L.set.contacts[c]].name;
    auto it = s.friction.find(name);
    if (it == s.friction.end() || it->second.model == FrictionModel::kNone) continue;
    const int dim = model_.pointDim();
    auto cone = std::make_shared<FrictionCone>(dim, it->second.mu, it->second.model, it->second.facets);
    const int off = multibody::contactRowOffset(model_, L.set, c);
    for (int k = 0; k < L.K; ++k) {
      problem_.addConstraint(cone, range(L.lambda[k] + off, dim), Eigen::VectorXd::Zero(cone->rows()),
                             Eigen::VectorXd::Constant(cone->rows(), kInf),
                             prefix + cone->name() + "[" + name + "][" + std::to_string(k) + "]");
    }
  }
  layouts_.push_back(L);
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
  for (int i = 0; i < L.d; ++i) {
    problem_.setInitialGuess(L.lambda[k] + i, lambda(i));
    if (k + 1 < L.K && L.lambda_c[k] >= 0) problem_.setInitialGuess(L.lambda_c[k] + i, lambda(i));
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
      problem_.addCost(cost, v, "effort[" + std::to_string(k) + "]");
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
      problem_.addCost(cost, v, "acceleration[" + std::to_string(k) + "]");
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
                                                       L.h >= 0, modes_[j].h, weight);
    for (int k = 0; k + 1 < L.K; ++k) {
      auto v = knotPair(L.lambda, k, L.d);
      if (mid) {
        const auto vc = range(L.lambda_c[k], L.d);
        v.insert(v.end(), vc.begin(), vc.end());
      }
      if (L.h >= 0) v.push_back(L.h);
      problem_.addCost(cost, v, "force_regularization[" + std::to_string(k) + "]");
    }
  }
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
    if (L.lambda_c[k] >= 0) T.lambda_c.col(k) = z.segment(L.lambda_c[k], L.d);
    if (L.gamma_c[k] >= 0) T.gamma_c.col(k) = z.segment(L.gamma_c[k], L.d);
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
