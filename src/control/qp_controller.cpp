#include "control/qp_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "common/check.h"
#include "common/error.h"
#include "multibody/dynamics.h"

namespace dircon::control {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;
constexpr double kInf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& what) { throw ArgumentError("QpController: " + what); }

void checkOptions(const QpControllerOptions& o) {
  auto positive = [](double x) { return std::isfinite(x) && x > 0.0; };
  auto nonnegative = [](double x) { return std::isfinite(x) && x >= 0.0; };
  std::ostringstream os;
  if (!positive(o.control_rate)) os << "option 'control_rate' = " << o.control_rate << " Hz must be positive and finite";
  else if (o.impact_window_steps < 0) os << "option 'impact_window_steps' = " << o.impact_window_steps << " must be >= 0";
  else if (!nonnegative(o.mu)) os << "option 'mu' = " << o.mu << " must be finite and >= 0";
  else if (o.friction_directions < 3) os << "option 'friction_directions' = " << o.friction_directions << " must be >= 3";
  else if (!nonnegative(o.contact_gap_tolerance)) os << "option 'contact_gap_tolerance' = " << o.contact_gap_tolerance << " must be finite and >= 0";
  else if (!nonnegative(o.separation_velocity)) os << "option 'separation_velocity' = " << o.separation_velocity << " must be finite and >= 0";
  else if (!positive(o.slack_weight)) os << "option 'slack_weight' = " << o.slack_weight << " must be positive and finite";
  else if (!positive(o.force_regularization)) os << "option 'force_regularization' = " << o.force_regularization << " must be positive and finite";
  if (!os.str().empty()) fail(os.str());
}

