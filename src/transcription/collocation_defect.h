#pragma once
// The collocation defects between two knots, k and k+1:
//
//  * DIRCON's projected Hermite–Simpson defect, paper eq. (8):
//      ḡ = ẋ_s(t_k + h/2) − [ v_c + J(q_c)ᵀ γ̄ ;  f̄(x_c, u_c, λ̄) ]
//    with the cubic Hermite spline through (x_k, ẋ_k), (x_{k+1}, ẋ_{k+1}),
//      ẋ_k = [v_k ; f̄(x_k, u_k, λ_k)]                          (eq. 2)
//      x_c = ½(x_k + x_{k+1}) + h/8 (ẋ_k − ẋ_{k+1})
//      ẋ_s(t_k + h/2) = 3/(2h) (x_{k+1} − x_k) − ¼(ẋ_k + ẋ_{k+1})
//      u_c = ½(u_k + u_{k+1})   (first-order hold).
//    λ̄ (force) and γ̄ (velocity correction) are the collocation-point slack
//    variables that project the spline slope onto the manifold (Fig. 4).
//  * without γ̄: classical Hermite–Simpson, eq. (6), used by the naive and the
//    Baumgarte baselines (λ̄ is then pinned by an acceleration constraint);
//  * backward Euler: x_{k+1} − x_k − h [v_{k+1} ; f̄(x_{k+1}, u_{k+1}, λ_{k+1})].
//
// Local variables, in order: x_k (2n), u_k (m), λ_k (d), x_{k+1}, u_{k+1},
// λ_{k+1}, λ̄ (d_s), γ̄ (d_s, DIRCON only), h (1, if the time step is free).
// Rows: 2n.
//
// DIRCON's slack on the independent rows only (d_s = r = rank J ≤ d): with
// `slack_rows` S (the mode's independent rows, chosen at its nominal pose)
// the defect uses λ̄ = E_S λ̄_S and γ̄ = E_S γ̄_S (E_S scatters into the d
// rows), i.e. J(q_c)ᵀγ̄ = J_S(q_c)ᵀγ̄_S and the force J_S(q_c)ᵀλ̄_S. Both span
// the same corrections as the full J(q_c)ᵀ as long as the rank is constant
// (§II-A), but without its near-null directions: where J has dependent rows
// at the knots (toe and heel x rows of a flat foot), those rows differ at q_c
// by O(h⁴) only, so the full J(q_c)ᵀ has a singular value of O(h⁴) along
// which huge opposite λ̄ (or γ̄) buy a finite wrench, and the optimiser
// wanders off along it. Empty S: all d rows (the naive and Baumgarte
// Hermite–Simpson baselines pin λ̄ by their midpoint acceleration rows).
#include "transcription/fast_jacobians.h"
#include "transcription/manifold_constraints.h"
#include "nlp/term.h"
#include "transcription/workspace.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

enum class DefectKind {
  kDircon,           ///< eq. (8): λ̄ and γ̄
  kHermiteSimpson,   ///< eq. (6): λ̄ only
  kBackwardEuler,    ///< first order, implicit in x_{k+1}
};

/// Hermite–Simpson midpoint state x_c and spline slope ẋ_s(t_k + h/2).
template <class S, class D1, class D2, class D3, class D4>
void hermiteMidpoint(const Eigen::MatrixBase<D1>& x0, const Eigen::MatrixBase<D2>& xdot0,
                     const Eigen::MatrixBase<D3>& x1, const Eigen::MatrixBase<D4>& xdot1, const S& h,
                     multibody::VecX<S>& x_c, multibody::VecX<S>& xdot_c) {
  x_c = 0.5 * (x0 + x1) + (h / 8.0) * (xdot0 - xdot1);
  xdot_c = (1.5 / h) * (x1 - x0) - 0.25 * (xdot0 + xdot1);
}

