#include "multibody/linearization.h"

#include <sstream>

#include "common/check.h"
#include "multibody/analytic_derivatives.h"
#include "multibody/constraint_derivatives.h"

namespace dircon::multibody {

PinnedRows pinIndependentRows(const Model& model, const ConstraintSet& set, const Eigen::VectorXd& q_nominal) {
  const char* where = "pinIndependentRows";
  checkSize(where, "q_nominal", q_nominal.size(), model.nq());
  checkFinite(where, "q_nominal", q_nominal);
  PinnedRows p;
  p.d = constraintRows(model, set);
  if (p.d == 0) return p;
  Data<double> data(model);
  forwardKinematics(model, data, q_nominal);
  Eigen::MatrixXd J;
  constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
  if (independentRows(J, p.rows) == 0) {
    std::ostringstream os;
    os << where << ": argument 'q_nominal': the constraint Jacobian of model '" << model.name << "' (" << p.d
       << " rows) has rank 0 there";
    throw ArgumentError(os.str());
  }
  return p;
}

void manifoldLinearization(const Model& model, Data<double>& data, const ConstraintSet& set,
                           const PinnedRows& pinned, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                           Eigen::MatrixXd& F, Eigen::MatrixXd* J_out, Eigen::MatrixXd* dJv_dq_out) {
  const char* where = "manifoldLinearization";
  checkSize(where, "q", q.size(), model.nq());
  checkSize(where, "v", v.size(), model.nv());
  checkFinite(where, "q", q);
  checkFinite(where, "v", v);
  const int n = model.nv(), d = constraintRows(model, set), r = pinned.rank();
  if (pinned.d != d) {
    std::ostringstream os;
    os << where << ": argument 'pinned' was chosen for " << pinned.d << " constraint rows, the set has " << d;
    throw ArgumentError(os.str());
  }
  Eigen::MatrixXd J, dJv;
  if (d > 0) {
    forwardKinematics(model, data, q);
    constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
    constraintVelocityDerivative(model, data, set, v, dJv);
  } else {
    J.resize(0, n);
    dJv.resize(0, n);
  }
  // F = [J_r 0; ∂(J v)/∂q|_r J_r] on the pinned rows.
  F.setZero(2 * r, 2 * n);
  F.topLeftCorner(r, n) = J(pinned.rows, Eigen::all);
  F.bottomLeftCorner(r, n) = dJv(pinned.rows, Eigen::all);
  F.bottomRightCorner(r, n) = J(pinned.rows, Eigen::all);
  if (J_out) *J_out = std::move(J);
  if (dJv_dq_out) *dJv_dq_out = std::move(dJv);
}

void linearizeConstrainedDynamics(const Model& model, DerivativeWorkspace& ws, const ConstraintSet& set,
                                  const PinnedRows& pinned, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                                  const Eigen::VectorXd& u, ConstrainedLinearization& out) {
  const int n = model.nv(), m = model.nu();
  ConstrainedDynamicsDerivatives D;
  constrainedForwardDynamicsDerivativesAnalytic(model, ws, set, q, v, u, D);
  if (D.rank != pinned.rank()) {
    std::ostringstream os;
    os << "linearizeConstrainedDynamics: the constraint Jacobian of model '" << model.name << "' has rank " << D.rank
       << " at argument 'q', the pinned rows have rank " << pinned.rank() << " (the mode's rank changed)";
    throw ArgumentError(os.str());
  }
  out.vdot = D.vdot;
  out.lambda = D.lambda;
  out.A.setZero(2 * n, 2 * n);
  out.A.topRightCorner(n, n).setIdentity();
  out.A.bottomLeftCorner(n, n) = D.dvdot_dq;
  out.A.bottomRightCorner(n, n) = D.dvdot_dv;
  out.B.setZero(2 * n, m);
  out.B.bottomRows(n) = D.dvdot_du;
  manifoldLinearization(model, ws.d, set, pinned, q, v, out.F, &out.J, &out.dJv_dq);
}

}  // namespace dircon::multibody