/// The per-mode solutions of a hybrid TVLQR that succeeded.
const std::vector<lqr::TvlqrSolution>& modesOf(const lqr::HybridTvlqrSolution& lqr) {
  if (!lqr.ok() || lqr.modes.empty()) {
    fail(std::string("argument 'lqr': the hybrid TVLQR failed (") + lqr::toString(lqr.status) + "): " +
         lqr.message);
  }
  return lqr.modes;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

const char* toString(ControlStatus status) {
  switch (status) {
    case ControlStatus::kOk: return "ok";
    case ControlStatus::kQpInfeasible: return "QP infeasible";
    case ControlStatus::kQpUnbounded: return "QP unbounded";
    case ControlStatus::kQpMaxIterations: return "QP iteration limit";
    case ControlStatus::kQpNonConvex: return "QP non-convex";
    case ControlStatus::kQpInvalidInput: return "QP invalid input";
    case ControlStatus::kQpNumericalError: return "QP numerical error";
  }
  return "unknown";
}

ControlStatus statusFromQp(qp::Status status) {
  switch (status) {
    case qp::Status::kOptimal: return ControlStatus::kOk;
    case qp::Status::kInfeasible: return ControlStatus::kQpInfeasible;
    case qp::Status::kUnbounded: return ControlStatus::kQpUnbounded;
    case qp::Status::kMaxIterations: return ControlStatus::kQpMaxIterations;
    case qp::Status::kNonConvex: return ControlStatus::kQpNonConvex;
    case qp::Status::kInvalidInput: return ControlStatus::kQpInvalidInput;
    case qp::Status::kNumericalError:
    case qp::Status::kNotRun: return ControlStatus::kQpNumericalError;
  }
  return ControlStatus::kQpNumericalError;
}

const char* toString(ImpactTiming timing) {
  switch (timing) {
    case ImpactTiming::kOnTime: return "on time";
    case ImpactTiming::kEarly: return "early";
    case ImpactTiming::kLate: return "late";
  }
  return "unknown";
}

QpController::QpController(const multibody::Model& model, const trajectory::Trajectory& plan,
                           const std::vector<lqr::TvlqrSolution>& lqr, const lqr::LqrWeights& weights,
                           const QpControllerOptions& options)
    : model_(model), plan_(plan), lqr_(lqr), options_(options), data_(model), plan_data_(model) {
  checkOptions(options_);
  if (model_.floating_base != multibody::FloatingBase::kNone) {
    base_x_ = model_.jointIndex("base_x");
    if (model_.floating_base == multibody::FloatingBase::kSpatial) base_y_ = model_.jointIndex("base_y");
  } else if (options_.track_foothold_offset) {
    fail("option 'track_foothold_offset' needs a floating base; robot '" + model_.name + "' has none");
  }
  plan_.checkModel("QpController", model_);
  weights.check("QpController", model_.nx(), model_.nu());
  r_diag_ = weights.r_diag;
  const int M = plan_.numModes();
  if (static_cast<int>(lqr_.size()) != M) {
    fail("argument 'lqr' has " + std::to_string(lqr_.size()) + " TVLQR solutions, expected one per plan mode (" +
         std::to_string(M) + ")");
  }
  const double period = 1.0 / options_.control_rate;
  for (int j = 0; j < M; ++j) {
    const trajectory::Mode& mode = plan_.mode(j);
    const lqr::TvlqrSolution& s = lqr_[j];
    const std::string which = "lqr[" + std::to_string(j) + "] (mode '" + mode.name + "')";
    if (!s.ok()) fail(which + " failed (" + lqr::toString(s.status) + "): " + s.message);
    if (s.S.empty() || s.S.front().rows() != model_.nx() || s.K.front().rows() != model_.nu() ||
        s.K.front().cols() != model_.nx()) {
      fail(which + " has S or K of the wrong size for robot '" + model_.name + "'");
    }
    const double tol = 1e-9 * (1.0 + std::abs(mode.endTime()));
    if (s.times(0) > mode.startTime() + tol || s.times(s.times.size() - 1) < mode.endTime() - tol) {
      std::ostringstream os;
      os << which << " covers [" << s.times(0) << ", " << s.times(s.times.size() - 1) << "] s, not its mode's ["
         << mode.startTime() << ", " << mode.endTime() << "] s";
      fail(os.str());
    }
    const double duration = mode.endTime() - mode.startTime();
    if (duration < period * (1.0 - 1e-12)) {
      std::ostringstream os;
      os << "option 'control_rate' = " << options_.control_rate << " Hz: the plan cannot support it, its period "
         << period << " s is longer than mode " << j << " '" << mode.name << "' (" << duration
         << " s), which the controller would step over";
      fail(os.str());
    }
    std::vector<int> held;
    for (const std::string& c : mode.contacts) held.push_back(model_.contactIndex(c));
    std::sort(held.begin(), held.end());
    bool adds = false;
    if (j > 0) {
      for (int c : held) adds = adds || !contains(mode_contacts_.back(), c);
    }
    mode_contacts_.push_back(held);
    impact_mode_.push_back(adds);
  }
  loop_set_.loops = true;
  if (!model_.loops.empty()) loop_rows_ = multibody::pinIndependentRows(model_, loop_set_, model_.q_home);

  // Generators w_i = n + μ d_i along the constraint axes (the normal is world z, the last axis).
  const int pd = model_.pointDim();
  if (model_.planar()) {
    nd_ = 2;
    W_.resize(2, 2);
    W_ << options_.mu, -options_.mu, 1.0, 1.0;
  } else {
    nd_ = options_.friction_directions;
    W_.resize(pd, nd_);
    for (int i = 0; i < nd_; ++i) {
      const double th = 2.0 * M_PI * i / nd_;
      W_.col(i) << options_.mu * std::cos(th), options_.mu * std::sin(th), 1.0;
    }
  }
}

QpController::QpController(const multibody::Model& model, const trajectory::Trajectory& plan,
                           const lqr::HybridTvlqrSolution& lqr, const lqr::LqrWeights& weights,
                           const QpControllerOptions& options)
    : QpController(model, plan, modesOf(lqr), weights, options) {}

int QpController::numVariables(int contacts, int planned) const {
  const int pd = model_.pointDim();
  return model_.nv() + model_.nu() + loop_rows_.rank() + nd_ * contacts + pd * planned + (pd - 1) * (contacts - planned);
}

QpController::Choice QpController::chooseMode(double t, const std::vector<bool>& touching) const {
  const double tc = std::min(t, plan_.endTime());
  const int j = plan_.modeAt(tc);
  auto anyNewTouching = [&](int k) {
    for (int c : mode_contacts_[k])
      if (!contains(mode_contacts_[k - 1], c) && touching[c]) return true;
    return false;
  };
  const double window = options_.impact_window_steps / options_.control_rate;
  const int M = plan_.numModes();
  if (j + 1 < M && impact_mode_[j + 1] && tc >= plan_.mode(j).endTime() - window - 1e-12 && anyNewTouching(j + 1))
    return {j + 1, plan_.mode(j + 1).startTime(), ImpactTiming::kEarly};
  if (j >= 1 && impact_mode_[j] && !anyNewTouching(j)) return {j - 1, plan_.mode(j - 1).endTime(), ImpactTiming::kLate};
  return {j, tc, ImpactTiming::kOnTime};
}

VectorXd QpController::shiftToFootholds(VectorXd x0, const std::vector<Eigen::Vector3d>& p_W, ControlStep& out) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int count = 0;
  for (size_t k = 0; k < out.contacts.size(); ++k) {
    if (!out.planned[k]) continue;
    if (count == 0) multibody::forwardKinematics(model_, plan_data_, VectorXd(x0.head(model_.nq())));
    const Eigen::Vector3d p_plan = multibody::pointPosition(plan_data_, model_.contacts[out.contacts[k]]);
    sum += (p_W[out.contacts[k]] - p_plan).head<2>();
    ++count;
  }
  if (count == 0) return x0;
  out.foothold_offset = sum / count;
  x0(base_x_) += out.foothold_offset(0);
  if (base_y_ >= 0) x0(base_y_) += out.foothold_offset(1);
  return x0;
}