/// The Hermite–Simpson segment from the local variables laid out as in
/// CollocationDefect (x_k, u_k, λ_k, x_{k+1}, u_{k+1}, λ_{k+1}, ...): knot
/// slopes from f̄ (eq. 2), then the midpoint state x_c, the spline slope there
/// and the first-order-hold input u_c.
template <class S>
void hermiteSegment(const multibody::Model& model, const multibody::ConstraintSet& set, multibody::Data<S>& data,
                    const multibody::VecX<S>& z, const S& h, multibody::VecX<S>& x_c, multibody::VecX<S>& xdot_c,
                    multibody::VecX<S>& u_c) {
  const int n = model.nv(), m = model.nu(), d = multibody::constraintRows(model, set);
  const int K = 2 * n + m + d;
  const auto x0 = z.segment(0, 2 * n);
  const auto x1 = z.segment(K, 2 * n);
  const auto u0 = z.segment(2 * n, m);
  const auto u1 = z.segment(K + 2 * n, m);
  multibody::VecX<S> xd0(2 * n), xd1(2 * n);
  xd0.head(n) = x0.tail(n);
  xd0.tail(n) = multibody::forwardDynamics(model, data, set, x0.head(n), x0.tail(n), u0, z.segment(2 * n + m, d));
  xd1.head(n) = x1.tail(n);
  xd1.tail(n) =
      multibody::forwardDynamics(model, data, set, x1.head(n), x1.tail(n), u1, z.segment(K + 2 * n + m, d));
  hermiteMidpoint<S>(x0, xd0, x1, xd1, h, x_c, xdot_c);
  u_c = 0.5 * (u0 + u1);
}

class CollocationDefect : public nlp::AutoDiffTerm<CollocationDefect> {
 public:
  /// `h_fixed` is used when `free_time_step` is false.
  /// `knot_cache` may be shared by the terms of one mode (fast_jacobians.h).
  /// `slack_rows`: the rows of λ̄ and γ̄ that are variables (kDircon only;
  /// empty: all d), increasing, in [0, d); else ArgumentError.
  CollocationDefect(const multibody::Model& model, const multibody::ConstraintSet& set, DefectKind kind,
                    bool free_time_step, double h_fixed, std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr,
                    std::vector<int> slack_rows = {});

  std::string name() const override {
    switch (kind_) {
      case DefectKind::kDircon: return "dircon_defect";
      case DefectKind::kHermiteSimpson: return "hermite_simpson_defect";
      case DefectKind::kBackwardEuler: return "backward_euler_defect";
    }
    return "defect";
  }
  int rows() const override { return 2 * n_; }
  int vars() const override { return 2 * knotVars() + numSlack() + (free_h_ ? 1 : 0); }
  int knotVars() const { return 2 * n_ + m_ + d_; }
  int numSlack() const {
    return kind_ == DefectKind::kDircon ? 2 * ds_ : kind_ == DefectKind::kHermiteSimpson ? d_ : 0;
  }
  /// The rows of λ̄ and γ̄ that are variables (all d unless reduced).
  const std::vector<int>& slackRows() const { return slack_; }
  /// Value from eval<double>; Jacobian by the chain rule (fast_jacobians.h),
  /// equal to evaluateAutodiff()'s to rounding.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  /// Per-point second derivatives composed by the chain rule
  /// (segment_hessians.h); AutoDiffTerm::hessian stays the nested-AD reference.
  void hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override;

  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    if (!reduced()) return evalFull(z, out);
    evalFull(expandSlack(z), out);
  }

 private:
  bool reduced() const { return ds_ < d_; }
  /// The local variables with λ̄, γ̄ scattered into all d rows (zeros elsewhere).
  template <class S>
  multibody::VecX<S> expandSlack(const multibody::VecX<S>& z) const {
    const int K = knotVars();
    multibody::VecX<S> full = multibody::VecX<S>::Zero(2 * K + 2 * d_ + (free_h_ ? 1 : 0));
    full.head(2 * K) = z.head(2 * K);
    for (int i = 0; i < ds_; ++i) {
      full(2 * K + slack_[i]) = z(2 * K + i);
      full(2 * K + d_ + slack_[i]) = z(2 * K + ds_ + i);
    }
    if (free_h_) full(full.size() - 1) = z(z.size() - 1);
    return full;
  }
  /// evaluate() on the full slack layout (ds = d).
  void evaluateFull(const Eigen::VectorXd& z, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const;
  template <class S>
  void evalFull(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    using multibody::VecX;
    const int K = knotVars();
    const S h = free_h_ ? z(z.size() - 1) : S(h_);
    auto& data = ws_.get<S>();
    out.resize(2 * n_);
    if (kind_ == DefectKind::kBackwardEuler) {
      const auto x0 = z.segment(0, 2 * n_);
      const auto x1 = z.segment(K, 2 * n_);
      const VecX<S> a1 = multibody::forwardDynamics(model_, data, set_, x1.head(n_), x1.tail(n_),
                                                    z.segment(K + 2 * n_, m_), z.segment(K + 2 * n_ + m_, d_));
      out.head(n_) = x1.head(n_) - x0.head(n_) - h * x1.tail(n_);
      out.tail(n_) = x1.tail(n_) - x0.tail(n_) - h * a1;
      return;
    }
    VecX<S> xc, xdc, uc;
    hermiteSegment(model_, set_, data, z, h, xc, xdc, uc);
    const auto lc = z.segment(2 * K, d_);
    const VecX<S> ac = multibody::forwardDynamics(model_, data, set_, xc.head(n_), xc.tail(n_), uc, lc);
    out.head(n_) = xdc.head(n_) - xc.tail(n_);
    out.tail(n_) = xdc.tail(n_) - ac;
    if (kind_ == DefectKind::kDircon && d_ > 0) {
      // Velocity correction J(q_c)ᵀ γ̄ (kinematics at q_c are current in `data`).
      multibody::MatX<S> Jc;
      multibody::constraintKinematics<S>(model_, data, set_, nullptr, &Jc, nullptr);
      out.head(n_) -= Jc.transpose() * z.segment(2 * K + d_, d_);
    }
  }

  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  DefectKind kind_;
  bool free_h_;
  double h_;
  Workspace ws_;
  std::shared_ptr<KnotDynamicsCache> knots_;
  mutable HermiteSegmentJacobian seg_;
  int n_, m_, d_;
  std::vector<int> slack_;  ///< rows of λ̄, γ̄ that are variables
  int ds_;                  ///< slack_.size()
};

