// Chain-rule evaluate() of the dynamics terms. Values always come from the
// templated eval<double>() (the reference); only the Jacobian is assembled
// here from the blocks of fast_jacobians.h. Notation: n = nv, K = 2n + m + d
// knot variables, z the term's local variables.
#include "dircon/collocation_defect.h"
#include "dircon/costs.h"
#include "dircon/fast_jacobians.h"
#include "dircon/manifold_constraints.h"

namespace dircon::transcription {
using Eigen::MatrixXd;
using Eigen::VectorXd;

void CollocationDefect::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  if (!jac) return;
  const int n = n_, K = knotVars(), nz = vars();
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
  const int n = n_, nz = vars();
  const int h_col = free_h_ ? nz - 1 : -1;
  const double h = free_h_ ? z(nz - 1) : h_;
  hermiteSegmentJacobian(model_, ws_.deriv, set_, *knots_, z, h, h_col, nullptr, true, seg_);
  // r = J̇v + J f̄_c + 2a J v_c + a² φ at x_c:  ∂r/∂z = R ∂x_c/∂z + J ∂f̄_c/∂z.
  const MatrixXd R = seg_.mid.accelerationResidualJacobian(a_);
  const MatrixXd& J = seg_.mid.J;
  jac->resize(rows(), nz);
  for (int i = 0; i < rows(); ++i) {
    const int r = rows_[i];
    jac->row(i).noalias() = R.row(r) * seg_.dx_c;
    jac->row(i).noalias() += J.row(r) * seg_.dfbar_c;
  }
}

void AccelerationConstraint::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  if (!jac) return;
  const int n = model_.nv();
  const KnotDynamics& kd = knots_->get(model_, ws_.deriv, set_, z);
  // r = J̇v + J f̄ + 2a J v + a² φ:  ∂r/∂(x, u, λ) = [R 0 0] + J D.
  const MatrixXd R = kd.accelerationResidualJacobian(a_);
  const MatrixXd& J = kd.J;
  jac->resize(rows(), vars());
  for (int i = 0; i < rows(); ++i) {
    const int r = targets_[i].row;
    jac->row(i).noalias() = J.row(r) * kd.D;
    jac->row(i).head(2 * n) += R.row(r);
  }
}

void AccelerationCost::evaluate(const VectorXd& z, VectorXd& value, MatrixXd* jac) const {
  multibody::VecX<double> out;
  eval(z, out);
  value = out;
  if (!jac) return;
  // c = w h |f̄|²:  ∂c/∂(x, u, λ) = 2 w h f̄ᵀ D,  ∂c/∂h = w |f̄|².
  const int K = 2 * model_.nv() + model_.nu() + d_;
  const KnotDynamics& kd = knots_->get(model_, ws_.deriv, set_, z.head(K));
  const double h = free_h_ ? z(K) : h_;
  jac->resize(1, vars());
  jac->leftCols(K).noalias() = (2.0 * w_ * h) * kd.vdot.transpose() * kd.D;
  if (free_h_) (*jac)(0, K) = w_ * kd.vdot.squaredNorm();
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
  for (int i = 0; i < rows(); ++i) {
    jac->row(i).head(n) = kd->dpsi_dq.row(rows_[i]);
    jac->row(i).tail(n) = kd->J.row(rows_[i]);
  }
}

}  // namespace dircon::transcription
