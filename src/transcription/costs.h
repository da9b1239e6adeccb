#pragma once
// Running costs ∫ ℓ dt (paper eqs. 7/9), one binding per segment, by the
// transcription's Quadrature (quadrature.h).
#include <vector>

#include "transcription/fast_jacobians.h"
#include "transcription/knot_accelerations.h"
#include "nlp/term.h"
#include "transcription/quadrature.h"
#include "transcription/workspace.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

/// One segment's share of w ∫ yᵀ R y dt (diagonal R) by a Quadrature
/// (quadrature.h): w h (w0 y_kᵀRy_k + wc y_cᵀRy_c + w1 y_{k+1}ᵀRy_{k+1}),
/// with y_c either its own variable (λ̄_k for forces) or the first-order
/// hold ½(y_k + y_{k+1}) (u_c for inputs). An explicit y_c may hold only the
/// rows `mid_rows` of y (DIRCON's λ̄ on the independent rows): its term is
/// then y_cᵀ R_S y_c with R_S the diagonal of those rows.
/// Local variables: y_k (p), y_{k+1} (p) [, y_c (p, or |mid_rows|) if explicit_mid] [, h].
class QuadraticSegmentCost : public nlp::Term {
 public:
  QuadraticSegmentCost(std::string name, Eigen::VectorXd R_diag, Quadrature rule, bool explicit_mid, bool free_h,
                       double h, double weight = 1.0, const std::vector<int>& mid_rows = {})
      : name_(std::move(name)), R_(std::move(R_diag)), rule_(rule), explicit_mid_(explicit_mid), free_h_(free_h),
        h_(h), w_(weight), R_mid_(mid_rows.empty() ? R_ : Eigen::VectorXd(R_(mid_rows))) {}
  std::string name() const override { return name_; }
  int rows() const override { return 1; }
  int vars() const override {
    return 2 * static_cast<int>(R_.size()) + (explicit_mid_ ? static_cast<int>(R_mid_.size()) : 0) + (free_h_ ? 1 : 0);
  }
  /// Value and its exact gradient (a quadratic form: no AD needed).
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  /// The constant Hessian of the quadratic form, and with a free h the
  /// mixed ∂²c/∂h∂y = (∂c/∂y)/h (c is linear in h); ∂²c/∂h² = 0.
  void hessian(const Eigen::VectorXd& z, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override;

 private:
  std::string name_;
  Eigen::VectorXd R_;
  Quadrature rule_;
  bool explicit_mid_, free_h_;
  double h_, w_;
  Eigen::VectorXd R_mid_;  ///< R on the rows of an explicit y_c
};

/// One segment's share of w ∫ |v̇|² dt, the paper's smoothing acceleration
/// penalty (§IV-A), by a Quadrature: w h (w0 |a_k|² + wc |a_c|² + w1 |a_{k+1}|²)
/// with a_i = f̄(x_i, u_i, λ_i) (eq. 2) at the knots and, at the collocation
/// point, the Hermite spline's slope a_c = v̇_s(t_c) = 3/(2h)(v_{k+1} − v_k)
/// − ¼(a_k + a_{k+1}) (eqs. 6, 8: equal to f̄(x_c, u_c, λ̄_k) on a feasible
/// point). Local variables: x_k (2n), u_k (m), λ_k (d), x_{k+1}, u_{k+1}, λ_{k+1} [, h].
class AccelerationCost : public SegmentKnotTerm<AccelerationCost> {
 public:
  AccelerationCost(const multibody::Model& model, const multibody::ConstraintSet& set, double weight, Quadrature rule,
                   bool free_h, double h, std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr)
      : SegmentKnotTerm(model, set, free_h, h, std::move(knot_cache)), w_(weight), rule_(rule) {}
  std::string name() const override { return "acceleration"; }
  int rows() const override { return 1; }
  /// Value from eval<double>; Jacobian by the chain rule (fast_jacobians.h),
  /// equal to evaluateAutodiff()'s to rounding.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  /// Per-point second derivatives of f̄ composed by the chain rule
  /// (segment_hessians.h); AutoDiffTerm::hessian stays the nested-AD reference.
  void hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq(), K = knotVars();
    const auto [a0, a1] = knotAccelerations(z);
    const S h = step(z);
    const multibody::VecX<S> ac = (1.5 / h) * (z.segment(K + n, n) - z.segment(n, n)) - 0.25 * (a0 + a1);
    out.resize(1);
    out(0) = w_ * h * (rule_.w0 * a0.squaredNorm() + rule_.wc * ac.squaredNorm() + rule_.w1 * a1.squaredNorm());
  }

 private:
  double w_;
  Quadrature rule_;
};

/// w Σ_i z_i², e.g. the regularisation of an impulse Λ (not integrated in
/// time). Exact gradient 2 w z.
class SquaredNormCost : public nlp::Term {
 public:
  SquaredNormCost(int size, double weight, std::string name) : n_(size), w_(weight), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  int rows() const override { return 1; }
  int vars() const override { return n_; }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    value = Eigen::VectorXd::Constant(1, w_ * z.squaredNorm());
    if (jac) *jac = 2.0 * w_ * z.transpose();
  }
  void hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override;

 private:
  int n_;
  double w_;
  std::string name_;
};

/// A linear constraint A z_local (bounds set at binding), e.g. periodicity
/// x_N − P x_0 = 0 or a minimum average speed.
class LinearTerm : public nlp::Term {
 public:
  LinearTerm(Eigen::MatrixXd A, std::string name) : A_(std::move(A)), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  int rows() const override { return static_cast<int>(A_.rows()); }
  int vars() const override { return static_cast<int>(A_.cols()); }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    value = A_ * z;
    if (jac) *jac = A_;
  }
  bool hessianIsZero() const override { return true; }

 private:
  Eigen::MatrixXd A_;
  std::string name_;
};

}  // namespace dircon::transcription
