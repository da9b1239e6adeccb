#pragma once
// Seeded random QPs with a known optimum, built from the KKT conditions:
// pick x*, the constraints (which are active, on which side, with which
// multiplier), then g = −Hx* + A_eqᵀy + Cᵀz + w, so that x* satisfies
//     Hx* + g = A_eqᵀy + Cᵀz + w,  z, w ≥ 0 on lower / ≤ 0 on upper sides,
// and is the unique minimiser when H ≻ 0 (or H ⪰ 0 with null(H) closed off by
// the equalities and the strongly active constraints). Used by the tests and
// by bench/bench_qp.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include <Eigen/Core>
#include <Eigen/QR>

#include "qp/problem.h"

namespace dircon::qp::testing {

struct RandomQpOptions {
  int n = 20;            ///< variables
  int m_eq = 4;          ///< independent equalities
  int m_redundant = 0;   ///< extra equalities that are random combinations of the first m_eq (consistent)
  int m_in = 20;         ///< general two-sided rows
  bool bounds = true;    ///< bounds on every variable (some active, some infinite)
  int h_rank = -1;       ///< rank of H (−1: full rank, H ≻ 0)
  /// If > 1 (with h_rank −1): H = U diag(λ) Uᵀ, U a random orthogonal
  /// matrix, λ log-spaced from 1 down to 1/h_condition (condition number h_condition).
  double h_condition = 0.0;
  /// Degenerate: extra rows that are nonnegative combinations of active rows,
  /// active at x* with multiplier 0 (linearly dependent active set, weakly active).
  int m_degenerate = 0;
  /// Probabilities of a row (and a bound) being active (lower, upper) and weakly active.
  double p_active = 0.35, p_weak = 0.1;
  /// Make it infeasible: a row that is a positive combination of active lower
  /// rows and of equalities, bounded above below what they imply (Farkas).
  bool infeasible = false;
  /// Make it infeasible by shifting b_eq of the last redundant equality by 0.5.
  bool inconsistent_equalities = false;
  bool isInfeasible() const { return infeasible || (inconsistent_equalities && m_redundant > 0); }
};

struct RandomQp {
  Problem problem;
  Eigen::VectorXd x_star;  ///< the optimum (meaningless if infeasible)
  double f_star = 0.0;
};

inline RandomQp randomQp(const RandomQpOptions& o, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  const int n = o.n;
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = normal(rng);
    return m;
  };
  RandomQp out;
  Problem& p = out.problem;
  const int rank = o.h_rank < 0 ? n : o.h_rank;
  const Eigen::MatrixXd M = randn(rank, n) / std::sqrt(double(n));
  p.H = M.transpose() * M;
  if (o.h_rank < 0) p.H.diagonal().array() += 0.1;
  if (o.h_rank < 0 && o.h_condition > 1.0) {
    const Eigen::HouseholderQR<Eigen::MatrixXd> qr(randn(n, n));
    const Eigen::MatrixXd U = qr.householderQ();
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i) lambda(i) = std::pow(o.h_condition, -double(i) / std::max(1, n - 1));
    p.H = U * lambda.asDiagonal() * U.transpose();
  }
  p.H = 0.5 * (p.H + p.H.transpose());
  const Eigen::VectorXd x = randn(n, 1);
  out.x_star = x;

  // Equalities, independent then redundant combinations.
  const int m_eq = o.m_eq + o.m_redundant;
  p.A_eq.resize(m_eq, n);
  p.A_eq.topRows(o.m_eq) = randn(o.m_eq, n);
  if (o.m_redundant > 0) p.A_eq.bottomRows(o.m_redundant) = randn(o.m_redundant, o.m_eq) * p.A_eq.topRows(o.m_eq);
  p.b_eq = p.A_eq * x;
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m_eq);
  y.head(o.m_eq) = randn(o.m_eq, 1);

  // General rows: active lower / upper, weakly active, inactive (some one-sided).
  const int m_in = o.m_in + o.m_degenerate + (o.infeasible ? 1 : 0);
  p.C.resize(m_in, n);
  p.c_lo.resize(m_in);
  p.c_hi.resize(m_in);
  Eigen::VectorXd z = Eigen::VectorXd::Zero(m_in);
  std::vector<int> active_lower;
  // With a singular H the first rows are strongly active to close off null(H).
  const int forced = o.h_rank < 0 ? 0 : std::max(0, n - rank - o.m_eq);
  for (int i = 0; i < o.m_in; ++i) {
    p.C.row(i) = randn(1, n);
    const double cx = p.C.row(i).dot(x);
    const double kind = i < forced ? 0.0 : uni(rng);
    if (kind < o.p_active) {
      const bool lower = i < forced || uni(rng) < 0.5;
      const double mult = 0.1 + uni(rng);
      if (lower) {
        p.c_lo(i) = cx;
        p.c_hi(i) = uni(rng) < 0.5 ? inf : cx + 0.1 + uni(rng);
        z(i) = mult;
        active_lower.push_back(i);
      } else {
        p.c_hi(i) = cx;
        p.c_lo(i) = uni(rng) < 0.5 ? -inf : cx - 0.1 - uni(rng);
        z(i) = -mult;
      }
    } else if (kind < o.p_active + o.p_weak) {
      p.c_lo(i) = cx;  // active, multiplier 0
      p.c_hi(i) = cx + 0.1 + uni(rng);
    } else {
      p.c_lo(i) = uni(rng) < 0.2 ? -inf : cx - 0.1 - uni(rng);
      p.c_hi(i) = uni(rng) < 0.2 ? inf : cx + 0.1 + uni(rng);
    }
  }
  // Degenerate rows: nonnegative combinations of active lower rows, active with z = 0.
  for (int k = 0; k < o.m_degenerate; ++k) {
    const int i = o.m_in + k;
    p.C.row(i).setZero();
    for (int j : active_lower) p.C.row(i) += uni(rng) * p.C.row(j);
    if (active_lower.empty()) p.C.row(i) = randn(1, n);
    p.c_lo(i) = p.C.row(i).dot(x);
    p.c_hi(i) = inf;
  }

  // Bounds.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(o.bounds ? n : 0);
  if (o.bounds) {
    p.x_lo.resize(n);
    p.x_hi.resize(n);
    for (int i = 0; i < n; ++i) {
      const double kind = uni(rng);
      if (kind < o.p_active) {
        const double mult = 0.1 + uni(rng);
        if (uni(rng) < 0.5) {
          p.x_lo(i) = x(i);
          p.x_hi(i) = x(i) + 0.1 + uni(rng);
          w(i) = mult;
        } else {
          p.x_lo(i) = uni(rng) < 0.3 ? -inf : x(i) - 0.1 - uni(rng);
          p.x_hi(i) = x(i);
          w(i) = -mult;
        }
      } else {
        p.x_lo(i) = uni(rng) < 0.3 ? -inf : x(i) - 0.1 - uni(rng);
        p.x_hi(i) = uni(rng) < 0.3 ? inf : x(i) + 0.1 + uni(rng);
      }
    }
  }

  p.g = -p.H * x + p.A_eq.transpose() * y + p.C.transpose() * z;
  if (o.bounds) p.g += w;

  if (o.infeasible) {
    // Σα_j C_j x ≥ Σα_j c_lo(j) for active lower rows and Σβ_k A_k x = Σβ_k b_k:
    // the new row demands the combination to be at most that minus 0.5.
    const int i = m_in - 1;
    p.C.row(i) = Eigen::RowVectorXd::Zero(n);
    double bound = 0.0;
    for (int j : active_lower) {
      const double a = 0.2 + uni(rng);
      p.C.row(i) += a * p.C.row(j);
      bound += a * p.c_lo(j);
    }
    for (int k = 0; k < o.m_eq; ++k) {
      const double b = normal(rng);
      p.C.row(i) += b * p.A_eq.row(k);
      bound += b * p.b_eq(k);
    }
    if (active_lower.empty() && o.m_eq == 0) p.C.row(i) = randn(1, n);  // (not infeasible then; callers avoid it)
    p.c_lo(i) = -inf;
    p.c_hi(i) = bound - 0.5;
  }
  if (o.inconsistent_equalities && o.m_redundant > 0) p.b_eq(m_eq - 1) += 0.5;
  out.f_star = p.objective(x);
  return out;
}

