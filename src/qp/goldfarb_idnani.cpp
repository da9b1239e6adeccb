#include "qp/goldfarb_idnani.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <Eigen/Cholesky>
#include <Eigen/Householder>
#include <Eigen/QR>
#include <Eigen/Jacobi>

namespace dircon::qp::detail {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
/// refineOnFace() calls allowed per solve before a residual is a numerical error.
constexpr int kMaxRefinements = 5;

std::string describe(const Constraint& c) {
  std::ostringstream os;
  switch (c.kind) {
    case Constraint::Kind::kEqRow: os << "equality row " << c.index << " of A_eq"; break;
    case Constraint::Kind::kRow:
      os << (c.equality ? "equality" : c.sign > 0 ? "lower side of" : "upper side of") << " row " << c.index << " of C";
      break;
    case Constraint::Kind::kBound:
      os << (c.equality ? "fixed" : c.sign > 0 ? "lower bound of" : "upper bound of") << " variable " << c.index;
      break;
  }
  return os.str();
}

}  // namespace

// ---------------------------------------------------------------- StandardForm

void StandardForm::assign(const Problem& p, double tol) {
  n = p.numVariables();
  const int m_eq = p.numEqualities(), m_in = p.numInequalities();
  Ne.resize(n, m_eq);
  Nr.resize(n, m_in);
  row_lower.assign(m_in, -1);
  row_upper.assign(m_in, -1);
  bound_lower.assign(p.hasBounds() ? n : 0, -1);
  bound_upper.assign(p.hasBounds() ? n : 0, -1);
  cons.clear();
  infeasible.clear();
  ineq_.clear();
  std::vector<Constraint>& ineq = ineq_;
  auto push = [&](Constraint c, std::vector<int>* lower_id, std::vector<int>* upper_id) {
    auto& list = c.equality ? cons : ineq;
    list.push_back(c);
    const int id = static_cast<int>(list.size()) - 1;
    // Inequality ids are shifted by the number of equalities below.
    if (c.equality) {
      (*lower_id)[c.index] = -2 - id;  // marks "equality", resolved below
    } else if (c.sign > 0) {
      (*lower_id)[c.index] = id;
    } else {
      (*upper_id)[c.index] = id;
    }
  };
  std::vector<int> eq_dummy(m_eq, -1);
  for (int i = 0; i < m_eq; ++i) {
    const double s = p.A_eq.row(i).norm();
    if (s == 0.0) {
      Ne.col(i).setZero();
      if (std::abs(p.b_eq(i)) > tol * (1 + std::abs(p.b_eq(i))) && infeasible.empty())
        infeasible = "row " + std::to_string(i) + " of A_eq is zero but b_eq(" + std::to_string(i) + ") is not";
      continue;
    }
    Ne.col(i) = p.A_eq.row(i).transpose() / s;
    push({Constraint::Kind::kEqRow, i, 1.0, p.b_eq(i) / s, s, true}, &eq_dummy, nullptr);
  }
  for (int i = 0; i < m_in; ++i) {
    const double s = p.C.row(i).norm(), lo = p.c_lo(i), hi = p.c_hi(i);
    if (s == 0.0) {
      Nr.col(i).setZero();
      if ((lo > tol * (1 + std::abs(lo)) || hi < -tol * (1 + std::abs(hi))) && infeasible.empty())
        infeasible = "row " + std::to_string(i) + " of C is zero but 0 is outside [c_lo, c_hi] there";
      continue;
    }
    Nr.col(i) = p.C.row(i).transpose() / s;
    if (lo == hi) {
      push({Constraint::Kind::kRow, i, 1.0, lo / s, s, true}, &row_lower, &row_upper);
      continue;
    }
    if (std::isfinite(lo)) push({Constraint::Kind::kRow, i, 1.0, lo / s, s, false}, &row_lower, &row_upper);
    if (std::isfinite(hi)) push({Constraint::Kind::kRow, i, -1.0, -hi / s, s, false}, &row_lower, &row_upper);
  }
  for (int i = 0; i < static_cast<int>(bound_lower.size()); ++i) {
    const double lo = p.x_lo(i), hi = p.x_hi(i);
    if (lo == hi) {
      push({Constraint::Kind::kBound, i, 1.0, lo, 1.0, true}, &bound_lower, &bound_upper);
      continue;
    }
    if (std::isfinite(lo)) push({Constraint::Kind::kBound, i, 1.0, lo, 1.0, false}, &bound_lower, &bound_upper);
    if (std::isfinite(hi)) push({Constraint::Kind::kBound, i, -1.0, -hi, 1.0, false}, &bound_lower, &bound_upper);
  }
  num_equalities = static_cast<int>(cons.size());
  // Ids: equalities 0..num_equalities-1, inequalities after them.
  auto resolve = [&](std::vector<int>& ids) {
    for (int& id : ids) {
      if (id <= -2) id = -2 - id;             // equality id
      else if (id >= 0) id += num_equalities;  // inequality id
    }
  };
  resolve(row_lower);
  resolve(row_upper);
  resolve(bound_lower);
  resolve(bound_upper);
  for (int i = 0; i < m_in; ++i)
    if (row_lower[i] >= 0 && row_lower[i] < num_equalities) row_upper[i] = row_lower[i];
  for (int i = 0; i < static_cast<int>(bound_lower.size()); ++i)
    if (bound_lower[i] >= 0 && bound_lower[i] < num_equalities) bound_upper[i] = bound_lower[i];
  cons.insert(cons.end(), ineq.begin(), ineq.end());
}

