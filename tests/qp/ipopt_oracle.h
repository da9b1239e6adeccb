#pragma once
// The independent oracle for the QP tests and benchmark: the same QP as a
// dircon::nlp::Problem (one quadratic cost term, one
// transcription::LinearTerm per constraint group) solved by the project's Ipopt adapter. The adapter
// offers only Ipopt's limited-memory Hessian, so Ipopt does not see H
// directly; tolerances are tightened to make its optimum good to ~1e-10.
#include <memory>

#include "transcription/costs.h"
#include "nlp/ipopt_solver.h"
#include "nlp/problem.h"
#include "qp/problem.h"

namespace dircon::qp::testing {

/// ½xᵀHx + gᵀx as a one-row cost term.
class QuadraticCostTerm : public nlp::Term {
 public:
  QuadraticCostTerm(Eigen::MatrixXd H, Eigen::VectorXd g) : H_(std::move(H)), g_(std::move(g)) {}
  std::string name() const override { return "qp_cost"; }
  int rows() const override { return 1; }
  int vars() const override { return static_cast<int>(g_.size()); }
  void evaluate(const Eigen::VectorXd& x, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    const Eigen::VectorXd Hx = H_ * x;
    value.resize(1);
    value(0) = 0.5 * x.dot(Hx) + g_.dot(x);
    if (jac) *jac = (Hx + g_).transpose();
  }

 private:
  Eigen::MatrixXd H_;
  Eigen::VectorXd g_;
};

inline nlp::Problem toNlp(const Problem& qp) {
  const int n = qp.numVariables();
  const double inf = std::numeric_limits<double>::infinity();
  nlp::Problem nlp;
  const Eigen::VectorXd lo = qp.hasBounds() ? qp.x_lo : Eigen::VectorXd::Constant(n, -inf);
  const Eigen::VectorXd hi = qp.hasBounds() ? qp.x_hi : Eigen::VectorXd::Constant(n, inf);
  // Start at the box midpoint where finite (Ipopt pushes it inside anyway).
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) {
    if (std::isfinite(lo(i)) && std::isfinite(hi(i))) x0(i) = 0.5 * (lo(i) + hi(i));
    else if (std::isfinite(lo(i))) x0(i) = lo(i) + 1.0;
    else if (std::isfinite(hi(i))) x0(i) = hi(i) - 1.0;
  }
  nlp.addVariables("x", n, lo, hi, x0);
  std::vector<int> vars(n);
  for (int i = 0; i < n; ++i) vars[i] = i;
  nlp.addCost(std::make_shared<QuadraticCostTerm>(qp.H, qp.g), vars, "qp_cost");
  if (qp.numEqualities() > 0)
    nlp.addConstraint(std::make_shared<transcription::LinearTerm>(qp.A_eq, "A_eq"), vars, qp.b_eq, qp.b_eq,
                      "A_eq");
  if (qp.numInequalities() > 0)
    nlp.addConstraint(std::make_shared<transcription::LinearTerm>(qp.C, "C"), vars, qp.c_lo, qp.c_hi, "C");
  return nlp;
}

inline nlp::IpoptOptions oracleOptions() {
  nlp::IpoptOptions o;
  o.tol = 1e-12;
  o.constr_viol_tol = 1e-12;
  o.acceptable_tol = 1e-10;
  o.bound_relax_factor = 0.0;
  o.max_iter = 3000;
  o.print_level = 0;
  return o;
}

inline nlp::SolveResult solveWithIpopt(const Problem& qp,
                                       const nlp::IpoptOptions& options = oracleOptions()) {
  return nlp::solveWithIpopt(toNlp(qp), options);
}

}  // namespace dircon::qp::testing
