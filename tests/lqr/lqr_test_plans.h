#pragma once
// Plans and oracles for the LQR tests: nominal trajectories that follow the
// constrained dynamics (fine RK4 in minimal coordinates, or IDA), an
// ordinary TVLQR on given A(t), B(t), and the elimination of the dependent
// coordinates of a closed chain (its minimal coordinates).
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "multibody/dynamics.h"
#include "reference/ida_reference.h"
#include "trajectory/trajectory.h"

namespace dircon::lqr_testing {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// One-mode plan (no contacts) of `model` from x0 under the first-order hold
/// through u(t_i), sampled at N + 1 equally spaced breakpoints on [0, T] from
/// the IDA reference, with slopes (v, v̇) of the constrained dynamics.
inline trajectory::Trajectory idaPlan(const multibody::Model& model, const VectorXd& x0, double T, int N,
                                      const std::function<VectorXd(double)>& u) {
  const VectorXd t = VectorXd::LinSpaced(N + 1, 0.0, T);
  MatrixXd U(model.nu(), N + 1);
  for (int i = 0; i <= N; ++i) U.col(i) = u(t(i));
  const trajectory::FirstOrderHold input(t, U);
  const auto set = multibody::makeConstraintSet(model, {});
  const reference::IdaResult r = reference::integrateIda(model, set, input, x0, t).orThrow();
  const int n = model.nq();
  multibody::Data<double> data(model);
  MatrixXd X = r.x, Xd(2 * n, N + 1);
  const int d = multibody::constraintRows(model, set);
  MatrixXd Lam(d, N + 1);
  for (int i = 0; i <= N; ++i) {
    const auto acc = multibody::constrainedForwardDynamics(model, data, set, X.col(i).head(n), X.col(i).tail(n), U.col(i));
    Xd.col(i) << X.col(i).tail(n), acc.vdot;
    Lam.col(i) = acc.lambda;
  }
  trajectory::Mode mode{"free", {}, trajectory::CubicHermiteSpline(t, X, Xd), input, trajectory::FirstOrderHold(t, Lam), t};
  return trajectory::Trajectory(model.name, model.nq(), model.nu(), {mode});
}

/// Ordinary TVLQR −Ṡ = AᵀS + SA − SBR⁻¹BᵀS + Q, S(T) = Q_f, by classical RK4
/// backward with `steps` steps; returns S at the requested times (multiples
/// of the step). Q(t) may vary in time.
inline std::vector<MatrixXd> ordinaryTvlqr(const std::function<void(double, MatrixXd&, MatrixXd&, MatrixXd&)>& ABQ,
                                           const MatrixXd& R, const MatrixXd& Qf, double T, int steps,
                                           const std::vector<double>& at) {
  const MatrixXd Rinv = R.size() > 0 ? MatrixXd(R.inverse()) : MatrixXd(0, 0);
  auto rhs = [&](double t, const MatrixXd& S) {
    MatrixXd A, B, Q;
    ABQ(t, A, B, Q);
    MatrixXd SB = S * B;
    return MatrixXd(-(A.transpose() * S + S * A - SB * Rinv * SB.transpose() + Q));
  };
  std::vector<MatrixXd> out(at.size());
  MatrixXd S = Qf;
  const double h = T / steps;
  for (int k = steps; k >= 0; --k) {
    const double t = k * h;
    for (size_t j = 0; j < at.size(); ++j)
      if (std::abs(at[j] - t) < 0.5 * h) out[j] = S;
    if (k == 0) break;
    const MatrixXd k1 = rhs(t, S);
    const MatrixXd k2 = rhs(t - 0.5 * h, S - 0.5 * h * k1);
    const MatrixXd k3 = rhs(t - 0.5 * h, S - 0.5 * h * k2);
    const MatrixXd k4 = rhs(t - h, S - h * k3);
    S -= h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    S = 0.5 * (S + S.transpose());
  }
  return out;
}

/// Minimal coordinates (θ, θ̇) = (q_c, v_c) of a closed chain with one
/// degree of freedom: the other coordinates solve φ(q) = 0 (Gauss-Newton from
/// a guess), the other rates J v = 0.
struct Elimination {
  Elimination(const multibody::Model& m, int coordinate) : model(m), c(coordinate), data(m) {}
  const multibody::Model& model;
  int c;
  multibody::ConstraintSet set;
  mutable multibody::Data<double> data;

