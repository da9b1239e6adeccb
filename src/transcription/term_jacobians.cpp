// Chain-rule evaluate() of the dynamics terms. Values come from the
// templated eval<double>() (the reference), except the acceleration cost's
// alongside its Jacobian, which reuses the cached f̄ of its two knots; the
// Jacobian is assembled here from the blocks of fast_jacobians.h. Notation: n = nv, K = 2n + m + d
// knot variables, z the term's local variables.
#include "transcription/collocation_defect.h"
#include "transcription/collocation_guards.h"
#include "transcription/costs.h"
#include "transcription/fast_jacobians.h"
#include "transcription/manifold_constraints.h"

#include "common/error.h"

namespace dircon::transcription {
using Eigen::MatrixXd;
using Eigen::VectorXd;

CollocationDefect::CollocationDefect(const multibody::Model& model, const multibody::ConstraintSet& set,
                                     DefectKind kind, bool free_time_step, double h_fixed,
                                     std::shared_ptr<KnotDynamicsCache> knot_cache, std::vector<int> slack_rows)
    : model_(model), set_(set), kind_(kind), free_h_(free_time_step), h_(h_fixed), ws_(model),
      knots_(knot_cache ? std::move(knot_cache) : std::make_shared<KnotDynamicsCache>()), n_(model.nv()),
      m_(model.nu()), d_(multibody::constraintRows(model, set)), slack_(std::move(slack_rows)) {
  if (slack_.empty()) {
    for (int i = 0; i < d_; ++i) slack_.push_back(i);
  } else if (kind_ != DefectKind::kDircon) {
    throw ArgumentError("CollocationDefect: slack_rows are for the DIRCON defect only");
  }
  for (size_t i = 0; i < slack_.size(); ++i)
    if (slack_[i] < 0 || slack_[i] >= d_ || (i > 0 && slack_[i] <= slack_[i - 1]))
      throw ArgumentError("CollocationDefect: slack_rows must be increasing rows in [0, " + std::to_string(d_) +
                          "), got row " + std::to_string(slack_[i]) + " at position " + std::to_string(i));
  ds_ = static_cast<int>(slack_.size());
}

void CollocationDefect::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  if (!reduced()) return evaluateFull(z, value, jac);
  // Chain rule through the scatter λ̄ = E_S λ̄_S, γ̄ = E_S γ̄_S: the columns of the selected rows.
  const int K = knotVars();
  MatrixXd full_jac;
  evaluateFull(expandSlack<double>(z), value, jac ? &full_jac : nullptr);
  if (!jac) return;
  jac->resize(2 * n_, vars());
  jac->leftCols(2 * K) = full_jac.leftCols(2 * K);
  for (int i = 0; i < ds_; ++i) {
    jac->col(2 * K + i) = full_jac.col(2 * K + slack_[i]);
    jac->col(2 * K + ds_ + i) = full_jac.col(2 * K + d_ + slack_[i]);
  }
  if (free_h_) jac->col(vars() - 1) = full_jac.col(full_jac.cols() - 1);
}

void CollocationDefect::evaluateFull(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  evalFull(z, out);
  value = out;
  if (!jac) return;
  const int n = n_, K = knotVars(), nz = static_cast<int>(z.size());
  const int h_col = free_h_ ? nz - 1 : -1;
  const double h = free_h_ ? z(nz - 1) : h_;
  MatrixXd& Jz = *jac;
  Jz.setZero(2 * n, nz);
  if (kind_ == DefectKind::kBackwardEuler) {
    // [q1 − q0 − h v1;  v1 − v0 − h f̄(x1, u1, λ1)]
    const KnotDynamics& k1 = knots_->get(model_, ws_.deriv, set_, z.segment(K, K));
    for (int i = 0; i < 2 * n; ++i) {
      Jz(i, i) = -1.0;
      Jz(i, K + i) = 1.0;
    }
    for (int i = 0; i < n; ++i) Jz(i, K + n + i) -= h;
    Jz.block(n, K, n, K) -= h * k1.D;
    if (h_col >= 0) {
      Jz.col(h_col).head(n) = -z.segment(K + n, n);
      Jz.col(h_col).tail(n) = -k1.vdot;
    }
    return;
  }
  // ḡ = ẋ_s − [v_c + J(q_c)ᵀγ̄; f̄_c]   (eq. 8; γ̄ term only for DIRCON)
  const bool dircon = kind_ == DefectKind::kDircon && d_ > 0;
  const VectorXd gamma = dircon ? VectorXd(z.segment(2 * K + d_, d_)) : VectorXd();
  hermiteSegmentJacobian(model_, ws_.deriv, set_, *knots_, z, h, h_col, dircon ? &gamma : nullptr, false, seg_);
  Jz.topRows(n) = seg_.dxdot_s.topRows(n) - seg_.dx_c.bottomRows(n);
  Jz.bottomRows(n) = seg_.dxdot_s.bottomRows(n) - seg_.dfbar_c;
  if (dircon) {
    // ∂(J(q_c)ᵀγ̄)/∂z = G ∂q_c/∂z + J(q_c)ᵀ ∂γ̄/∂z
    Jz.topRows(n).noalias() -= seg_.mid.dJTgamma_dq * seg_.dx_c.topRows(n);
    Jz.block(0, 2 * K + d_, n, d_) -= seg_.mid.J.transpose();
  }
}

