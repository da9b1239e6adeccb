#pragma once
// Guards at the collocation points (issue 18, "between-knot guards"): the
// plan's state spline is the Hermite cubic of eq. (8), which the knot
// constraints do not hold between the knots. At t_c = t_k + h/2 its state is
//   q_c = ½(q_k + q_{k+1}) + h/8 (v_k − v_{k+1})          (q̇ = v at the knots)
//   v_c = ½(v_k + v_{k+1}) + h/8 (f̄_k − f̄_{k+1})          (v̇ = f̄ at the knots)
// (collocation_defect.h, hermiteMidpoint). Three terms bound it:
//   MidpointCoordinates   q_c,i of listed coordinates (joint position limits)
//   MidpointTerrainGap    terrain gap of listed contacts at q_c (the contacts
//                         inactive in the mode may not enter the terrain)
//   MidpointVelocity      v_c,i of listed coordinates (joint speed limits)
// The first two need only the knot states: local variables x_k (2n), x_{k+1}
// (2n), h (1, if free). MidpointVelocity needs f̄ at both knots: local
// variables x_k, u_k, λ_k, x_{k+1}, u_{k+1}, λ_{k+1}, h (as the acceleration
// cost), its Jacobian by the chain rule from the mode's knot cache.
// All exact (AD of eval<S>, or the chain rule checked against it).
#include <memory>
#include <vector>

#include "transcription/fast_jacobians.h"
#include "transcription/knot_accelerations.h"
#include "nlp/term.h"
#include "transcription/workspace.h"
#include "multibody/dynamics.h"
#include "multibody/terrain.h"

namespace dircon::transcription {

/// q_c from z = (q_k, v_k, q_{k+1}, v_{k+1} [, h]) (n coordinates).
template <class S>
multibody::VecX<S> midpointConfiguration(const multibody::VecX<S>& z, int n, const S& h) {
  return 0.5 * (z.segment(0, n) + z.segment(2 * n, n)) + (h / 8.0) * (z.segment(n, n) - z.segment(3 * n, n));
}

/// Rows Derived::rowsAt<S>(q_c, out) of the collocation configuration.
template <class Derived>
class MidpointConfigurationRows : public nlp::AutoDiffTerm<Derived> {
 public:
  MidpointConfigurationRows(const multibody::Model& model, bool free_h, double h)
      : model_(model), free_h_(free_h), h_(h), ws_(model) {}
  int vars() const override { return 4 * model_.nq() + (free_h_ ? 1 : 0); }
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const S h = free_h_ ? z(z.size() - 1) : S(h_);
    static_cast<const Derived&>(*this).template rowsAt<S>(midpointConfiguration<S>(z, model_.nq(), h), out);
  }

 protected:
  const multibody::Model& model_;
  bool free_h_;
  double h_;
  Workspace ws_;
};

/// q_c,i of the listed coordinates (one row each) [m|rad].
class MidpointCoordinates : public MidpointConfigurationRows<MidpointCoordinates> {
 public:
  MidpointCoordinates(const multibody::Model& model, std::vector<int> coordinates, bool free_h, double h)
      : MidpointConfigurationRows(model, free_h, h), coordinates_(std::move(coordinates)) {}
  std::string name() const override { return "midpoint_coordinates"; }
  int rows() const override { return static_cast<int>(coordinates_.size()); }
  /// Affine in z with a fixed h.
  bool hessianIsZero() const override { return !free_h_; }
  template <class S>
  void rowsAt(const multibody::VecX<S>& q_c, multibody::VecX<S>& out) const {
    out.resize(rows());
    for (int i = 0; i < rows(); ++i) out(i) = q_c(coordinates_[i]);
  }

 private:
  std::vector<int> coordinates_;
};

/// Terrain gap g = p_z − h(p_x, p_y) of each listed contact at q_c [m].
class MidpointTerrainGap : public MidpointConfigurationRows<MidpointTerrainGap> {
 public:
  MidpointTerrainGap(const multibody::Model& model, std::vector<int> contacts, const multibody::Terrain& terrain,
                     bool free_h, double h)
      : MidpointConfigurationRows(model, free_h, h), contacts_(std::move(contacts)), terrain_(terrain) {}
  std::string name() const override { return "midpoint_terrain_gap"; }
  int rows() const override { return static_cast<int>(contacts_.size()); }
  template <class S>
  void rowsAt(const multibody::VecX<S>& q_c, multibody::VecX<S>& out) const {
    auto& data = ws_.template get<S>();
    multibody::forwardKinematics(model_, data, q_c);
    out.resize(rows());
    for (int i = 0; i < rows(); ++i)
      out(i) = terrain_.gap<S>(multibody::pointPosition(data, model_.contacts[contacts_[i]]));
  }

 private:
  std::vector<int> contacts_;
  multibody::Terrain terrain_;
};

/// v_c,i of the listed coordinates (one row each) [m/s|rad/s].
class MidpointVelocity : public SegmentKnotTerm<MidpointVelocity> {
 public:
  MidpointVelocity(const multibody::Model& model, const multibody::ConstraintSet& set, std::vector<int> coordinates,
                   bool free_h, double h, std::shared_ptr<KnotDynamicsCache> knot_cache = nullptr)
      : SegmentKnotTerm(model, set, free_h, h, std::move(knot_cache)), coordinates_(std::move(coordinates)) {}
  std::string name() const override { return "midpoint_velocity"; }
  int rows() const override { return static_cast<int>(coordinates_.size()); }
  /// Value and Jacobian from the cached f̄ and ∂f̄ of the two knots;
  /// equal to evaluateAutodiff()'s to rounding.
  void evaluate(const Eigen::VectorXd& z_local, Eigen::VectorXd& value, Eigen::MatrixXd* jac) const override;
  /// Per-point second derivatives of f̄ at the two knots (segment_hessians.h);
  /// AutoDiffTerm::hessian stays the nested-AD reference.
  void hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const override;
  template <class S>
  void eval(const multibody::VecX<S>& z, multibody::VecX<S>& out) const {
    const int n = model_.nq(), K = knotVars();
    const auto [a0, a1] = knotAccelerations(z);
    const S h = step(z);
    const multibody::VecX<S> v_c = 0.5 * (z.segment(n, n) + z.segment(K + n, n)) + (h / 8.0) * (a0 - a1);
    out.resize(rows());
    for (int i = 0; i < rows(); ++i) out(i) = v_c(coordinates_[i]);
  }

 private:
  std::vector<int> coordinates_;
};

}  // namespace dircon::transcription