double StandardForm::dot(const Constraint& c, const Eigen::VectorXd& v) const {
  switch (c.kind) {
    case Constraint::Kind::kEqRow: return c.sign * Ne.col(c.index).dot(v);
    case Constraint::Kind::kRow: return c.sign * Nr.col(c.index).dot(v);
    case Constraint::Kind::kBound: return c.sign * v(c.index);
  }
  return 0.0;
}

void StandardForm::jacobianTimesNormal(const Constraint& c, const Eigen::MatrixXd& J, Eigen::VectorXd& d) const {
  switch (c.kind) {
    case Constraint::Kind::kEqRow: d.noalias() = c.sign * (J.transpose() * Ne.col(c.index)); return;
    case Constraint::Kind::kRow: d.noalias() = c.sign * (J.transpose() * Nr.col(c.index)); return;
    case Constraint::Kind::kBound: d = c.sign * J.row(c.index).transpose(); return;
  }
}

void StandardForm::normal(const Constraint& c, Eigen::VectorXd& out) const {
  switch (c.kind) {
    case Constraint::Kind::kEqRow: out = c.sign * Ne.col(c.index); return;
    case Constraint::Kind::kRow: out = c.sign * Nr.col(c.index); return;
    case Constraint::Kind::kBound: out.setZero(n); out(c.index) = c.sign; return;
  }
}

void StandardForm::augmentWithEqualities(double rho, Eigen::MatrixXd& H, Eigen::VectorXd& g) const {
  Eigen::VectorXd nrm(n);
  for (int k = 0; k < num_equalities; ++k) {
    const Constraint& c = cons[k];
    normal(c, nrm);
    H.noalias() += rho * nrm * nrm.transpose();
    g -= rho * c.rhs * nrm;
  }
}

std::vector<int> StandardForm::idsOf(const ActiveSet& warm) const {
  std::vector<int> ids;
  auto collect = [&](const std::vector<Side>& sides, const std::vector<int>& lower, const std::vector<int>& upper) {
    for (size_t i = 0; i < sides.size() && i < lower.size(); ++i) {
      const int id = sides[i] == Side::kLower ? lower[i] : sides[i] == Side::kUpper ? upper[i] : -1;
      if (id >= num_equalities) ids.push_back(id);
    }
  };
  collect(warm.rows, row_lower, row_upper);
  collect(warm.bounds, bound_lower, bound_upper);
  return ids;
}

// ---------------------------------------------------------------- GoldfarbIdnani

void GoldfarbIdnani::bind(const StandardForm& form, const Settings& settings) {
  form_ = &form;
  settings_ = &settings;
  n_ = form.n;
}