void MidpointAcceleration::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  if (!jac) return;
  const int nz = vars();
  const int h_col = free_h_ ? nz - 1 : -1;
  const double h = free_h_ ? z(nz - 1) : h_;
  hermiteSegmentJacobian(model_, ws_.deriv, set_, *knots_, z, h, h_col, nullptr, true, seg_);
  // r(x_c, f̄_c) (accelerationResidual):  ∂r/∂z = R ∂x_c/∂z + J ∂f̄_c/∂z.
  const MatrixXd R = accelerationResidualJacobian(seg_.mid, targets_, a_);
  const MatrixXd& J = seg_.mid.J;
  jac->resize(rows(), nz);
  for (int i = 0; i < rows(); ++i) {
    jac->row(i).noalias() = R.row(i) * seg_.dx_c;
    jac->row(i).noalias() += J.row(targets_[i].row) * seg_.dfbar_c;
  }
}

void AccelerationConstraint::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  if (!jac) return;
  const int n = model_.nv();
  const KnotDynamics& kd = knots_->get(model_, ws_.deriv, set_, z);
  // r(x, f̄) (accelerationResidual):  ∂r/∂(x, u, λ) = [R 0 0] + J D.
  const MatrixXd R = accelerationResidualJacobian(kd, targets_, a_);
  const MatrixXd& J = kd.J;
  jac->resize(rows(), vars());
  for (int i = 0; i < rows(); ++i) {
    jac->row(i).noalias() = J.row(targets_[i].row) * kd.D;
    jac->row(i).head(2 * n) += R.row(i);
  }
}

void AccelerationCost::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  if (!jac) {
    multibody::VecX<double> out;
    eval(z, out);
    value = out;
    return;
  }
  // c = w h (w0 |a0|² + wc |a_c|² + w1 |a1|²), a_c = 3/(2h)(v1 − v0) − ¼(a0 + a1):
  //   ∂a_i/∂z_i = D_i,  ∂a_c/∂z_k = −3/(2h) E_v − ¼ D_0,  ∂a_c/∂z_{k+1} = 3/(2h) E_v − ¼ D_1,
  //   ∂a_c/∂h = −3/(2h²)(v1 − v0)   (E_v selects v from a knot's variables).
  // The value is formed from the knots' f̄ of the cache (the same f̄ as
  // eval's forwardDynamics, computed once instead of twice more).
  const int n = model_.nv(), K = knotVars();
  const auto [k0, k1] = cachedKnots(z);
  const double h = step<double>(z);
  const VectorXd dv = z.segment(K + n, n) - z.segment(n, n);
  const VectorXd ac = (1.5 / h) * dv - 0.25 * (k0.vdot + k1.vdot);
  value.resize(1);
  value(0) = w_ * h * (rule_.w0 * k0.vdot.squaredNorm() + rule_.wc * ac.squaredNorm() + rule_.w1 * k1.vdot.squaredNorm());
  const double s = w_ * h;
  jac->setZero(1, vars());
  // gradient of Σ w_i |a_i|² wrt the a's, then through the chain.
  const Eigen::RowVectorXd g0 = 2.0 * s * rule_.w0 * k0.vdot.transpose();
  const Eigen::RowVectorXd g1 = 2.0 * s * rule_.w1 * k1.vdot.transpose();
  const Eigen::RowVectorXd gc = 2.0 * s * rule_.wc * ac.transpose();
  jac->leftCols(K).noalias() = (g0 - 0.25 * gc) * k0.D;
  jac->middleCols(K, K).noalias() = (g1 - 0.25 * gc) * k1.D;
  jac->middleCols(n, n) -= (1.5 / h) * gc;
  jac->middleCols(K + n, n) += (1.5 / h) * gc;
  if (free_h_)
    (*jac)(0, 2 * K) = value(0) / h + gc.dot((-1.5 / (h * h)) * dv);
}

