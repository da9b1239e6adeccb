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
  checkDynamicsInputs(where, model, q, v, u);
  const int n = model.nv(), m = model.nu(), d = constraintRows(model, set);
  checkSize(where, "lambda", lambda.size(), d);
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
  // Values; this leaves ws.d with the kinematics at (q, v) and H, and
  // ws.factors with L, J, the row choice, Z and the least-norm factors.
  constrainedDynamicsValues("constrainedForwardDynamicsDerivativesAnalytic", model, ws, set, q, v, u, out);
  const KktFactors<double>& f = ws.factors;
  const int n = model.nv(), m = model.nu(), nz = 2 * n + m;
  const int d = static_cast<int>(out.lambda.size()), r = out.rank;
  Data<double>& data = ws.d;
  // R1 = −∂(τ − Jᵀλ)/∂(q, v) + B du at a = v̇ (nv x nz), then X = L⁻¹ R1.
  inverseDynamics(model, data, out.vdot);
  inverseDynamicsDerivativesFromData(model, data, ws.rnea);
  MatrixXd X(n, nz);
  X.leftCols(n) = -ws.rnea.dtau_dq;
  X.middleCols(n, n) = -ws.rnea.dtau_dv;
  X.rightCols(m) = model.B;
  MatrixXd dlambda(d, nz);
  if (d > 0) {
    const std::vector<int>& rows = f.rows;
    MatrixXd block, block_v;
    constraintForceDerivative(model, data, set, out.lambda, block);
    X.leftCols(n) += block;
    // R2 = −∂_r(J v̇ + J̇v)/∂(q, v) on the independent rows (r x nz).
    constraintAccelerationDerivatives(model, data, set, block, block_v);
    MatrixXd dmu = MatrixXd::Zero(r, nz);
    for (int i = 0; i < r; ++i) {
      dmu.row(i).head(n) = -block.row(rows[i]);
      dmu.row(i).segment(n, n) = -block_v.row(rows[i]);
    }
    // (ZᵀZ) dμ = R2 − Zᵀ L⁻¹R1,   dv̇ = L⁻ᵀ (L⁻¹R1 + Z dμ)   (kkt.h).
    kktSensitivity(f, X, dmu);
    // dλ = T (TᵀT)⁻¹ dμ + N ∂(J w)/∂q, w = Pᵀλ (the second term at r < d only).
    MatrixXd P;
    if (r < d) {
      P = forcePseudoInverse(f);
      constraintVelocityDerivative(model, data, set, VectorXd(P.transpose() * out.lambda), block);
    }
    dlambda = forceSensitivity(f, dmu, P, block);
  } else {
    kktSensitivity(f, X, dlambda);
  }
  out.dvdot_dq = X.leftCols(n);
  out.dvdot_dv = X.middleCols(n, n);
  out.dvdot_du = X.rightCols(m);
  out.dlambda_dq = dlambda.leftCols(n);
  out.dlambda_dv = dlambda.middleCols(n, n);
  out.dlambda_du = dlambda.rightCols(m);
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
