#pragma once
// The manifold constraints imposed at a knot (paper eq. 9, and eqs. 3-5):
//   φ(q_k) = target,  ψ(x_k) = J v_k = 0,  α(x_k, u_k, λ_k) = J̇v + J f̄ = 0,
// on a chosen subset of the constraint rows: when J is rank-deficient (toe
// and heel of a foot both held), only r = rank(J) independent rows are
// imposed, so that Ipopt sees linearly independent equality constraints.
//
// A contact's φ row targets either a fixed value (the surface height along the
// normal) or a free decision variable of its mode (its tangential position).
#include <vector>

#include "transcription/fast_jacobians.h"
#include "nlp/term.h"
#include "transcription/workspace.h"
#include "multibody/dynamics.h"

namespace dircon::transcription {

/// What one selected row of φ is held at.
struct RowTarget {
  int row = 0;           ///< row of the full constraint vector φ (d rows)
  int anchor = -1;       ///< index into the anchor variables, or -1 for `value`
  double value = 0.0;    ///< fixed target when anchor < 0 and !free_position
  /// A tangential contact row: its position is free (an anchor variable, or,
  /// under Baumgarte stabilisation, no position term at all: only ψ is
  /// stabilised there, since no definition fixes where the contact sits).
  bool free_position = false;
};

/// The acceleration residual on the target rows (eq. 5, optionally
/// Baumgarte stabilised), the one formula of AccelerationConstraint (at a
/// knot) and MidpointAcceleration (at the collocation point):
///   r_i = (J̇v + J a)_i + 2α (J v)_i + α² (φ_i − value_i),
/// the α terms only for α > 0, the α² term only on rows with a fixed target
/// (not free_position). `data` holds the kinematics at (q, v) (e.g. after
/// forwardDynamics there); `a` is the acceleration v̇. Its Jacobian at fixed
/// a is accelerationResidualJacobian (below).
template <class S, class DV, class DA>
void accelerationResidual(const multibody::Model& model, const multibody::Data<S>& data,
                          const multibody::ConstraintSet& set, const std::vector<RowTarget>& targets, double alpha,
                          const Eigen::MatrixBase<DV>& v, const Eigen::MatrixBase<DA>& a, multibody::VecX<S>& out) {
  multibody::VecX<S> phi, Jdotv;
  multibody::MatX<S> J;
  multibody::constraintKinematics<S>(model, data, set, &phi, &J, &Jdotv);
  out.resize(static_cast<Eigen::Index>(targets.size()));
  for (Eigen::Index i = 0; i < out.size(); ++i) {
    const RowTarget& t = targets[i];
    out(i) = Jdotv(t.row) + J.row(t.row).dot(a);
    if (alpha > 0.0) out(i) += 2.0 * alpha * J.row(t.row).dot(v);
    if (alpha > 0.0 && !t.free_position) out(i) += alpha * alpha * (phi(t.row) - t.value);
  }
}

/// ∂r/∂(q, v) (targets x 2n) of accelerationResidual at fixed a, from the
/// analytic blocks of `kd` (computed with rates, fast_jacobians.h):
///   ∂(J̇v + J a)/∂(q, v) + 2α [∂(J v)/∂q, J] + α² [J, 0]   (the last on fixed-target rows).
/// Written from the blocks rather than by AD of accelerationResidual for
/// speed (src/transcription/README.md, "One acceleration residual");
/// tests/transcription/test_fast_jacobians.cpp (AccelerationTermsMatchAutodiff)
/// ties the two, on free and fixed rows, plain and Baumgarte.
Eigen::MatrixXd accelerationResidualJacobian(const KnotDynamics& kd, const std::vector<RowTarget>& targets,
                                             double alpha);

/// φ_sel(q) − target = 0. Local variables: q (n), anchors (num_anchors).
class PositionConstraint : public nlp::AutoDiffTerm<PositionConstraint> {
 public:
  PositionConstraint(const multibody::Model& model, const multibody::ConstraintSet& set,
                     std::vector<RowTarget> targets, int num_anchors)
      : model_(model), set_(set), targets_(std::move(targets)), na_(num_anchors), ws_(model) {}
  std::string name() const override { return "manifold_position"; }
  int rows() const override { return static_cast<int>(targets_.size()); }
  int vars() const override { return model_.nq() + na_; }
  /// Value from eval<double>; Jacobian [J_sel  −E_anchor] with ∂φ/∂q = J.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    auto& data = ws_.get<S>();
    multibody::forwardKinematics(model_, data, z.head(model_.nq()));
    multibody::VecX<S> phi;
    multibody::constraintKinematics<S>(model_, data, set_, &phi, nullptr, nullptr);
    out.resize(rows());
    for (int i = 0; i < rows(); ++i) {
      const RowTarget& t = targets_[i];
      out(i) = phi(t.row) - (t.anchor >= 0 ? z(model_.nq() + t.anchor) : S(t.value));
    }
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  std::vector<RowTarget> targets_;
  int na_;
  Workspace ws_;
};

/// ψ_sel = (J v)_sel = 0 (eq. 4). Local variables: x = (q, v).
class VelocityConstraint : public nlp::AutoDiffTerm<VelocityConstraint> {
 public:
  /// With a shared `knot_cache`, the Jacobian [∂(Jv)/∂q  J] is taken from the
  /// knot's KnotDynamics when present; otherwise by AD.
  VelocityConstraint(const multibody::Model& model, const multibody::ConstraintSet& set, std::vector<int> rows,
                     std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr)
      : model_(model), set_(set), rows_(std::move(rows)), ws_(model), knots_(std::move(knot_cache)) {}
  std::string name() const override { return "manifold_velocity"; }
  int rows() const override { return static_cast<int>(rows_.size()); }
  int vars() const override { return 2 * model_.nq(); }
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq();
    auto& data = ws_.get<S>();
    multibody::forwardKinematics(model_, data, z.head(n));
    multibody::MatX<S> J;
    multibody::constraintKinematics<S>(model_, data, set_, nullptr, &J, nullptr);
    out.resize(rows());
    for (int i = 0; i < rows(); ++i) out(i) = J.row(rows_[i]).dot(z.tail(n));
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  std::vector<int> rows_;
  Workspace ws_;
  std::shared_ptr<KnotDynamicsCache> knots_;
};

/// α_sel = (J̇v + J f̄(q, v, u, λ))_sel = 0 (eq. 5), optionally Baumgarte
/// stabilised: α + 2a ψ + a² (φ − φ_target) = 0, the a² term only on rows
/// with a fixed target (not free_position).
/// Local variables: x (2n), u (m), λ (d).
class AccelerationConstraint : public nlp::AutoDiffTerm<AccelerationConstraint> {
 public:
  /// `knot_cache` may be shared by the terms of one mode (fast_jacobians.h).
  AccelerationConstraint(const multibody::Model& model, const multibody::ConstraintSet& set,
                         std::vector<RowTarget> targets, double baumgarte_rate = 0.0, std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr)
      : model_(model), set_(set), targets_(std::move(targets)), a_(baumgarte_rate), ws_(model),
        knots_(knot_cache ? std::move(knot_cache) : std::make_shared<KnotDynamicsCache>()),
        d_(multibody::constraintRows(model, set)) {}
  std::string name() const override { return a_ > 0 ? "baumgarte_acceleration" : "manifold_acceleration"; }
  int rows() const override { return static_cast<int>(targets_.size()); }
  int vars() const override { return 2 * model_.nq() + model_.nu() + d_; }
  /// Value from eval<double>; Jacobian by the chain rule (fast_jacobians.h),
  /// equal to evaluateAutodiff()'s to rounding.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq(), m = model_.nu();
    auto& data = ws_.get<S>();
    const auto q = z.head(n);
    const auto v = z.segment(n, n);
    const multibody::VecX<S> vdot =
        multibody::forwardDynamics(model_, data, set_, q, v, z.segment(2 * n, m), z.segment(2 * n + m, d_));
    accelerationResidual(model_, data, set_, targets_, a_, v, vdot, out);
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  std::vector<RowTarget> targets_;
  double a_;
  Workspace ws_;
  std::shared_ptr<KnotDynamicsCache> knots_;
  int d_;
};

/// Static equilibrium at a knot: v̇ = f̄(q, v, u, λ) = H⁻¹(B u + Jᵀλ − C) = 0
/// (eq. 2), n rows. Imposed with v = 0 (a knot at rest, ModeSpec::Rest), it
/// says that the inputs and the contact forces of the knot, within their
/// bounds and friction model, hold the robot still: it can stay there.
/// It implies α = J̇v + J f̄ = 0 (eq. 5), which is then not imposed.
/// Local variables: x (2n), u (m), λ (d). Jacobian exact, by AD.
class StaticEquilibrium : public nlp::AutoDiffTerm<StaticEquilibrium> {
 public:
  StaticEquilibrium(const multibody::Model& model, const multibody::ConstraintSet& set)
      : model_(model), set_(set), ws_(model), d_(multibody::constraintRows(model, set)) {}
  std::string name() const override { return "static_equilibrium"; }
  int rows() const override { return model_.nv(); }
  int vars() const override { return 2 * model_.nq() + model_.nu() + d_; }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq(), m = model_.nu();
    auto& data = ws_.get<S>();
    out = multibody::forwardDynamics(model_, data, set_, z.head(n), z.segment(n, n), z.segment(2 * n, m),
                                     z.segment(2 * n + m, d_));
  }

 private:
  const multibody::Model& model_;
  multibody::ConstraintSet set_;
  Workspace ws_;
  int d_;
};

}  // namespace dircon::transcription