void QpController::buildProblem(const VectorXd& q, const VectorXd& v, const VectorXd& Sx_v, const VectorXd& u0,
                                const std::vector<int>& contacts, const std::vector<bool>& planned) {
  const int n = model_.nv(), m = model_.nu(), rL = loop_rows_.rank(), pd = model_.pointDim();
  const int nc = static_cast<int>(contacts.size());
  const int num_planned = static_cast<int>(std::count(planned.begin(), planned.end(), true));
  const int N = numVariables(nc, num_planned);
  const int iL = n, iu = n + rL, ib = iu + m, ie = ib + nd_ * nc;
  const int n_eta = N - ie, n_in = nc - num_planned;
  const int normal = pd - 1;  // the world-z row of a point constraint (constraint_axes end with z)

  // Kinematics and dynamics at (q, v); forwardKinematics(q, v) was done by step().
  const MatrixXd& Hq = multibody::massMatrix(model_, data_);
  const VectorXd C = multibody::biasForces(model_, data_, q, v);
  MatrixXd J_L, J_c;
  VectorXd Jdv_L, Jdv_c;
  if (rL > 0) multibody::constraintKinematics<double>(model_, data_, loop_set_, nullptr, &J_L, &Jdv_L);
  multibody::ConstraintSet cset;
  cset.loops = false;
  cset.contacts = contacts;
  if (nc > 0) multibody::constraintKinematics<double>(model_, data_, cset, nullptr, &J_c, &Jdv_c);

  qp::Problem& p = full_;
  p.H.setZero(N, N);
  p.g.setZero(N);
  for (int i = 0; i < m; ++i) {
    p.H(iu + i, iu + i) = 2.0 * r_diag_(i);
    p.g(iu + i) = -2.0 * r_diag_(i) * u0(i);
  }
  p.g.head(n) = 2.0 * Sx_v;
  for (int i = ib; i < ie; ++i) p.H(i, i) = 2.0 * options_.force_regularization;
  for (int i = ie; i < N; ++i) p.H(i, i) = 2.0 * options_.slack_weight;

  const int m_eq = n + rL + n_eta;
  p.A_eq.setZero(m_eq, N);
  p.b_eq.resize(m_eq);
  // Dynamics: H_q v̇ − B u − J_Lᵀ λ_L − Σ J_cᵀ W β_c = −C.
  p.A_eq.block(0, 0, n, n) = Hq;
  p.A_eq.block(0, iu, n, m) = -model_.B;
  p.b_eq.head(n) = -C;
  for (int r = 0; r < rL; ++r) {
    const int row = loop_rows_.rows[r];
    p.A_eq.block(0, iL + r, n, 1) = -J_L.row(row).transpose();
    p.A_eq.block(n + r, 0, 1, n) = J_L.row(row);
    p.b_eq(n + r) = -Jdv_L(row);
  }
  p.C.setZero(n_in, N);
  p.c_lo.resize(n_in);
  p.c_hi.setConstant(n_in, kInf);
  int eq = n + rL, eta = ie, in = 0;
  for (int k = 0; k < nc; ++k) {
    const auto Jk = J_c.middleRows(pd * k, pd);
    p.A_eq.block(0, ib + nd_ * k, n, nd_) = -Jk.transpose() * W_;
    for (int a = 0; a < pd; ++a) {
      if (planned[k] || a != normal) {  // J v̇ − η = −J̇v
        p.A_eq.block(eq, 0, 1, n) = Jk.row(a);
        p.A_eq(eq, eta++) = -1.0;
        p.b_eq(eq++) = -Jdv_c(pd * k + a);
      } else {  // unplanned normal row: J_n v̇ ≥ −J̇_n v
        p.C.block(in, 0, 1, n) = Jk.row(a);
        p.c_lo(in++) = -Jdv_c(pd * k + a);
      }
    }
  }
  p.x_lo.setConstant(N, -kInf);
  p.x_hi.setConstant(N, kInf);
  p.x_lo.segment(iu, m) = -model_.torque_limit;
  p.x_hi.segment(iu, m) = model_.torque_limit;
  p.x_lo.segment(ib, nd_ * nc).setZero();
}

