#pragma once
// Rigid-body dynamics, templated on the scalar:
//   H(q) v̇ + C(q, v) = B u + Jᵀ λ          (paper §II-A)
// with C = Coriolis/centrifugal + gravity - passive spring/damper torques.
//
// Algorithms: composite-rigid-body (H), recursive Newton-Euler (inverse
// dynamics and C), all in world-frame spatial algebra.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "multibody/constraints.h"
#include "multibody/kkt.h"
#include "multibody/scalar.h"

namespace dircon::multibody {

/// H(q), nv x nv, into data.H. Needs forwardKinematics(q).
template <class S>
const MatX<S>& massMatrix(const Model& model, Data<S>& data) {
  const int nb = static_cast<int>(model.bodies.size());
  for (int b = 1; b < nb; ++b) data.Ic_W[b] = data.I_W[b];
  for (int b = nb - 1; b >= 1; --b) {
    const int p = model.bodies[b].parent;
    if (p > 0) data.Ic_W[p] += data.Ic_W[b];
  }
  data.H.setZero(model.nv(), model.nv());
  for (int b = 1; b < nb; ++b) {
    const Vec6<S> F = data.Ic_W[b] * data.S_W[b];
    for (int j = b; j > 0; j = model.bodies[j].parent) {
      const S Hij = data.S_W[j].dot(F);
      data.H(b - 1, j - 1) = Hij;
      data.H(j - 1, b - 1) = Hij;
    }
  }
  return data.H;
}

/// Recursive Newton-Euler: τ = H(q) a + c(q, v) + g(q), the generalized force
/// for acceleration a, without passive joint forces. Needs
/// forwardKinematics(q, v). Result in data.tau.
template <class S, class DerivedA>
const VecX<S>& inverseDynamics(const Model& model, Data<S>& data, const Eigen::MatrixBase<DerivedA>& a) {
  checkSize("inverseDynamics", "a", a.size(), model.nv());
  const int nb = static_cast<int>(model.bodies.size());
  data.A_W[0].setZero();
  data.A_W[0].template tail<3>() = -model.gravity_W.template cast<S>();  // gravity as base acceleration
  for (int b = 1; b < nb; ++b) {
    data.A_W[b] = data.A_W[model.bodies[b].parent] + data.S_W[b] * a(b - 1) + data.cbias_W[b];
    data.F_W[b] = data.I_W[b] * data.A_W[b] + crossForce<S>(data.V_W[b], data.I_W[b] * data.V_W[b]);
  }
  data.tau.resize(model.nv());
  for (int b = nb - 1; b >= 1; --b) {
    data.tau(b - 1) = data.S_W[b].dot(data.F_W[b]);
    const int p = model.bodies[b].parent;
    if (p > 0) data.F_W[p] += data.F_W[b];
  }
  return data.tau;
}

/// Passive joint forces τ_p = -K (q - q_rest) - D v (nv).
template <class S, class DerivedQ, class DerivedV>
VecX<S> passiveForces(const Model& model, const Eigen::MatrixBase<DerivedQ>& q, const Eigen::MatrixBase<DerivedV>& v) {
  VecX<S> tau(model.nv());
  for (int i = 0; i < model.nv(); ++i)
    tau(i) = -model.stiffness(i) * (q(i) - model.q_rest(i)) - model.damping(i) * v(i);
  return tau;
}

/// C(q, v) = c(q, v) + g(q) - τ_passive(q, v), so that H v̇ + C = B u + Jᵀλ.
/// Needs forwardKinematics(q, v).
template <class S, class DerivedQ, class DerivedV>
VecX<S> biasForces(const Model& model, Data<S>& data, const Eigen::MatrixBase<DerivedQ>& q,
                   const Eigen::MatrixBase<DerivedV>& v) {
  const VecX<S> zero = VecX<S>::Zero(model.nv());
  VecX<S> C = inverseDynamics(model, data, zero);
  C -= passiveForces<S>(model, q, v);
  return C;
}

/// Checks the common arguments of the dynamics entry points.
inline void checkDynamicsArgs(const char* where, const Model& model, Eigen::Index nq, Eigen::Index nv,
                              Eigen::Index nu) {
  checkSize(where, "q", nq, model.nq());
  checkSize(where, "v", nv, model.nv());
  checkSize(where, "u", nu, model.nu());
}

/// Sizes and finiteness (double inputs; one allFinite each) of q, v, u.
template <class DQ, class DV, class DU>
void checkDynamicsInputs(const char* where, const Model& model, const Eigen::MatrixBase<DQ>& q,
                         const Eigen::MatrixBase<DV>& v, const Eigen::MatrixBase<DU>& u) {
  checkDynamicsArgs(where, model, q.size(), v.size(), u.size());
  checkFinite(where, "q", q);
  checkFinite(where, "v", v);
  checkFinite(where, "u", u);
}

/// x = A⁻¹ b for a symmetric positive definite A: Eigen's LLT for double and
/// AD (the vector solve through solveVector, kkt.h, which keeps the
/// derivative of an entry whose value is exactly 0); for other scalars (the nested AD of dircon's exact Hessian,
/// nlp/hessian.h, for which Eigen's blocked LLT does not compile) a plain
/// unblocked Cholesky A = L Lᵀ and two triangular solves.
template <class S>
VecX<S> solveSpd(const MatX<S>& A, const VecX<S>& b) {
  if constexpr (std::is_same_v<S, double> || std::is_same_v<S, AD>) {
    return solveVector(A.llt(), b);
  } else {
    using std::sqrt;
    const Eigen::Index n = A.rows();
    MatX<S> L = MatX<S>::Zero(n, n);
    for (Eigen::Index j = 0; j < n; ++j) {
      S djj = A(j, j);
      for (Eigen::Index k = 0; k < j; ++k) djj -= L(j, k) * L(j, k);
      L(j, j) = sqrt(djj);
      for (Eigen::Index i = j + 1; i < n; ++i) {
        S lij = A(i, j);
        for (Eigen::Index k = 0; k < j; ++k) lij -= L(i, k) * L(j, k);
        L(i, j) = lij / L(j, j);
      }
    }
    VecX<S> x = b;
    for (Eigen::Index i = 0; i < n; ++i) {  // L y = b
      for (Eigen::Index k = 0; k < i; ++k) x(i) -= L(i, k) * x(k);
      x(i) /= L(i, i);
    }
    for (Eigen::Index i = n - 1; i >= 0; --i) {  // Lᵀ x = y
      for (Eigen::Index k = i + 1; k < n; ++k) x(i) -= L(k, i) * x(k);
      x(i) /= L(i, i);
    }
    return x;
  }
}

/// Explicit dynamics with given constraint forces (paper eq. 2):
///   f̄(q, v, u, λ) = H⁻¹ (B u + Jᵀ λ - C),   λ has constraintRows(set) rows.
template <class S, class DQ, class DV, class DU, class DL>
VecX<S> forwardDynamics(const Model& model, Data<S>& data, const ConstraintSet& set, const Eigen::MatrixBase<DQ>& q,
                        const Eigen::MatrixBase<DV>& v, const Eigen::MatrixBase<DU>& u,
                        const Eigen::MatrixBase<DL>& lambda) {
  checkDynamicsInputs("forwardDynamics", model, q, v, u);
  checkSize("forwardDynamics", "lambda", lambda.size(), constraintRows(model, set));
  checkFinite("forwardDynamics", "lambda", lambda);
  forwardKinematics(model, data, q, v);
  VecX<S> rhs = model.B.template cast<S>() * u - biasForces(model, data, q, v);
  if (lambda.size() > 0) {
    MatX<S> J;
    constraintKinematics<S>(model, data, set, nullptr, &J, nullptr);
    rhs += J.transpose() * lambda;
  }
  massMatrix(model, data);
  return solveSpd<S>(data.H, rhs);
}

/// Result of the constrained forward dynamics.
template <class S>
struct ConstrainedAccel {
  VecX<S> vdot;    ///< nv
  VecX<S> lambda;  ///< d, the least-norm constraint force
  int rank = 0;    ///< numerical rank of J
};

/// Constrained forward dynamics for the active set (paper eqs. 2, 5):
/// solves  H v̇ + C = B u + Jᵀλ,  J v̇ + J̇v = 0
/// by solveKkt (kkt.h) with f = B u − C and b = −J̇v. When J is
/// rank-deficient (toe and heel of one foot both held in 3D, or a redundant
/// loop), λ is not unique; this returns the least-norm λ and the rank r, with
/// v̇ from the r independent rows. Smooth at constant rank, so autodiff
/// through it gives the exact derivative. `f` receives the factorisations.
template <class S, class DQ, class DV, class DU>
ConstrainedAccel<S> constrainedForwardDynamics(const Model& model, Data<S>& data, const ConstraintSet& set,
                                               const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& v,
                                               const Eigen::MatrixBase<DU>& u, KktFactors<S>& f) {
  checkDynamicsInputs("constrainedForwardDynamics", model, q, v, u);
  forwardKinematics(model, data, q, v);
  const VecX<S> tau = model.B.template cast<S>() * u - biasForces(model, data, q, v);
  massMatrix(model, data);
  VecX<S> Jdotv;
  if (constraintRows(model, set) > 0) {
    constraintKinematics<S>(model, data, set, nullptr, &f.J, &Jdotv);
  } else {
    f.J.resize(0, model.nv());
    Jdotv.resize(0);
  }
  KktSolution<S> sol = solveKkt<S>(data.H, tau, -Jdotv, f);
  ConstrainedAccel<S> out;
  out.vdot = std::move(sol.x);
  out.lambda = std::move(sol.force);
  out.rank = sol.rank;
  return out;
}

/// The same without keeping the factorisations.
template <class S, class DQ, class DV, class DU>
ConstrainedAccel<S> constrainedForwardDynamics(const Model& model, Data<S>& data, const ConstraintSet& set,
                                               const Eigen::MatrixBase<DQ>& q, const Eigen::MatrixBase<DV>& v,
                                               const Eigen::MatrixBase<DU>& u) {
  KktFactors<S> f;
  return constrainedForwardDynamics(model, data, set, q, v, u, f);
}

}  // namespace dircon::multibody

// Specialisations instantiated once, in instantiations_{double,ad}.cpp (instantiations.h).
#include "multibody/instantiations.h"
namespace dircon::multibody {
DIRCON_MULTIBODY_DYNAMICS_INSTANTIATIONS(extern, double)
DIRCON_MULTIBODY_DYNAMICS_INSTANTIATIONS(extern, AD)
}  // namespace dircon::multibody
