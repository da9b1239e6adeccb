#pragma once
// Running costs h ℓ(x_k, u_k) (paper eq. 7/9), one binding per knot.
#include "dircon/fast_jacobians.h"
#include "dircon/term.h"
#include "dircon/workspace.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

/// h · uᵀ R u with diagonal R. Local variables: u (m) [, h].
class EffortCost : public AutoDiffTerm<EffortCost> {
 public:
  EffortCost(Eigen::VectorXd R_diag, bool free_h, double h, double weight = 1.0)
      : R_(std::move(R_diag)), free_h_(free_h), h_(h), w_(weight) {}
  std::string name() const override { return "effort"; }
  int rows() const override { return 1; }
  int vars() const override { return static_cast<int>(R_.size()) + (free_h_ ? 1 : 0); }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int m = static_cast<int>(R_.size());
    S c(0.0);
    for (int i = 0; i < m; ++i) c += R_(i) * z(i) * z(i);
    const S h = free_h_ ? z(m) : S(h_);
    out.resize(1);
    out(0) = w_ * h * c;
  }

 private:
  Eigen::VectorXd R_;
  bool free_h_;
  double h_, w_;
};

/// h · w |f̄(x, u, λ)|², the paper's smoothing acceleration penalty (§IV-A).
/// Local variables: x (2n), u (m), λ (d) [, h].
class AccelerationCost : public AutoDiffTerm<AccelerationCost> {
 public:
  /// `knot_cache` may be shared by the terms of one mode (fast_jacobians.h).
  AccelerationCost(const multibody::Model& model, const multibody::ConstraintSet& set, double weight, bool free_h,
                   double h, std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr)
      : model_(model), set_(set), w_(weight), free_h_(free_h), h_(h), ws_(model),
        knots_(knot_cache ? std::move(knot_cache) : std::make_shared<KnotDynamicsCache>()),
        d_(multibody::constraintRows(model, set)) {}
  std::string name() const override { return "acceleration"; }
  int rows() const override { return 1; }
  int vars() const override { return 2 * model_.nq() + model_.nu() + d_ + (free_h_ ? 1 : 0); }
  /// Value from eval<double>; Jacobian by the chain rule (fast_jacobians.h),
  /// equal to evaluateAutodiff()'s to rounding.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq(), m = model_.nu();
    const multibody::VecX<S> a = multibody::forwardDynamics(model_, ws_.get<S>(), set_, z.head(n), z.segment(n, n),
                                                            z.segment(2 * n, m), z.segment(2 * n + m, d_));
    const S h = free_h_ ? z(2 * n + m + d_) : S(h_);
    out.resize(1);
    out(0) = w_ * h * a.squaredNorm();
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  double w_;
  bool free_h_;
  double h_;
  Workspace ws_;
  std::shared_ptr<KnotDynamicsCache> knots_;
  int d_;
};

/// A linear constraint A z_local (bounds set at binding), e.g. periodicity
/// x_N − P x_0 = 0 or a minimum average speed.
class LinearTerm : public Term {
 public:
  LinearTerm(Eigen::MatrixXd A, std::string name) : A_(std::move(A)), name_(std::move(name)) {}
  std::string name() const override { return name_; }
  int rows() const override { return static_cast<int>(A_.rows()); }
  int vars() const override { return static_cast<int>(A_.cols()); }
  void evaluate(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override {
    value = A_ * z;
    if (jac) *jac = A_;
  }

 private:
  Eigen::MatrixXd A_;
  std::string name_;
};

}  // namespace dircon::transcription