/// A QP with the structure of the paper's controller (eq. 24), planar:
/// x = (v̇ ∈ ℝ^nv, u ∈ ℝ^nu, β ∈ ℝ^{2·contacts}, η ∈ ℝ^{2·contacts});
///   minimize  uᵀRu + 2cᵀ(v̇, u) + w_η‖η‖²    (the 2x̃ᵀS(Ax̃ + Bũ) term is linear in v̇ and u)
///   s.t.      M v̇ − B u − Jᵀ W β = −c_bias     (dynamics, forces on the friction-polygon generators W)
///             J v̇ − η = −J̇v                   (softened no-slip)
///             u_min ≤ u ≤ u_max,  β ≥ 0.
/// H = diag(0, 2R, 0, 2w_η) is only semidefinite; H + ρA_eqᵀA_eq is definite
/// when J has full row rank. M is a random SPD matrix, J random; the optimum
/// is not known in closed form (x_star is empty).
inline RandomQp controllerQp(int nv, int nu, int contacts, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  auto randn = [&](int r, int c) {
    Eigen::MatrixXd m(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) m(i, j) = normal(rng);
    return m;
  };
  const double inf = std::numeric_limits<double>::infinity();
  const int nc = 2 * contacts, nb = 2 * contacts, n = nv + nu + nb + nc;
  const Eigen::MatrixXd G = randn(nv, nv);
  const Eigen::MatrixXd M = G * G.transpose() / nv + Eigen::MatrixXd::Identity(nv, nv);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Identity(nv, nu);  // the last nv − nu joints are unactuated
  const Eigen::MatrixXd J = randn(nc, nv);
  Eigen::MatrixXd W = Eigen::MatrixXd::Zero(nc, nb);  // per contact: generators n ± μ d in (tangent, normal)
  const double mu = 0.7;
  for (int k = 0; k < contacts; ++k) {
    W.block(2 * k, 2 * k, 2, 2) << mu, -mu, 1.0, 1.0;
  }
  RandomQp out;
  Problem& p = out.problem;
  p.H = Eigen::MatrixXd::Zero(n, n);
  p.H.block(nv, nv, nu, nu) = 2 * 0.01 * Eigen::MatrixXd::Identity(nu, nu);
  p.H.block(nv + nu + nb, nv + nu + nb, nc, nc) = 2 * 100.0 * Eigen::MatrixXd::Identity(nc, nc);
  p.g = Eigen::VectorXd::Zero(n);
  p.g.head(nv + nu) = randn(nv + nu, 1);
  p.A_eq = Eigen::MatrixXd::Zero(nv + nc, n);
  p.A_eq.block(0, 0, nv, nv) = M;
  p.A_eq.block(0, nv, nv, nu) = -B;
  p.A_eq.block(0, nv + nu, nv, nb) = -J.transpose() * W;
  p.A_eq.block(nv, 0, nc, nv) = J;
  p.A_eq.block(nv, nv + nu + nb, nc, nc) = -Eigen::MatrixXd::Identity(nc, nc);
  p.b_eq.resize(nv + nc);
  p.b_eq.head(nv) = -5.0 * randn(nv, 1);
  p.b_eq.tail(nc) = -randn(nc, 1);
  p.C.resize(0, n);
  p.c_lo.resize(0);
  p.c_hi.resize(0);
  p.x_lo = Eigen::VectorXd::Constant(n, -inf);
  p.x_hi = Eigen::VectorXd::Constant(n, inf);
  p.x_lo.segment(nv, nu).setConstant(-2.0);
  p.x_hi.segment(nv, nu).setConstant(2.0);
  p.x_lo.segment(nv + nu, nb).setZero();
  return out;
}

}  // namespace dircon::qp::testing