bool GoldfarbIdnani::factor(const Eigen::MatrixXd& H) {
  llt_.compute(H);
  if (llt_.info() != Eigen::Success) return false;
  const auto diag = llt_.matrixLLT().diagonal();
  if (!(diag.minCoeff() > 1e-7 * diag.maxCoeff())) return false;
  H_ = &H;
  // J₀ = L⁻ᵀ: solve Lᵀ J₀ = I in place.
  J0_.setIdentity(n_, n_);
  llt_.matrixU().solveInPlace(J0_);
  return true;
}

double GoldfarbIdnani::directions(const Constraint& c) {
  form_->jacobianTimesNormal(c, J_, d_);
  const int m = n_ - q_;
  z_.noalias() = J_.rightCols(m) * d_.tail(m);
  r_ = R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>().solve(d_.head(q_));
  d_norm_ = d_.norm();
  return d_.tail(m).norm();
}

void GoldfarbIdnani::add(int id, double multiplier) {
  // One Householder reflection P (m×m, m = n − q) with P d₂ = β e₁; then
  // J₂ ← J₂P keeps JᵀHJ = I and makes J₂ᵀn_p = β e₁, the new column of R.
  const int m = n_ - q_;
  if (m > 1) {
    double tau, beta;
    Eigen::VectorXd& essential = householder_essential_;
    essential.resize(m - 1);
    d_.tail(m).makeHouseholder(essential, tau, beta);
    householder_workspace_.resize(n_);
    J_.rightCols(m).applyHouseholderOnTheRight(essential, tau, householder_workspace_.data());
    d_(q_) = beta;
    d_.tail(m - 1).setZero();
  }
  R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
  u_(q_) = multiplier;
  active_.push_back(id);
  is_active_[id] = 1;
  ++q_;
}

void GoldfarbIdnani::drop(int l) {
  is_active_[active_[l]] = 0;
  active_.erase(active_.begin() + l);
  for (int k = l; k < q_ - 1; ++k) {
    R_.col(k).head(k + 2) = R_.col(k + 1).head(k + 2);
    u_(k) = u_(k + 1);
  }
  --q_;
  R_.col(q_).setZero();
  Eigen::JacobiRotation<double> G;
  for (int j = l; j < q_; ++j) {
    double rr;
    G.makeGivens(R_(j, j), R_(j + 1, j), &rr);
    R_(j, j) = rr;
    R_(j + 1, j) = 0.0;
    if (j + 1 < q_) R_.block(j, j + 1, 2, q_ - j - 1).applyOnTheLeft(0, 1, G.adjoint());
    J_.applyOnTheRight(j, j + 1, G);
  }
}

void GoldfarbIdnani::faceMinimiser(const Eigen::VectorXd& g) {
  // x = J₁R⁻ᵀb_A − J₂J₂ᵀg,  u = R⁻¹J₁ᵀ(Hx + g).
  Eigen::VectorXd b(q_);
  for (int j = 0; j < q_; ++j) b(j) = form_->cons[active_[j]].rhs;
  const auto R = R_.topLeftCorner(q_, q_).triangularView<Eigen::Upper>();
  const int m = n_ - q_;
  const Eigen::VectorXd a = R.transpose().solve(b);
  x_.noalias() = J_.leftCols(q_) * a;
  x_.noalias() -= J_.rightCols(m) * (J_.rightCols(m).transpose() * g);
  Eigen::VectorXd grad = g;
  grad.noalias() += *H_ * x_;
  u_.head(q_) = R.solve(J_.leftCols(q_).transpose() * grad);
}

