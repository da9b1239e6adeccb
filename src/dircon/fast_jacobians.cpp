#include "dircon/fast_jacobians.h"

#include "multibody/jacobian.h"

namespace dircon::transcription {
namespace mb = multibody;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

/// J(q)ᵀγ with γ constant (one AD multiply per entry).
struct JacobianTransposeProduct {
  const mb::Model& model;
  mb::Data<mb::AD>& data;
  const mb::ConstraintSet& set;
  const VectorXd& gamma;
  template <class S>
  void operator()(const mb::VecX<S>& q, mb::VecX<S>& out) const {
    mb::forwardKinematics(model, data, q);
    mb::MatX<mb::AD> J;
    mb::constraintKinematics<mb::AD>(model, data, set, nullptr, &J, nullptr);
    out.resize(J.cols());
    for (Eigen::Index j = 0; j < J.cols(); ++j) {
      mb::AD s(0.0);
      for (Eigen::Index i = 0; i < J.rows(); ++i) s += J(i, j) * gamma(i);
      out(j) = s;
    }
  }
};

/// r(q, v) = J̇v + J a + 2α J v + α² φ at constant a.
struct AccelerationResidual {
  const mb::Model& model;
  mb::Data<mb::AD>& data;
  const mb::ConstraintSet& set;
  const VectorXd& a;
  double alpha;
  template <class S>
  void operator()(const mb::VecX<S>& z, mb::VecX<S>& out) const {
    const int n = model.nv();
    const auto q = z.head(n);
    const auto v = z.tail(n);
    mb::forwardKinematics(model, data, q, v);
    mb::VecX<mb::AD> phi, Jdotv;
    mb::MatX<mb::AD> J;
    mb::constraintKinematics<mb::AD>(model, data, set, alpha > 0.0 ? &phi : nullptr, &J, &Jdotv);
    out = Jdotv;
    for (Eigen::Index i = 0; i < J.rows(); ++i) {
      mb::AD s(0.0);
      for (Eigen::Index j = 0; j < J.cols(); ++j) s += J(i, j) * a(j);
      out(i) += s;
      if (alpha > 0.0) out(i) += 2.0 * alpha * J.row(i).dot(v) + alpha * alpha * phi(i);
    }
  }
};

void constraintJacobian(const mb::Model& model, mb::Data<double>& data, const mb::ConstraintSet& set,
                        const VectorXd& q, MatrixXd& J) {
  mb::forwardKinematics(model, data, q);
  mb::constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
}

/// ∂ẋ/∂(x, u, λ) = [0 I 0 0; D] added, times `scale`, into `out` at column `col`.
void addSlopeJacobian(const KnotDynamics& kd, int n, double scale, int col, MatrixXd& out) {
  for (int i = 0; i < n; ++i) out(i, col + n + i) += scale;
  out.block(n, col, n, kd.D.cols()) += scale * kd.D;
}

}  // namespace

void knotDynamics(const mb::Model& model, mb::DerivativeWorkspace& ws, const mb::ConstraintSet& set,
                  const Eigen::Ref<const VectorXd>& z_knot, KnotDynamics& out) {
  const int n = model.nv(), m = model.nu();
  const int d = static_cast<int>(z_knot.size()) - 2 * n - m;
  mb::ForwardDynamicsDerivatives fd;
  mb::forwardDynamicsDerivatives(model, ws, set, z_knot.head(n), z_knot.segment(n, n), z_knot.segment(2 * n, m),
                                 z_knot.tail(d), fd);
  out.vdot = std::move(fd.vdot);
  out.D.resize(n, 2 * n + m + d);
  out.D << fd.dvdot_dq, fd.dvdot_dv, fd.dvdot_du, fd.dvdot_dlambda;
}

const KnotDynamics& KnotDynamicsCache::get(const mb::Model& model, mb::DerivativeWorkspace& ws,
                                           const mb::ConstraintSet& set,
                                           const Eigen::Ref<const VectorXd>& z_knot) {
  for (int i = 0; i < 2; ++i) {
    Slot& s = slots_[i];
    if (s.valid && s.key.size() == z_knot.size() && s.key == z_knot) {
      next_ = 1 - i;  // least recently used goes next
      return s.value;
    }
  }
  Slot& s = slots_[next_];
  next_ = 1 - next_;
  s.valid = false;  // stays invalid if knotDynamics throws
  knotDynamics(model, ws, set, z_knot, s.value);
  s.key = z_knot;
  s.valid = true;
  return s.value;
}