void QpController::scaleProblem() {
  // z = D z̃ with D_ii = 1/√H_ii where H_ii > 0 (u, β, η), 1 elsewhere (v̇, λ_L).
  const qp::Problem& f = full_;
  qp::Problem& p = scaled_;
  const VectorXd h = f.H.diagonal();
  scale_ = (h.array() > 0.0).select(h.cwiseSqrt().cwiseInverse(), 1.0);
  p.H = scale_.asDiagonal() * f.H * scale_.asDiagonal();
  p.g = scale_.cwiseProduct(f.g);
  p.A_eq = f.A_eq * scale_.asDiagonal();
  p.b_eq = f.b_eq;
  p.C = f.C * scale_.asDiagonal();
  p.c_lo = f.c_lo;
  p.c_hi = f.c_hi;
  p.x_lo = f.x_lo.cwiseQuotient(scale_);
  p.x_hi = f.x_hi.cwiseQuotient(scale_);
}

void QpController::formSolverProblem() {
  scaleProblem();
  const qp::Problem& f = scaled_;
  qp::Problem& p = problem_;
  const int ne = model_.nv() + loop_rows_.rank();  // (v̇, λ_L) and the dynamics and loop rows
  if (options_.eliminate_dynamics) {
    // z = (x_e, y): x_e = a + G y from the first ne equality rows [E_e E_y].
    const int N = f.numVariables(), ny = N - ne, m2 = f.numEqualities() - ne;
    lu_.compute(f.A_eq.topLeftCorner(ne, ne));
    elim_a_ = lu_.solve(f.b_eq.head(ne));
    elim_G_ = -lu_.solve(f.A_eq.topRightCorner(ne, ny));
    p.H = f.H.bottomRightCorner(ny, ny);  // H_ee = 0, H_ey = 0
    p.g = f.g.tail(ny);
    p.g.noalias() += elim_G_.transpose() * f.g.head(ne);
    p.A_eq = f.A_eq.bottomRightCorner(m2, ny);
    p.A_eq.noalias() += f.A_eq.bottomLeftCorner(m2, ne) * elim_G_;
    p.b_eq = f.b_eq.tail(m2);
    p.b_eq.noalias() -= f.A_eq.bottomLeftCorner(m2, ne) * elim_a_;
    p.C = f.C.rightCols(ny);
    p.C.noalias() += f.C.leftCols(ne) * elim_G_;
    p.c_lo = f.c_lo;
    p.c_lo.noalias() -= f.C.leftCols(ne) * elim_a_;
    p.c_hi = f.c_hi;
    p.x_lo = f.x_lo.tail(ny);
    p.x_hi = f.x_hi.tail(ny);
    return;
  }
  // The augmented form: H + ρ ÂᵀÂ, g − ρ Âᵀb̂ on the normalised equality rows.
  p = f;
  row_scale_ = f.A_eq.rowwise().norm().cwiseMax(std::numeric_limits<double>::min()).cwiseInverse();
  A_hat_.noalias() = row_scale_.asDiagonal() * f.A_eq;
  const double rho = std::max(1.0, f.H.diagonal().maxCoeff());
  p.H.noalias() += rho * A_hat_.transpose() * A_hat_;
  p.g.noalias() -= rho * A_hat_.transpose() * row_scale_.cwiseProduct(f.b_eq);
}

