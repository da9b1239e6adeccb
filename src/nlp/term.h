#pragma once
// One cost or constraint kind (Drake / ifopt style): created once, bound to
// the decision variables of every knot it applies to. A term sees only its
// local variable vector z_local (the bound variables, in binding order) and
// gives its values, the dense Jacobian block ∂value/∂z_local and, for the
// exact Hessian of the Lagrangian (hessian.h), the dense block
// Σ_r w_r ∂²value_r/∂z_local².
#include <memory>
#include <string>

#include <Eigen/Core>

#include "multibody/jacobian.h"

namespace dircon::nlp {

class Term {
 public:
  virtual ~Term() = default;
  /// Kind name, e.g. "collocation_defect"; bindings add the knot index.
  virtual std::string name() const = 0;
  virtual int rows() const = 0;
  virtual int vars() const = 0;
  /// value (rows) and, if jac is non-null, ∂value/∂z_local (rows x vars).
  virtual void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const = 0;
  /// H = Σ_r w_r ∇²value_r(z_local) (vars x vars, symmetric; w has rows()
  /// entries). The default throws std::logic_error naming the term: a term
  /// used with the exact Hessian must override it (or hessianIsZero()).
  virtual void hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const;
  /// True if every value row is affine in z_local (no Hessian block at all).
  virtual bool hessianIsZero() const { return false; }
};

/// A term whose values come from one templated function
/// `template <class S> void eval(const VecX<S>& z, VecX<S>& out) const`
/// in Derived; the Jacobian is exact, by forward-mode autodiff.
template <class Derived>
class AutoDiffTerm : public Term {
  struct EvalFn {
    const Derived& d;
    template <class S>
    void operator()(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
      d.eval(z, out);
    }
  };

 public:
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    const auto& self = static_cast<const Derived&>(*this);
    if (!jac) {
      multibody::VecX<double> out;
      self.eval(z_local, out);
      value = out;
      return;
    }
    multibody::autodiffJacobian(EvalFn{self}, z_local, &value, *jac);
  }
  /// Forward-over-forward AD of eval<AD2> (hessian.h); defined and
  /// instantiated for the project's terms in term_hessians.cpp.
  void hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override;
  /// The reference: values from eval<double>, Jacobian by AD over all of
  /// z_local, whatever evaluate() a Derived overrides it with.
  void evaluateAutodiff(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const {
    AutoDiffTerm<Derived>::evaluate(z_local, value, jac);
  }
};

}  // namespace dircon::nlp