void jacobianTransposeProductDerivative(const mb::Model& model, mb::DerivativeWorkspace& ws,
                                        const mb::ConstraintSet& set, const VectorXd& q, const VectorXd& gamma,
                                        MatrixXd& G, MatrixXd& J) {
  mb::autodiffJacobian(JacobianTransposeProduct{model, ws.ad, set, gamma}, q, nullptr, G);
  constraintJacobian(model, ws.d, set, q, J);
}

void accelerationResidualDerivative(const mb::Model& model, mb::DerivativeWorkspace& ws,
                                    const mb::ConstraintSet& set, const VectorXd& q, const VectorXd& v,
                                    const VectorXd& a, double alpha, MatrixXd& R, MatrixXd& J) {
  VectorXd x(q.size() + v.size());
  x << q, v;
  mb::autodiffJacobian(AccelerationResidual{model, ws.ad, set, a, alpha}, x, nullptr, R);
  constraintJacobian(model, ws.d, set, q, J);
}

void hermiteSegmentJacobian(const mb::Model& model, mb::DerivativeWorkspace& ws, const mb::ConstraintSet& set,
                            KnotDynamicsCache& cache, const VectorXd& z, double h, int h_col,
                            HermiteSegmentJacobian& out) {
  const int n = model.nv(), m = model.nu(), d = mb::constraintRows(model, set);
  const int K = 2 * n + m + d, nz = static_cast<int>(z.size());
  // The cache evicts least recently used, so k0 survives the second look-up.
  const KnotDynamics& k0 = cache.get(model, ws, set, z.segment(0, K));
  const KnotDynamics& k1 = cache.get(model, ws, set, z.segment(K, K));
  const auto x0 = z.segment(0, 2 * n);
  const auto x1 = z.segment(K, 2 * n);
  VectorXd xd0(2 * n), xd1(2 * n);
  xd0 << x0.tail(n), k0.vdot;
  xd1 << x1.tail(n), k1.vdot;
  out.x_c = 0.5 * (x0 + x1) + (h / 8.0) * (xd0 - xd1);
  out.xdot_s = (1.5 / h) * (x1 - x0) - 0.25 * (xd0 + xd1);
  out.u_c = 0.5 * (z.segment(2 * n, m) + z.segment(K + 2 * n, m));

  out.dx_c.setZero(2 * n, nz);
  out.dxdot_s.setZero(2 * n, nz);
  for (int i = 0; i < 2 * n; ++i) {
    out.dx_c(i, i) = 0.5;
    out.dx_c(i, K + i) = 0.5;
    out.dxdot_s(i, i) = -1.5 / h;
    out.dxdot_s(i, K + i) = 1.5 / h;
  }
  addSlopeJacobian(k0, n, h / 8.0, 0, out.dx_c);
  addSlopeJacobian(k1, n, -h / 8.0, K, out.dx_c);
  addSlopeJacobian(k0, n, -0.25, 0, out.dxdot_s);
  addSlopeJacobian(k1, n, -0.25, K, out.dxdot_s);
  if (h_col >= 0) {
    out.dx_c.col(h_col) = (xd0 - xd1) / 8.0;
    out.dxdot_s.col(h_col) = (-1.5 / (h * h)) * (x1 - x0);
  }

  // Midpoint dynamics f̄(x_c, u_c, λ̄), λ̄ = z[2K, 2K + d).
  VectorXd zc(K);
  zc << out.x_c, out.u_c, z.segment(2 * K, d);
  knotDynamics(model, ws, set, zc, out.mid);
  const MatrixXd& Dc = out.mid.D;
  out.fbar_c = out.mid.vdot;
  out.dfbar_c.noalias() = Dc.leftCols(2 * n) * out.dx_c;
  out.dfbar_c.middleCols(2 * n, m) += 0.5 * Dc.middleCols(2 * n, m);
  out.dfbar_c.middleCols(K + 2 * n, m) += 0.5 * Dc.middleCols(2 * n, m);
  out.dfbar_c.middleCols(2 * K, d) += Dc.rightCols(d);
}

}  // namespace dircon::transcription