void GoldfarbIdnani::refineOnFace(const Eigen::VectorXd& g) {
  ++refinements_;
  const int q = q_, m = n_ - q_;
  face_normals_.resize(n_, q);
  Eigen::VectorXd b(q), col(n_);
  for (int j = 0; j < q; ++j) {
    const Constraint& c = form_->cons[active_[j]];
    form_->normal(c, col);
    face_normals_.col(j) = col;
    b(j) = c.rhs;
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(face_normals_);
  const Eigen::MatrixXd Q = qr.householderQ();
  const auto R0 = qr.matrixQR().topLeftCorner(q, q).triangularView<Eigen::Upper>();
  // The point of the face nearest 0, with one refinement step of N_Aᵀx = b_A.
  Eigen::VectorXd x = Q.leftCols(q) * R0.transpose().solve(b);
  x.noalias() += Q.leftCols(q) * R0.transpose().solve(b - face_normals_.transpose() * x);
  if (m > 0) {
    const Eigen::MatrixXd Q2 = Q.rightCols(m);
    const Eigen::MatrixXd H2 = Q2.transpose() * (*H_) * Q2;
    const Eigen::VectorXd rhs = -(Q2.transpose() * (g + (*H_) * x));
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H2);  // definite: Q₂ᵀHQ₂ with H ≻ 0
    x.noalias() += Q2 * ldlt.solve(rhs);
  }
  x_ = x;
  Eigen::VectorXd grad = g;
  grad.noalias() += *H_ * x_;
  u_.head(q) = R0.solve(Q.leftCols(q).transpose() * grad);
}

double GoldfarbIdnani::activeResidual() const {
  double worst = 0.0;
  for (int id = 0; id < static_cast<int>(form_->cons.size()); ++id) {
    if (id >= form_->num_equalities && !is_active_[id]) continue;
    const Constraint& c = form_->cons[id];
    worst = std::max(worst, std::abs(form_->dot(c, x_) - c.rhs) / (1.0 + std::abs(c.rhs)));
  }
  return worst;
}

int GoldfarbIdnani::releaseNegativeMultipliers(const Eigen::VectorXd& g, double tol, bool refined) {
  const auto& cons = form_->cons;
  int drops = 0;
  for (;;) {
    int worst = -1;
    double most_negative = -tol;
    for (int j = 0; j < q_; ++j)
      if (!cons[active_[j]].equality && u_(j) < most_negative) most_negative = u_(worst = j);
    if (worst < 0) return drops;
    drop(worst);
    if (refined) refineOnFace(g);
    else faceMinimiser(g);
    ++drops;
  }
}

std::vector<int> GoldfarbIdnani::activeInequalities() const {
  std::vector<int> ids;
  for (int id : active_)
    if (!form_->cons[id].equality) ids.push_back(id);
  return ids;
}

void GoldfarbIdnani::reset(const Eigen::VectorXd& g) {
  J_ = J0_;
  R_.setZero(n_, n_);
  u_.setZero(n_);
  d_.resize(n_);
  x_ = llt_.solve(-g);
  active_.clear();
  is_active_.assign(form_->cons.size(), 0);
  q_ = 0;
  iterations_ = warm_changes_ = refinements_ = 0;
  message_.clear();
}

bool GoldfarbIdnani::addAsEquality(int id) {
  const Constraint& c = form_->cons[id];
  const double d2 = directions(c);
  if (!(d2 > settings_->dependency_tol * d_norm_)) return false;
  const double t = -(form_->dot(c, x_) - c.rhs) / (d2 * d2);
  x_ += t * z_;
  u_.head(q_) -= t * r_;
  add(id, t);
  return true;
}

bool GoldfarbIdnani::addEqualities() {
  const auto& cons = form_->cons;
  for (int id = 0; id < form_->num_equalities; ++id) {
    if (addAsEquality(id)) continue;
    const Constraint& c = cons[id];
    const double residual = form_->dot(c, x_) - c.rhs;
    if (std::abs(residual) > settings_->feasibility_tol * (1 + std::abs(c.rhs))) {
      std::ostringstream os;
      os << "the equalities are inconsistent: " << describe(c)
         << " depends linearly on the previous ones but misses them by " << residual * c.scale;
      message_ = os.str();
      return false;
    }
  }
  return true;
}

int GoldfarbIdnani::mostViolated() {
  const auto& cons = form_->cons;
  const double ftol = settings_->feasibility_tol;
  Nr_x_.noalias() = form_->Nr.transpose() * x_;
  int p = -1;
  double most_violated = 0.0;
  for (int id = form_->num_equalities; id < static_cast<int>(cons.size()); ++id) {
    if (is_active_[id]) continue;
    const Constraint& c = cons[id];
    const double nx = c.kind == Constraint::Kind::kRow ? c.sign * Nr_x_(c.index) : c.sign * x_(c.index);
    const double s = nx - c.rhs;
    if (s < -ftol * (1 + std::abs(c.rhs)) && s < most_violated) {
      most_violated = s;
      p = id;
    }
  }
  return p;
}

