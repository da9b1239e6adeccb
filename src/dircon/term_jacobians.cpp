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
    const KnotDynamics& k1 = knots_.get(model_, ws_.deriv, set_, z.segment(K, K));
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
  hermiteSegmentJacobian(model_, ws_.deriv, set_, knots_, z, h, h_col, seg_);
  Jz.topRows(n) = seg_.dxdot_s.topRows(n) - seg_.dx_c.bottomRows(n);
  Jz.bottomRows(n) = seg_.dxdot_s.bottomRows(n) - seg_.dfbar_c;
  if (kind_ == DefectKind::kDircon && d_ > 0) {
    MatrixXd G, Jc;
    jacobianTransposeProductDerivative(model_, ws_.deriv, set_, seg_.x_c.head(n), z.segment(2 * K + d_, d_), G, Jc);
    Jz.topRows(n).noalias() -= G * seg_.dx_c.topRows(n);
    Jz.block(0, 2 * K + d_, n, d_) -= Jc.transpose();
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
  hermiteSegmentJacobian(model_, ws_.deriv, set_, knots_, z, h, h_col, seg_);
  // r = J̇v + J f̄_c + 2a J v_c + a² φ at x_c:  ∂r/∂z = R ∂x_c/∂z + J ∂f̄_c/∂z.
  MatrixXd R, J;
  accelerationResidualDerivative(model_, ws_.deriv, set_, seg_.x_c.head(n), seg_.x_c.tail(n), seg_.fbar_c,
                                 a_ > 0.0 ? a_ : 0.0, R, J);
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
  KnotDynamics kd;
  knotDynamics(model_, ws_.deriv, set_, z, kd);
  // r = J̇v + J f̄ + 2a J v + a² φ:  ∂r/∂(x, u, λ) = [R 0 0] + J D.
  MatrixXd R, J;
  accelerationResidualDerivative(model_, ws_.deriv, set_, z.head(n), z.segment(n, n), kd.vdot, a_ > 0.0 ? a_ : 0.0,
                                 R, J);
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
  KnotDynamics kd;
  knotDynamics(model_, ws_.deriv, set_, z.head(K), kd);
  const double h = free_h_ ? z(K) : h_;
  jac->resize(1, vars());
  jac->leftCols(K).noalias() = (2.0 * w_ * h) * kd.vdot.transpose() * kd.D;
  if (free_h_) (*jac)(0, K) = w_ * kd.vdot.squaredNorm();
}

}  // namespace dircon::transcription
