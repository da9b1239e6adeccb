#include "multibody/derivatives.h"

#include "multibody/jacobian.h"

namespace dircon::multibody {
namespace {

/// Jᵀx for an AD matrix J and a constant x: one multiply per direction per
/// entry (casting x to AD would double that).
VecX<AD> transposeTimes(const MatX<AD>& J, const Eigen::VectorXd& x) {
  VecX<AD> y(J.cols());
  for (Eigen::Index j = 0; j < J.cols(); ++j) {
    AD s(0.0);
    for (Eigen::Index i = 0; i < J.rows(); ++i) s += J(i, j) * x(i);
    y(j) = s;
  }
  return y;
}

/// J x for an AD matrix J and a constant x.
VecX<AD> times(const MatX<AD>& J, const Eigen::VectorXd& x) {
  VecX<AD> y(J.rows());
  for (Eigen::Index i = 0; i < J.rows(); ++i) {
    AD s(0.0);
    for (Eigen::Index j = 0; j < J.cols(); ++j) s += J(i, j) * x(j);
    y(i) = s;
  }
  return y;
}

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
    out = inverseDynamics(model, data, a);
    out -= passiveForces<AD>(model, q, v);
    if (lambda.size() > 0) {
      MatX<AD> J;
      constraintKinematics<AD>(model, data, set, nullptr, &J, nullptr);
      out -= transposeTimes(J, lambda);
    }
  }
};

// With v̇ = a, λ and w held fixed, the pieces whose (q, v) derivatives the
// implicit differentiation of the constrained dynamics needs, stacked:
//   [ ID(q, v, a) − τ_p(q, v)   (nv)
//     J(q)ᵀ λ                   (nv)
//     J(q) a + J̇(q, v) v        (d)   constraint acceleration α (eq. 5)
//     J(q) w                    (d) ]
struct ConstrainedResidual {
  const Model& model;
  Data<AD>& data;
  const ConstraintSet& set;
  const Eigen::VectorXd& a;
  const Eigen::VectorXd& lambda;
  const Eigen::VectorXd& w;
  template <class S>
  void operator()(const VecX<S>& z, VecX<S>& out) const {
    const int n = model.nv();
    const int d = static_cast<int>(lambda.size());
    const auto q = z.head(n);
    const auto v = z.tail(n);
    forwardKinematics(model, data, q, v);
    out.resize(2 * n + 2 * d);
    out.head(n) = inverseDynamics(model, data, a);
    out.head(n) -= passiveForces<AD>(model, q, v);
    MatX<AD> J;
    VecX<AD> Jdotv;
    constraintKinematics<AD>(model, data, set, nullptr, &J, &Jdotv);
    out.segment(n, n) = transposeTimes(J, lambda);
    out.segment(2 * n, d) = Jdotv + times(J, a);
    out.tail(d) = times(J, w);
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
  out.dvdot_du = model.nu() > 0 ? Eigen::MatrixXd(llt.solve(model.B)) : Eigen::MatrixXd(n, 0);  // Eigen reads B(0,0) of an empty B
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

void constrainedDynamicsValues(const char* where, const Model& model, DerivativeWorkspace& ws,
                               const ConstraintSet& set, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                               const Eigen::VectorXd& u, ConstrainedDynamicsDerivatives& out) {
  checkArgs(where, model, set, q, v, u);
  const auto val = constrainedForwardDynamics(model, ws.d, set, q, v, u, ws.factors);
  out.vdot = val.vdot;
  out.lambda = val.lambda;
  out.rank = val.rank;
}

void constrainedForwardDynamicsDerivatives(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                           const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                           const Eigen::VectorXd& u, ConstrainedDynamicsDerivatives& out) {
  constrainedDynamicsValues("constrainedForwardDynamicsDerivatives", model, ws, set, q, v, u, out);
  const KktFactors<double>& f = ws.factors;
  const int n = model.nv(), m = model.nu(), nz = 2 * n + m;
  const int d = static_cast<int>(out.lambda.size()), r = out.rank;
  const std::vector<int>& rows = f.rows;  // the r independent rows J_r of J = T J_r
  // P = (Jᵀ)⁺ = T (TᵀT)⁻¹ (J_r J_rᵀ)⁻¹ J_r (d x nv); N = I − P Jᵀ projects
  // onto null(Jᵀ) (zero at full rank).
  Eigen::MatrixXd P;
  if (r == d) P.resize(0, n);  // not needed: λ = μ, dλ = dμ
  else P = forcePseudoInverse(f);
  const Eigen::VectorXd w = r == d ? Eigen::VectorXd::Zero(n) : Eigen::VectorXd(P.transpose() * out.lambda);
  // One AD pass over z = (q, v): G = ∂/∂z [ID − τ_p; Jᵀλ; J v̇ + J̇v; J w].
  Eigen::VectorXd z(2 * n);
  z << q, v;
  Eigen::MatrixXd G;
  autodiffJacobian(ConstrainedResidual{model, ws.ad, set, out.vdot, out.lambda, w}, z, nullptr, G);
  // Implicit differentiation over all directions (q, v, u), nv x nz each:
  //   H dv̇ − J_rᵀ dμ = R1 := −∂(ID − τ_p − Jᵀλ) + B du,   J_r dv̇ = R2 := −∂_r(J v̇ + J̇v),
  //   dv̇ = H⁻¹(R1 + J_rᵀ dμ),   (J_r H⁻¹ J_rᵀ) dμ = R2 − J_r H⁻¹ R1.
  // With f = Jᵀλ = J_rᵀμ and λ = (Jᵀ)⁺ f, the derivative of the pseudo-inverse at
  // constant rank gives dλ = −P dJᵀλ + N dJ (Pᵀλ) + P df, and df = dJᵀλ + J_rᵀ dμ, so
  //   dλ = P J_rᵀ dμ + N ∂(J w) = T (TᵀT)⁻¹ dμ + N ∂(J w)   (= dμ at full rank).
  // Both solved by kktSensitivity (kkt.h), dλ by forceSensitivity.
  Eigen::MatrixXd dvdot = Eigen::MatrixXd::Zero(n, nz);
  dvdot.leftCols(2 * n) = G.middleRows(n, n) - G.topRows(n);
  dvdot.rightCols(m) = model.B;
  Eigen::MatrixXd dmu = Eigen::MatrixXd::Zero(r, nz);
  for (int i = 0; i < r; ++i) dmu.row(i).head(2 * n) = -G.row(2 * n + rows[i]);
  kktSensitivity(f, dvdot, dmu);
  const Eigen::MatrixXd dlambda =
      d > 0 ? forceSensitivity(f, dmu, P, G.bottomRows(d).leftCols(n)) : Eigen::MatrixXd(0, nz);
  out.dvdot_dq = dvdot.leftCols(n);
  out.dvdot_dv = dvdot.middleCols(n, n);
  out.dvdot_du = dvdot.rightCols(m);
  out.dlambda_dq = dlambda.leftCols(n);
  out.dlambda_dv = dlambda.middleCols(n, n);
  out.dlambda_du = dlambda.rightCols(m);
}

}  // namespace dircon::multibody