std::optional<Status> GoldfarbIdnani::checkActiveFace(const Eigen::VectorXd& g) {
  // Every inactive side holds; the active ones must hold too (issue 23).
  const double ftol = settings_->feasibility_tol;
  const double residual = activeResidual();
  if (!(residual > ftol)) return Status::kOptimal;
  if (refinements_ >= kMaxRefinements) {
    std::ostringstream os;
    os << "numerical error: after " << refinements_ << " refinements of the minimiser on the active face the "
       << "active constraints still have a residual of " << residual
       << " (normalised rows, relative to 1 + |b|; feasibility_tol " << ftol
       << "): H is too ill-conditioned for this tolerance";
    message_ = os.str();
    return Status::kNumericalError;
  }
  refineOnFace(g);
  iterations_ += releaseNegativeMultipliers(g, settings_->dependency_tol, true);
  return std::nullopt;
}

std::optional<Status> GoldfarbIdnani::addViolated(int p, int max_iterations) {
  const auto& cons = form_->cons;
  const Constraint& cp = cons[p];
  double u_p = 0.0;
  for (;;) {
    if (iterations_ >= max_iterations) {
      message_ = "iteration limit " + std::to_string(max_iterations) + " reached";
      return Status::kMaxIterations;
    }
    const double d2 = directions(cp);
    // Partial (dual) step length: the first active inequality whose multiplier reaches 0.
    double t1 = kInf;
    int l = -1;
    const double r_tol = 1e-14 * std::max(1.0, q_ > 0 ? r_.cwiseAbs().maxCoeff() : 0.0);
    for (int j = 0; j < q_; ++j) {
      if (cons[active_[j]].equality || !(r_(j) > r_tol)) continue;
      const double t = std::max(0.0, u_(j)) / r_(j);  // u_j ≥ 0 up to round-off
      if (t < t1) {
        t1 = t;
        l = j;
      }
    }
    const bool full_step_possible = d2 > settings_->dependency_tol * d_norm_;
    if (!full_step_possible) {
      if (l < 0) {
        std::ostringstream os;
        os << "infeasible: the " << describe(cp)
           << " cannot be met together with the active constraints (" << q_ << " active)";
        message_ = os.str();
        return Status::kInfeasible;
      }
      u_.head(q_) -= t1 * r_;
      u_p += t1;
      drop(l);
      ++iterations_;
      continue;
    }
    const double s = form_->dot(cp, x_) - cp.rhs;
    const double t2 = -s / (d2 * d2);
    const double t = std::min(t1, t2);
    x_ += t * z_;
    u_.head(q_) -= t * r_;
    u_p += t;
    ++iterations_;
    if (t2 <= t1) {
      add(p, u_p);
      return std::nullopt;
    }
    drop(l);
  }
}

Status GoldfarbIdnani::solve(const Eigen::VectorXd& g, const std::vector<int>& warm, int max_iterations) {
  const auto& cons = form_->cons;
  reset(g);
  // 1. Equalities, then the warm-start constraints as if they were equalities.
  if (!addEqualities()) return Status::kInfeasible;
  for (int id : warm) {
    if (id < form_->num_equalities || id >= static_cast<int>(cons.size()) || is_active_[id]) continue;
    if (addAsEquality(id)) ++warm_changes_;
  }
  // Release warm-start constraints with negative multipliers, most negative first.
  warm_changes_ += releaseNegativeMultipliers(g, 0.0, false);

  // 2. Main loop: add the most violated inequality until none is violated.
  Nr_x_.resize(form_->Nr.cols());
  for (;;) {
    const int p = mostViolated();
    const std::optional<Status> stop = p < 0 ? checkActiveFace(g) : addViolated(p, max_iterations);
    if (stop) return *stop;
  }
}

}  // namespace dircon::qp::detail
