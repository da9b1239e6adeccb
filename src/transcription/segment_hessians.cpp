#include "transcription/segment_hessians.h"

#include "nlp/hessian.h"

namespace dircon::transcription {
namespace mb = multibody;
using Eigen::MatrixXd;
using Eigen::RowVectorXd;
using Eigen::VectorXd;

namespace {

/// The per-point map of the collocation point: [f̄(q, v, u, λ); J(q)ᵀγ]
/// (2n rows) on y = (q, v, u, λ, γ), or f̄ alone (n rows) on y = (q, v, u, λ)
/// when `with_gamma` is false (the knots, and Hermite–Simpson without γ̄).
struct PointDynamics {
  const mb::Model& model;
  const mb::ConstraintSet& set;
  const Workspace& ws;
  bool with_gamma;
  template <class S>
  void operator()(const mb::VecX<S>& y, mb::VecX<S>& out) const {
    const int n = model.nv(), m = model.nu(), d = mb::constraintRows(model, set);
    auto& data = ws.get<S>();
    const mb::VecX<S> a = mb::forwardDynamics(model, data, set, y.head(n), y.segment(n, n), y.segment(2 * n, m),
                                              y.segment(2 * n + m, d));
    if (!with_gamma) {
      out = a;
      return;
    }
    mb::MatX<S> J;  // kinematics at q are current in `data`
    mb::constraintKinematics<S>(model, data, set, nullptr, &J, nullptr);
    out.resize(2 * n);
    out.head(n) = a;
    out.tail(n) = J.transpose() * y.segment(2 * n + m + d, d);
  }
};

/// Adds r into row and column `col` of H (r(col) must be 0: the diagonal is added separately).
void addCross(int col, const RowVectorXd& r, MatrixXd& H) {
  H.row(col) += r;
  H.col(col) += r.transpose();
}

/// Backward Euler, [q1 − q0 − h v1; v1 − v0 − h f̄(z1)]: only f̄ at knot 1 and, with a free h, h x (v1, z1).
void backwardEulerHessian(const mb::Model& model, const mb::ConstraintSet& set, const Workspace& ws,
                          const VectorXd& z, double h, int h_col, const VectorXd& w, MatrixXd& H) {
  const int n = model.nv(), K = 2 * n + model.nu() + mb::constraintRows(model, set);
  MatrixXd Hk;
  knotDynamicsHessian(model, set, ws, z.segment(K, K), -h * w.tail(n), Hk);
  H.block(K, K, K, K) += Hk;
  if (h_col < 0) return;
  KnotDynamics k1;
  knotDynamics(model, ws.deriv, set, z.segment(K, K), nullptr, false, k1);
  RowVectorXd r = RowVectorXd::Zero(z.size());
  r.segment(K, K) = -w.tail(n).transpose() * k1.D;
  r.segment(K + n, n) -= w.head(n).transpose();
  addCross(h_col, r, H);
}

}  // namespace

void knotDynamicsHessian(const mb::Model& model, const mb::ConstraintSet& set, const Workspace& ws,
                         const VectorXd& z_knot, const VectorXd& c, MatrixXd& H) {
  nlp::autodiffWeightedHessian(PointDynamics{model, set, ws, false}, z_knot, c, H, 2 * model.nv());
}

void midpointDynamicsHessian(const mb::Model& model, const mb::ConstraintSet& set, const Workspace& ws,
                             const VectorXd& y, const VectorXd& w_f, const VectorXd& w_J, MatrixXd& H) {
  const int n = model.nv(), K = 2 * n + model.nu() + mb::constraintRows(model, set);
  const bool with_gamma = y.size() > K;
  VectorXd w = w_f;
  if (with_gamma) {
    w.resize(2 * n);
    w << w_f, w_J;
  }
  nlp::autodiffWeightedHessian(PointDynamics{model, set, ws, with_gamma}, y, w, H, 2 * n);
}

// Derivation (README.md, "Per-point second derivatives"): with ẋ_i = [v_i; a_i],
// a_i = f̄(z_i), the defect's weighted sum is
//   L = w_tᵀ ẋ_s,top + w_bᵀ ẋ_s,bot − w_tᵀ v_c − M(y),  y = (q_c, v_c, u_c, λ̄, γ̄),
//   M = w_bᵀ f̄(y) + w_tᵀ J(q_c)ᵀγ̄,
// so ∇²L = −Y_zᵀ ∇²M Y_z (Y_z = ∂y/∂z) + Σ_i c_iᵀ ∇²a_i (c_i = ∂L/∂a_i at knot i)
// + the terms in h of the interpolation (x_c and ẋ_s are affine in z at fixed h).
void collocationDefectHessian(const mb::Model& model, const mb::ConstraintSet& set, const Workspace& ws,
                              DefectKind kind, const VectorXd& z, double h, int h_col, const VectorXd& w,
                              MatrixXd& H) {
  const int n = model.nv(), m = model.nu(), d = mb::constraintRows(model, set);
  const int K = 2 * n + m + d, nz = static_cast<int>(z.size());
  if (h_col >= 0) h = z(h_col);
  H.setZero(nz, nz);
  if (kind == DefectKind::kBackwardEuler) return backwardEulerHessian(model, set, ws, z, h, h_col, w, H);
  const bool dircon = kind == DefectKind::kDircon && d > 0;
  const VectorXd w_t = w.head(n), w_b = w.tail(n);
  const VectorXd gamma = dircon ? VectorXd(z.segment(2 * K + d, d)) : VectorXd();
  KnotDynamicsCache cache(2);
  HermiteSegmentJacobian seg;
  hermiteSegmentJacobian(model, ws.deriv, set, cache, z, h, h_col, dircon ? &gamma : nullptr, false, seg);

  // The collocation point y(z) and its Jacobian Y_z.
  const int ny = K + (dircon ? d : 0);
  VectorXd y(ny);
  MatrixXd Yz = MatrixXd::Zero(ny, nz);
  y.head(2 * n) = seg.x_c;
  y.segment(2 * n, m) = seg.u_c;
  y.segment(2 * n + m, d) = z.segment(2 * K, d);
  Yz.topRows(2 * n) = seg.dx_c;
  for (int i = 0; i < m; ++i) Yz(2 * n + i, 2 * n + i) = Yz(2 * n + i, K + 2 * n + i) = 0.5;
  for (int i = 0; i < d; ++i) Yz(2 * n + m + i, 2 * K + i) = 1.0;
  if (dircon) {
    y.tail(d) = gamma;
    for (int i = 0; i < d; ++i) Yz(K + i, 2 * K + d + i) = 1.0;
  }
  MatrixXd H_M;
  midpointDynamicsHessian(model, set, ws, y, w_b, w_t, H_M);
  H.noalias() -= Yz.transpose() * H_M * Yz;

  // ∂L/∂q_c = α, ∂L/∂v_c = β; the knot weights c_i = ∂L/∂a_i.
  RowVectorXd g_q = w_b.transpose() * seg.mid.D.leftCols(n);
  if (dircon) g_q += w_t.transpose() * seg.mid.dJTgamma_dq;
  const VectorXd alpha = -g_q.transpose();
  const VectorXd beta = -w_t - seg.mid.D.middleCols(n, n).transpose() * w_b;
  MatrixXd Hk;
  knotDynamicsHessian(model, set, ws, z.segment(0, K), (h / 8.0) * beta - 0.25 * w_b, Hk);
  H.topLeftCorner(K, K) += Hk;
  knotDynamicsHessian(model, set, ws, z.segment(K, K), (-h / 8.0) * beta - 0.25 * w_b, Hk);
  H.block(K, K, K, K) += Hk;
  if (h_col < 0) return;

  // h x (q, v, a) of q_c = … + h/8 (v0 − v1), v_c = … + h/8 (a0 − a1) and
  // ẋ_s = 3/(2h) (x1 − x0) − …; a_i through ∂a_i/∂z_i = D_i.
  const KnotDynamics& k0 = cache.get(model, ws.deriv, set, z.segment(0, K));
  const KnotDynamics& k1 = cache.get(model, ws.deriv, set, z.segment(K, K));
  const double s = 1.5 / (h * h);
  RowVectorXd r = RowVectorXd::Zero(nz);
  r.segment(0, n) = s * w_t.transpose();
  r.segment(K, n) = -s * w_t.transpose();
  r.segment(n, n) = (alpha / 8.0 + s * w_b).transpose();
  r.segment(K + n, n) = (-alpha / 8.0 - s * w_b).transpose();
  r.segment(0, K) += (beta.transpose() / 8.0) * k0.D;
  r.segment(K, K) -= (beta.transpose() / 8.0) * k1.D;
  addCross(h_col, r, H);
  const auto x0 = z.segment(0, 2 * n), x1 = z.segment(K, 2 * n);
  H(h_col, h_col) += (3.0 / (h * h * h)) * (w_t.dot(x1.head(n) - x0.head(n)) + w_b.dot(x1.tail(n) - x0.tail(n)));
}

void accelerationCostHessian(const mb::Model& model, const mb::ConstraintSet& set, const Workspace& ws, double s,
                             const Quadrature& rule, const VectorXd& z, double h, int h_col, MatrixXd& H) {
  const int n = model.nv(), K = 2 * n + model.nu() + mb::constraintRows(model, set);
  const int nz = static_cast<int>(z.size());
  if (h_col >= 0) h = z(h_col);
  KnotDynamics k0, k1;
  knotDynamics(model, ws.deriv, set, z.segment(0, K), nullptr, false, k0);
  knotDynamics(model, ws.deriv, set, z.segment(K, K), nullptr, false, k1);
  const VectorXd dv = z.segment(K + n, n) - z.segment(n, n);
  const VectorXd ac = (1.5 / h) * dv - 0.25 * (k0.vdot + k1.vdot);
  // ∂a0/∂z, ∂a1/∂z, ∂a_c/∂z (with the h column).
  MatrixXd A0 = MatrixXd::Zero(n, nz), A1 = MatrixXd::Zero(n, nz);
  A0.leftCols(K) = k0.D;
  A1.middleCols(K, K) = k1.D;
  MatrixXd Ac = -0.25 * (A0 + A1);
  Ac.middleCols(n, n).diagonal().array() -= 1.5 / h;
  Ac.middleCols(K + n, n).diagonal().array() += 1.5 / h;
  if (h_col >= 0) Ac.col(h_col) = (-1.5 / (h * h)) * dv;
  H.noalias() = (2.0 * s * h) * (rule.w0 * A0.transpose() * A0 + rule.w1 * A1.transpose() * A1 +
                                 rule.wc * Ac.transpose() * Ac);
  MatrixXd Hk;
  knotDynamicsHessian(model, set, ws, z.segment(0, K), (2.0 * s * h) * (rule.w0 * k0.vdot - 0.25 * rule.wc * ac), Hk);
  H.topLeftCorner(K, K) += Hk;
  knotDynamicsHessian(model, set, ws, z.segment(K, K), (2.0 * s * h) * (rule.w1 * k1.vdot - 0.25 * rule.wc * ac), Hk);
  H.block(K, K, K, K) += Hk;
  if (h_col < 0) return;
  // c = s h Q: ∂²c/∂h∂z = s ∂Q/∂z + s h ∂²Q/∂h∂z, ∂²a_c/∂h∂v0 = −∂²a_c/∂h∂v1 = 3/(2h²).
  RowVectorXd r = (2.0 * s) * (rule.w0 * k0.vdot.transpose() * A0 + rule.w1 * k1.vdot.transpose() * A1 +
                               rule.wc * ac.transpose() * Ac);
  r(h_col) = 0.0;
  r.segment(n, n) += (3.0 * s * rule.wc / h) * ac.transpose();
  r.segment(K + n, n) -= (3.0 * s * rule.wc / h) * ac.transpose();
  addCross(h_col, r, H);
  H(h_col, h_col) += 4.0 * s * rule.wc * ac.dot(Ac.col(h_col)) + (6.0 * s * rule.wc / (h * h)) * ac.dot(dv);
}

void midpointVelocityHessian(const mb::Model& model, const mb::ConstraintSet& set, const Workspace& ws,
                             const VectorXd& omega, const VectorXd& z, double h, int h_col, MatrixXd& H) {
  const int K = 2 * model.nv() + model.nu() + mb::constraintRows(model, set);
  if (h_col >= 0) h = z(h_col);
  H.setZero(z.size(), z.size());
  MatrixXd Hk;
  knotDynamicsHessian(model, set, ws, z.segment(0, K), (h / 8.0) * omega, Hk);
  H.topLeftCorner(K, K) = Hk;
  knotDynamicsHessian(model, set, ws, z.segment(K, K), (-h / 8.0) * omega, Hk);
  H.block(K, K, K, K) = Hk;
  if (h_col < 0) return;
  KnotDynamics k0, k1;
  knotDynamics(model, ws.deriv, set, z.segment(0, K), nullptr, false, k0);
  knotDynamics(model, ws.deriv, set, z.segment(K, K), nullptr, false, k1);
  RowVectorXd r = RowVectorXd::Zero(z.size());
  r.segment(0, K) = (omega.transpose() / 8.0) * k0.D;
  r.segment(K, K) = (-omega.transpose() / 8.0) * k1.D;
  addCross(h_col, r, H);
}

}  // namespace dircon::transcription