ControlStep QpController::step(double t, const VectorXd& x) {
  const char* where = "QpController::step";
  checkSize(where, "x", x.size(), model_.nx());
  checkFinite(where, "x", x);
  if (!std::isfinite(t) || t < plan_.startTime() - 1e-12) {
    std::ostringstream os;
    os << where << ": argument 't' = " << t << " is not finite or before the plan's start " << plan_.startTime();
    throw ArgumentError(os.str());
  }
  const int n = model_.nv();
  const VectorXd q = x.head(n), v = x.tail(n);
  multibody::forwardKinematics(model_, data_, q, v);

  // Every point in touch and not separating enters the QP.
  const int num_contacts = static_cast<int>(model_.contacts.size());
  std::vector<bool> touching(num_contacts, false);
  std::vector<Eigen::Vector3d> p_W(num_contacts);
  for (int c = 0; c < num_contacts; ++c) {
    const multibody::PointOnBody& C = model_.contacts[c];
    p_W[c] = multibody::pointPosition(data_, C);
    const Eigen::Vector3d v_W = multibody::pointVelocity<double>(data_.V_W[C.body], p_W[c]);
    touching[c] = options_.terrain.gap(p_W[c]) <= options_.contact_gap_tolerance && v_W(2) <= options_.separation_velocity;
  }
  const Choice choice = chooseMode(t, touching);
  ControlStep out;
  out.plan_mode = choice.mode;
  out.t_eval = choice.t_eval;
  out.timing = choice.timing;
  for (int c = 0; c < num_contacts; ++c) {
    if (!touching[c]) continue;
    out.contacts.push_back(c);
    out.planned.push_back(contains(mode_contacts_[choice.mode], c));
  }

  const trajectory::Mode& mode = plan_.mode(choice.mode);
  const lqr::TvlqrSolution& lqr = lqr_[choice.mode];
  VectorXd x0 = mode.state.value(choice.t_eval);
  if (options_.track_foothold_offset) x0 = shiftToFootholds(std::move(x0), p_W, out);
  const VectorXd u0 = mode.input.value(choice.t_eval);
  const MatrixXd S = lqr.costToGoMatrix(choice.t_eval);
  out.x_err = x - x0;
  out.cost_to_go = out.x_err.dot(S * out.x_err);
  out.u_lqr = u0 - lqr.gain(choice.t_eval) * out.x_err;
  buildProblem(q, v, S.bottomRows(n) * out.x_err, u0, out.contacts, out.planned);
  formSolverProblem();

  const bool warm = options_.warm_start && warm_valid_ && out.contacts == warm_contacts_ && out.planned == warm_planned_;
  const qp::Result r = qp::solve(problem_, options_.qp, warm ? &warm_ : nullptr, qp_ws_);
  out.status = statusFromQp(r.status);
  out.qp_iterations = r.iterations;
  out.warm_started = warm;
  if (!out.ok()) {
    std::ostringstream os;
    os << where << " at t = " << t << ": the QP of eq. (24) (" << full_.numVariables() << " variables, "
       << out.contacts.size() << " contacts in touch, plan mode '" << mode.name << "' " << toString(out.timing)
       << ") is " << qp::toString(r.status) << ": " << r.message;
    out.message = os.str();
    warm_valid_ = false;
    return out;
  }
  warm_ = r.active_set;
  warm_valid_ = true;
  warm_contacts_ = out.contacts;
  warm_planned_ = out.planned;

  const int m = model_.nu(), rL = loop_rows_.rank(), nb = nd_ * static_cast<int>(out.contacts.size());
  VectorXd z(full_.numVariables());  // first z̃ (the scaled variables), then z = D z̃
  if (options_.eliminate_dynamics) {
    z.tail(r.x.size()) = r.x;
    z.head(n + rL) = elim_a_ + elim_G_ * r.x;
  } else {
    z = r.x;
  }
  z = scale_.cwiseProduct(z);
  // η is the slip acceleration J v̇ + J̇v of the returned v̇ (each no-slip row
  // has its own η entry with coefficient −1): take it from v̇ exactly, a
  // correction of the QP's round-off (README: measured 3e-9 … 8e-5 m/s²).
  const int n_eta = full_.numEqualities() - (n + rL);
  if (n_eta > 0) z.tail(n_eta) += full_.A_eq.bottomRows(n_eta) * z - full_.b_eq.tail(n_eta);
  out.vdot = z.head(n);
  out.lambda_loop = z.segment(n, rL);
  out.u = z.segment(n + rL, m);
  out.beta = z.segment(n + m + rL, nb);
  out.eta = z.tail(z.size() - (n + m + rL + nb));
  const int pd = model_.pointDim();
  out.contact_force.resize(pd * static_cast<Eigen::Index>(out.contacts.size()));
  for (size_t k = 0; k < out.contacts.size(); ++k)
    out.contact_force.segment(pd * k, pd) = W_ * out.beta.segment(nd_ * k, nd_);
  return out;
}

}  // namespace dircon::control