/// Acceleration constraint at the collocation point, for the baselines that
/// pin λ̄ by it instead of projecting (naive Hermite–Simpson, Baumgarte):
///   α(x_c, u_c, λ̄) + 2a ψ(x_c) + a² (φ(q_c) − φ_target) = 0  on the target
/// rows, a = 0 for the naive formulation; the a² term only where the row has
/// a fixed target (RowTarget::free_position false). Local variables as CollocationDefect of
/// kind kHermiteSimpson: x_k, u_k, λ_k, x_{k+1}, u_{k+1}, λ_{k+1}, λ̄ [, h].
class MidpointAcceleration : public nlp::AutoDiffTerm<MidpointAcceleration> {
 public:
  /// `knot_cache` may be shared by the terms of one mode (fast_jacobians.h).
  MidpointAcceleration(const multibody::Model& model, const multibody::ConstraintSet& set,
                       std::vector<RowTarget> targets, double baumgarte_rate, bool free_time_step, double h_fixed,
                       std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr)
      : model_(model), set_(set), targets_(std::move(targets)), a_(baumgarte_rate),
        free_h_(free_time_step), h_(h_fixed), ws_(model),
        knots_(knot_cache ? std::move(knot_cache) : std::make_shared<KnotDynamicsCache>()), n_(model.nv()), m_(model.nu()),
        d_(multibody::constraintRows(model, set)) {}
  std::string name() const override { return "midpoint_acceleration"; }
  int rows() const override { return static_cast<int>(targets_.size()); }
  int vars() const override { return 2 * (2 * n_ + m_ + d_) + d_ + (free_h_ ? 1 : 0); }
  /// Value from eval<double>; Jacobian by the chain rule (fast_jacobians.h),
  /// equal to evaluateAutodiff()'s to rounding.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int K = 2 * n_ + m_ + d_;
    const S h = free_h_ ? z(z.size() - 1) : S(h_);
    auto& data = ws_.get<S>();
    multibody::VecX<S> xc, xdc, uc;
    hermiteSegment(model_, set_, data, z, h, xc, xdc, uc);
    const multibody::VecX<S> ac =
        multibody::forwardDynamics(model_, data, set_, xc.head(n_), xc.tail(n_), uc, z.segment(2 * K, d_));
    accelerationResidual(model_, data, set_, targets_, a_, xc.tail(n_), ac, out);
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  std::vector<RowTarget> targets_;
  double a_;
  bool free_h_;
  double h_;
  Workspace ws_;
  std::shared_ptr<KnotDynamicsCache> knots_;
  mutable HermiteSegmentJacobian seg_;
  int n_, m_, d_;
};

}  // namespace dircon::transcription