void QuadraticSegmentCost::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  // c = w h (w0 y0ᵀRy0 + wc ycᵀRyc + w1 y1ᵀRy1), y_c explicit or ½(y0 + y1).
  const int p = static_cast<int>(R_.size());
  const int nz = vars();
  const double h = free_h_ ? z(nz - 1) : h_;
  const int pc = static_cast<int>(R_mid_.size());
  const auto y0 = z.segment(0, p), y1 = z.segment(p, p);
  const VectorXd yc = explicit_mid_ ? VectorXd(z.segment(2 * p, pc)) : VectorXd(0.5 * (y0 + y1));
  const VectorXd& Rc = explicit_mid_ ? R_mid_ : R_;
  auto quad = [&](const VectorXd& y, const VectorXd& R) { return y.dot(R.cwiseProduct(y)); };
  const double inner = rule_.w0 * quad(y0, R_) + rule_.wc * quad(yc, Rc) + rule_.w1 * quad(y1, R_);
  value.resize(1);
  value(0) = w_ * h * inner;
  if (!jac) return;
  const double s = 2.0 * w_ * h;
  jac->setZero(1, nz);
  const VectorXd gc = s * rule_.wc * Rc.cwiseProduct(yc);
  jac->leftCols(p) = (s * rule_.w0 * R_.cwiseProduct(y0)).transpose();
  jac->middleCols(p, p) = (s * rule_.w1 * R_.cwiseProduct(y1)).transpose();
  if (explicit_mid_) {
    jac->middleCols(2 * p, pc) = gc.transpose();
  } else {
    jac->leftCols(p) += 0.5 * gc.transpose();
    jac->middleCols(p, p) += 0.5 * gc.transpose();
  }
  if (free_h_) (*jac)(0, nz - 1) = w_ * inner;
}

void PositionConstraint::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  if (!jac) return;
  // φ_sel(q) − anchor:  [J_sel  −E] (J = ∂φ/∂q; E selects the row's anchor).
  const int n = model_.nq();
  auto& data = ws_.get<double>();
  multibody::forwardKinematics(model_, data, z.head(n));
  MatrixXd J;
  multibody::constraintKinematics<double>(model_, data, set_, nullptr, &J, nullptr);
  jac->setZero(rows(), vars());
  for (int i = 0; i < rows(); ++i) {
    const RowTarget& t = targets_[i];
    jac->row(i).head(n) = J.row(t.row);
    if (t.anchor >= 0) (*jac)(i, n + t.anchor) = -1.0;
  }
}

void VelocityConstraint::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  const KnotDynamics* kd = jac && knots_ ? knots_->findByPrefix(z) : nullptr;
  if (!kd) {
    evaluateAutodiff(z, value, jac);
    return;
  }
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  // ψ_sel = (J v)_sel:  [∂(Jv)/∂q  J]_sel.
  const int n = model_.nq();
  jac->resize(rows(), vars());
  jac->leftCols(n) = kd->dpsi_dq(rows_, Eigen::all);
  jac->rightCols(n) = kd->J(rows_, Eigen::all);
}

void MidpointVelocity::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  // v_c = ½(v_k + v_{k+1}) + h/8 (a_k − a_{k+1}):
  //   ∂v_c/∂z_k = ½ E_v + h/8 D_k,  ∂v_c/∂z_{k+1} = ½ E_v − h/8 D_{k+1},  ∂v_c/∂h = (a_k − a_{k+1})/8.
  const int n = model_.nv(), K = knotVars();
  const auto [k0, k1] = cachedKnots(z);
  const double h = step<double>(z);
  const VectorXd da = k0.vdot - k1.vdot;
  const VectorXd v_c = 0.5 * (z.segment(n, n) + z.segment(K + n, n)) + (h / 8.0) * da;
  value.resize(rows());
  for (int i = 0; i < rows(); ++i) value(i) = v_c(coordinates_[i]);
  if (!jac) return;
  jac->setZero(rows(), vars());
  for (int i = 0; i < rows(); ++i) {
    const int c = coordinates_[i];
    jac->row(i).head(K) = (h / 8.0) * k0.D.row(c);
    jac->row(i).segment(K, K) = (-h / 8.0) * k1.D.row(c);
    (*jac)(i, n + c) += 0.5;
    (*jac)(i, K + n + c) += 0.5;
    if (free_h_) (*jac)(i, 2 * K) = da(c) / 8.0;
  }
}

}  // namespace dircon::transcription