  VectorXd map(double theta, double theta_dot, const VectorXd& q_guess) const {
    const int n = model.nq();
    VectorXd q = q_guess;
    q(c) = theta;
    MatrixXd J;
    VectorXd phi;
    std::vector<int> others;
    for (int i = 0; i < n; ++i)
      if (i != c) others.push_back(i);
    auto Jo = [&] {
      MatrixXd M(J.rows(), n - 1);
      for (int i = 0; i < n - 1; ++i) M.col(i) = J.col(others[i]);
      return M;
    };
    for (int it = 0; it < 30; ++it) {
      multibody::forwardKinematics(model, data, q);
      multibody::constraintKinematics<double>(model, data, set, &phi, &J, nullptr);
      if (phi.lpNorm<Eigen::Infinity>() < 1e-15) break;
      const VectorXd dq = Jo().completeOrthogonalDecomposition().solve(phi);
      for (int i = 0; i < n - 1; ++i) q(others[i]) -= dq(i);
    }
    multibody::forwardKinematics(model, data, q);
    multibody::constraintKinematics<double>(model, data, set, &phi, &J, nullptr);
    VectorXd v = VectorXd::Zero(n);
    v(c) = theta_dot;
    const VectorXd vo = -Jo().completeOrthogonalDecomposition().solve(J.col(c) * theta_dot);
    for (int i = 0; i < n - 1; ++i) v(others[i]) = vo(i);
    VectorXd x(2 * n);
    x << q, v;
    return x;
  }
  /// G = ∂x/∂(θ, θ̇) (2n x 2) by central differences.
  MatrixXd tangent(double theta, double theta_dot, const VectorXd& q_guess, double e = 1e-6) const {
    MatrixXd G(2 * model.nq(), 2);
    G.col(0) = (map(theta + e, theta_dot, q_guess) - map(theta - e, theta_dot, q_guess)) / (2 * e);
    G.col(1) = (map(theta, theta_dot + e, q_guess) - map(theta, theta_dot - e, q_guess)) / (2 * e);
    return G;
  }
  /// The minimal dynamics (θ̇, θ̈) at (θ, θ̇, u).
  VectorXd minimalRate(const VectorXd& y, const VectorXd& u, const VectorXd& q_guess) const {
    const int n = model.nq();
    const VectorXd x = map(y(0), y(1), q_guess);
    const auto acc = multibody::constrainedForwardDynamics(model, data, set, x.head(n), x.tail(n), u);
    return (VectorXd(2) << y(1), acc.vdot(c)).finished();
  }
  /// A_min (2 x 2), B_min (2 x m) by central differences.
  void linearize(const VectorXd& y, const VectorXd& u, const VectorXd& q_guess, MatrixXd& A, MatrixXd& B,
                 double e = 1e-6) const {
    A.resize(2, 2);
    B.resize(2, u.size());
    for (int j = 0; j < 2; ++j) {
      VectorXd yp = y, ym = y;
      yp(j) += e;
      ym(j) -= e;
      A.col(j) = (minimalRate(yp, u, q_guess) - minimalRate(ym, u, q_guess)) / (2 * e);
    }
    for (Eigen::Index j = 0; j < u.size(); ++j) {
      VectorXd up = u, um = u;
      up(j) += e;
      um(j) -= e;
      B.col(j) = (minimalRate(y, up, q_guess) - minimalRate(y, um, q_guess)) / (2 * e);
    }
  }
};

}  // namespace dircon::lqr_testing
