#include "multibody/analytic_derivatives.h"

#include "common/check.h"

namespace dircon::multibody {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

/// f̄, J and D = ∂f̄/∂(q, v, u, λ) (nv x (2nv + nu + d)) from one factorisation
/// of H. Leaves ws.d with forwardKinematics(q, v), H and inverseDynamics(f̄).
void explicitDynamicsDerivatives(const char* where, const Model& model, DerivativeWorkspace& ws,
                                 const ConstraintSet& set, const Eigen::Ref<const VectorXd>& q,
                                 const Eigen::Ref<const VectorXd>& v, const Eigen::Ref<const VectorXd>& u,
                                 const Eigen::Ref<const VectorXd>& lambda, VectorXd& vdot, MatrixXd& J, MatrixXd& D) {
  checkDynamicsArgs(where, model, q.size(), v.size(), u.size());
  const int n = model.nv(), m = model.nu(), d = constraintRows(model, set);
  checkSize(where, "lambda", lambda.size(), d);
  checkFinite(where, "q", q);
  checkFinite(where, "v", v);
  checkFinite(where, "u", u);
  checkFinite(where, "lambda", lambda);
  Data<double>& data = ws.d;
  // Values, in the order of forwardDynamics: f̄ = H⁻¹(Bu − C + Jᵀλ).
  forwardKinematics(model, data, q, v);
  VectorXd rhs = model.B * u - biasForces(model, data, q, v);
  if (d > 0) {
    constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
    rhs.noalias() += J.transpose() * lambda;
  } else {
    J.resize(0, n);
  }
  massMatrix(model, data);
  const Eigen::LLT<MatrixXd> llt(data.H);
  vdot = llt.solve(rhs);
  // ∂τ/∂(q, v) at a = f̄, and ∂(Jᵀλ)/∂q.
  inverseDynamics(model, data, vdot);
  inverseDynamicsDerivativesFromData(model, data, ws.rnea);
  D.resize(n, 2 * n + m + d);
  D.leftCols(n) = -ws.rnea.dtau_dq;
  if (d > 0) {
    MatrixXd dJTlambda;
    constraintForceDerivative(model, data, set, lambda, dJTlambda);
    D.leftCols(n) += dJTlambda;
  }
  D.middleCols(n, n) = -ws.rnea.dtau_dv;
  D.middleCols(2 * n, m) = model.B;
  if (d > 0) D.rightCols(d) = J.transpose();
  llt.solveInPlace(D);
}

}  // namespace

void forwardDynamicsDerivativesAnalytic(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                        const VectorXd& q, const VectorXd& v, const VectorXd& u,
                                        const VectorXd& lambda, ForwardDynamicsDerivatives& out) {
  MatrixXd J, D;
  explicitDynamicsDerivatives("forwardDynamicsDerivativesAnalytic", model, ws, set, q, v, u, lambda, out.vdot, J, D);
  const int n = model.nv(), m = model.nu(), d = static_cast<int>(lambda.size());
  out.dvdot_dq = D.leftCols(n);
  out.dvdot_dv = D.middleCols(n, n);
  out.dvdot_du = D.middleCols(2 * n, m);
  out.dvdot_dlambda = D.rightCols(d);
}

void constrainedForwardDynamicsDerivativesAnalytic(const Model& model, DerivativeWorkspace& ws,
                                                   const ConstraintSet& set, const VectorXd& q, const VectorXd& v,
                                                   const VectorXd& u, ConstrainedDynamicsDerivatives& out) {
  const int n = model.nv();
  implicitConstrainedDerivatives(
      model, ws, set, q, v, u,
      [&](const VectorXd& vdot, const VectorXd& lambda, const VectorXd& w, MatrixXd& G) {
        const int d = static_cast<int>(lambda.size());
        Data<double>& data = ws.d;  // holds forwardKinematics(q, v) and the composite inertias
        inverseDynamics(model, data, vdot);
        inverseDynamicsDerivativesFromData(model, data, ws.rnea);
        G.setZero(2 * n + 2 * d, 2 * n);
        G.topLeftCorner(n, n) = ws.rnea.dtau_dq;
        G.topRightCorner(n, n) = ws.rnea.dtau_dv;
        if (d == 0) return;
        MatrixXd block, block_v;
        constraintForceDerivative(model, data, set, lambda, block);
        G.block(n, 0, n, n) = block;
        constraintAccelerationDerivatives(model, data, set, block, block_v);
        G.block(2 * n, 0, d, n) = block;
        G.block(2 * n, n, d, n) = block_v;
        if (!w.isZero(0.0)) {  // w = 0 at full rank
          constraintVelocityDerivative(model, data, set, w, block);
          G.block(2 * n + d, 0, d, n) = block;
        }
      },
      out);
}

void dynamicsPointDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                              const Eigen::Ref<const VectorXd>& z, const VectorXd* gamma, bool rates,
                              DynamicsPointDerivatives& out) {
  const int n = model.nv(), m = model.nu(), d = constraintRows(model, set);
  checkSize("dynamicsPointDerivatives", "z", z.size(), 2 * n + m + d);
  if (gamma) checkSize("dynamicsPointDerivatives", "gamma", gamma->size(), d);
  explicitDynamicsDerivatives("dynamicsPointDerivatives", model, ws, set, z.head(n), z.segment(n, n),
                              z.segment(2 * n, m), z.tail(d), out.vdot, out.J, out.D);
  const Data<double>& data = ws.d;  // at (q, v), with inverseDynamics(f̄)
  if (rates && d > 0) {
    MatrixXd dq, dv;
    constraintAccelerationDerivatives(model, data, set, dq, dv);
    out.dalpha_dx.resize(d, 2 * n);
    out.dalpha_dx << dq, dv;
    constraintVelocityDerivative(model, data, set, z.segment(n, n), out.dpsi_dq);
  } else {
    out.dalpha_dx.resize(rates ? d : 0, 2 * n);
    out.dpsi_dq.resize(rates ? d : 0, n);
  }
  if (gamma && d > 0) constraintForceDerivative(model, data, set, *gamma, out.dJTgamma_dq);
  else out.dJTgamma_dq.setZero(n, n);
}

}  // namespace dircon::multibody
