#include "multibody/derivatives.h"

#include "multibody/jacobian.h"

namespace dircon::multibody {
namespace {

// r(q, v) = ID(q, v, a) - τ_p(q, v) - J(q)ᵀλ with a, λ held fixed.
struct ImplicitResidual {
  const Model& model;
  Data<AD>& data;
  const ConstraintSet& set;
  const Eigen::VectorXd& a;
  const Eigen::VectorXd& lambda;
  template <class S>
  void operator()(const VecX<S>& z, VecX<S>& out) const {
    const int n = model.nv();
    const auto q = z.head(n);
    const auto v = z.tail(n);
    forwardKinematics(model, data, q, v);
    out = inverseDynamics(model, data, a.cast<AD>());
    out -= passiveForces<AD>(model, q, v);
    if (lambda.size() > 0) {
      MatX<AD> J;
      constraintKinematics<AD>(model, data, set, nullptr, &J, nullptr);
      out -= J.transpose() * lambda.cast<AD>();
    }
  }
};

struct ConstrainedMap {
  const Model& model;
  Data<AD>& data;
  const ConstraintSet& set;
  template <class S>
  void operator()(const VecX<S>& z, VecX<S>& out) const {
    const int n = model.nv();
    const auto res = constrainedForwardDynamics(model, data, set, z.head(n), z.segment(n, n), z.tail(model.nu()));
    out.resize(n + res.lambda.size());
    out.head(n) = res.vdot;
    out.tail(res.lambda.size()) = res.lambda;
  }
};

void checkArgs(const char* where, const Model& model, const ConstraintSet& set, const Eigen::VectorXd& q,
               const Eigen::VectorXd& v, const Eigen::VectorXd& u) {
  checkDynamicsArgs(where, model, q.size(), v.size(), u.size());
  checkFinite(where, "q", q);
  checkFinite(where, "v", v);
  checkFinite(where, "u", u);
}

}  // namespace

void forwardDynamicsDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                const Eigen::VectorXd& q, const Eigen::VectorXd& v, const Eigen::VectorXd& u,
                                const Eigen::VectorXd& lambda, ForwardDynamicsDerivatives& out) {
  checkArgs("forwardDynamicsDerivatives", model, set, q, v, u);
  const int d = constraintRows(model, set);
  checkSize("forwardDynamicsDerivatives", "lambda", lambda.size(), d);
  checkFinite("forwardDynamicsDerivatives", "lambda", lambda);
  const int n = model.nv();
  // Values in double.
  forwardKinematics(model, ws.d, q, v);
  Eigen::VectorXd rhs = model.B * u - biasForces(model, ws.d, q, v);
  Eigen::MatrixXd J;
  if (d > 0) {
    constraintKinematics<double>(model, ws.d, set, nullptr, &J, nullptr);
    rhs += J.transpose() * lambda;
  }
  massMatrix(model, ws.d);
  const Eigen::LLT<Eigen::MatrixXd> llt(ws.d.H);
  out.vdot = llt.solve(rhs);
  out.dvdot_du = llt.solve(model.B);
  out.dvdot_dlambda = d > 0 ? Eigen::MatrixXd(llt.solve(J.transpose())) : Eigen::MatrixXd(n, 0);
  // q, v derivatives by implicit differentiation.
  Eigen::VectorXd z(2 * n);
  z << q, v;
  Eigen::MatrixXd dr;
  autodiffJacobian(ImplicitResidual{model, ws.ad, set, out.vdot, lambda}, z, nullptr, dr);
  const Eigen::MatrixXd dvdot = -llt.solve(dr);
  out.dvdot_dq = dvdot.leftCols(n);
  out.dvdot_dv = dvdot.rightCols(n);
}

void constrainedForwardDynamicsDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                           const Eigen::VectorXd& u, ConstrainedDynamicsDerivatives& out) {
  checkArgs("constrainedForwardDynamicsDerivatives", model, set, q, v, u);
  const int n = model.nv(), m = model.nu();
  Eigen::VectorXd z(2 * n + m);
  z << q, v, u;
  Eigen::VectorXd val;
  Eigen::MatrixXd jac;
  autodiffJacobian(ConstrainedMap{model, ws.ad, set}, z, &val, jac);
  const int d = static_cast<int>(val.size()) - n;
  out.vdot = val.head(n);
  out.lambda = val.tail(d);
  out.rank = constrainedForwardDynamics(model, ws.d, set, q, v, u).rank;
  out.dvdot_dq = jac.block(0, 0, n, n);
  out.dvdot_dv = jac.block(0, n, n, n);
  out.dvdot_du = jac.block(0, 2 * n, n, m);
  out.dlambda_dq = jac.block(n, 0, d, n);
  out.dlambda_dv = jac.block(n, n, d, n);
  out.dlambda_du = jac.block(n, 2 * n, d, m);
}

}  // namespace dircon::multibody
