#pragma once
// The linearisation of one mode of a plan as a function of time (paper
// §III-B): A(t), B(t) of the constrained dynamics, F(t) of eq. (23) on the
// mode's pinned independent rows, and Ḟ(t) for eq. (21), all along the
// plan's interpolated state x₀(t) (cubic Hermite) and input u₀(t)
// (first-order hold).
//
// Ḟ: F(t) = F(x₀(t)) is differentiated along the interpolated plan by the
// five-point central difference
//   Ḟ ≈ [8(F(t + δ) − F(t − δ)) − (F(t + 2δ) − F(t − 2δ))] / (12 δ),
// with x₀ evaluated on the polynomial piece of the spline interval that
// contains t (continued past its ends), so the stencil never straddles a
// breakpoint where ẍ₀ jumps. Error O(δ⁴ F⁽⁵⁾) + O(ε |F| / δ); δ = 2e-4 s
// gives ~1e-11 on the test systems (tests/lqr: against a plain difference
// quotient in time and the exact d/dt J along the plan).
//
// A ModeLinearization owns its workspace (Model/Data style): one per thread.
#include <string>

#include "multibody/linearization.h"
#include "trajectory/trajectory.h"

namespace dircon::lqr {

struct PlanPoint {
  Eigen::VectorXd x, u;    ///< x₀(t) (2n), u₀(t) (m)
  Eigen::MatrixXd A, B;    ///< 2n x 2n, 2n x m
  Eigen::MatrixXd F, Fdot; ///< 2r x 2n
};

class ModeLinearization {
 public:
  /// Mode `mode` of `plan`. The independent rows are pinned at q_nominal
  /// (default, empty: the mode's first state). Throws ArgumentError if the
  /// plan is not one of `model` (Trajectory::checkModel) or the mode index
  /// is invalid. The Model and the plan must outlive this object.
  ModeLinearization(const multibody::Model& model, const trajectory::Trajectory& plan, int mode,
                    const Eigen::VectorXd& q_nominal = {}, double fdot_step = 2e-4);

  /// A, B, F, Ḟ at t ∈ [t_start, t_end] of the mode. Throws ArgumentError
  /// outside it, and (linearizeConstrainedDynamics) if the rank changed.
  /// `piece` (default −1: state.intervalAt(t)) is the spline interval whose
  /// cubic gives x₀: at a breakpoint, the earlier interval's gives the
  /// one-sided values from the left (ẍ₀, so Ḟ and Ṗ, jump there).
  void evaluate(double t, PlanPoint& out, Eigen::Index piece = -1);
  /// F(x₀(t)) and, if Fdot is non-null, Ḟ(t) (the stencil above); `piece` as in evaluate().
  void manifold(double t, Eigen::MatrixXd& F, Eigen::MatrixXd* Fdot = nullptr, Eigen::Index piece = -1);
  /// B(t) along x₀ on spline interval `piece` (valid until the next call).
  const Eigen::MatrixXd& inputMatrix(double t, Eigen::Index piece) { return inputMatrixOnPiece(piece, t); }
  /// Ḃ(t) along x₀ on spline interval `piece`, by the stencil above (u₀ at
  /// the stencil's times clamped to the mode; B does not depend on u).
  void inputMatrixRate(double t, Eigen::Index piece, Eigen::MatrixXd& Bdot);

  const trajectory::Mode& mode() const { return mode_; }
  const multibody::ConstraintSet& set() const { return set_; }
  const multibody::PinnedRows& pinned() const { return pinned_; }
  int nx() const { return model_.nx(); }
  int nu() const { return model_.nu(); }
  /// Dimension 2n − 2r of the null space of F (the locally minimal coordinates).
  int reducedDim() const { return model_.nx() - 2 * pinned_.rank(); }

 private:
  void manifoldOnPiece(Eigen::Index piece, double t, Eigen::MatrixXd& F);
  const Eigen::MatrixXd& inputMatrixOnPiece(Eigen::Index piece, double t);
  /// The five-point stencil of the file comment applied to f(t ± δ), f(t ± 2δ).
  template <class F>
  Eigen::MatrixXd stencil(double t, F&& f) const;

  const multibody::Model& model_;
  const trajectory::Mode& mode_;
  multibody::ConstraintSet set_;
  multibody::PinnedRows pinned_;
  double delta_;
  multibody::DerivativeWorkspace ws_;
  multibody::ConstrainedLinearization lin_;
};

}  // namespace dircon::lqr
