// Hessian blocks Σ_r w_r ∇²value_r of the terms, for the exact Hessian of the
// Lagrangian (hessian.h). The dynamics terms are differentiated twice by
// forward-over-forward AD of their templated eval<S>() (S = AD2): the
// collocation defects (eqs. 6, 8 and backward Euler) with f̄ at the knots and
// the collocation point, the midpoint and knot acceleration constraints
// (eq. 5), ψ = J v (eq. 4), φ (eq. 3), the friction cones and the acceleration
// cost. This file is the only one that instantiates eval<AD2>, which keeps
// the second-order code out of the other translation units.
#include <vector>

#include "nlp/hessian.h"
#include "transcription/collocation_defect.h"
#include "transcription/collocation_guards.h"
#include "transcription/costs.h"
#include "transcription/friction.h"
#include "transcription/gait_bounds.h"
#include "transcription/hybrid_constraints.h"
#include "transcription/manifold_constraints.h"
#include "transcription/segment_hessians.h"

// The nested-AD Hessian of nlp::AutoDiffTerm (term.h), instantiated here for
// the transcription's terms only (explicit instantiations live in the
// template's namespace).
namespace dircon::nlp {

template <class Derived>
void AutoDiffTerm<Derived>::hessian(const Eigen::VectorXd& z_local, const Eigen::VectorXd& w, Eigen::MatrixXd& H) const {
  autodiffWeightedHessian(EvalFn{static_cast<const Derived&>(*this)}, z_local, w, H);
}

template class AutoDiffTerm<transcription::CollocationDefect>;
template class AutoDiffTerm<transcription::MidpointAcceleration>;
template class AutoDiffTerm<transcription::AccelerationConstraint>;
template class AutoDiffTerm<transcription::VelocityConstraint>;
template class AutoDiffTerm<transcription::PositionConstraint>;
template class AutoDiffTerm<transcription::StaticEquilibrium>;
template class AutoDiffTerm<transcription::AccelerationCost>;
template class AutoDiffTerm<transcription::FrictionCone>;
template class AutoDiffTerm<transcription::ImpactMap>;
template class AutoDiffTerm<transcription::TerrainGap>;
template class AutoDiffTerm<transcription::RiserSide>;
template class AutoDiffTerm<transcription::MidpointCoordinates>;
template class AutoDiffTerm<transcription::MidpointTerrainGap>;
template class AutoDiffTerm<transcription::MidpointVelocity>;
template class AutoDiffTerm<transcription::TouchdownVelocity>;
template class AutoDiffTerm<transcription::StepLength>;

}  // namespace dircon::nlp

namespace dircon::transcription {
using Eigen::MatrixXd;
using Eigen::VectorXd;

void CollocationDefect::hessian(const VectorXd& z, const VectorXd& w, MatrixXd& H) const {
  const int h_col = free_h_ ? static_cast<int>(z.size()) - 1 : -1;
  if (!reduced()) return collocationDefectHessian(model_, set_, ws_, kind_, z, h_, h_col, w, H);
  // Through the scatter λ̄ = E_S λ̄_S, γ̄ = E_S γ̄_S: the selected rows and columns.
  const VectorXd full = expandSlack<double>(z);
  MatrixXd H_full;
  collocationDefectHessian(model_, set_, ws_, kind_, full, h_, free_h_ ? static_cast<int>(full.size()) - 1 : -1, w,
                           H_full);
  const int K = knotVars();
  std::vector<int> keep(2 * K);
  for (int i = 0; i < 2 * K; ++i) keep[i] = i;
  for (int i = 0; i < ds_; ++i) keep.push_back(2 * K + slack_[i]);
  for (int i = 0; i < ds_; ++i) keep.push_back(2 * K + d_ + slack_[i]);
  if (free_h_) keep.push_back(static_cast<int>(full.size()) - 1);
  H = H_full(keep, keep);
}

void AccelerationCost::hessian(const VectorXd& z, const VectorXd& w, MatrixXd& H) const {
  accelerationCostHessian(model_, set_, ws_, w(0) * w_, rule_, z, h_, free_h_ ? 2 * knotVars() : -1, H);
}

void MidpointVelocity::hessian(const VectorXd& z, const VectorXd& w, MatrixXd& H) const {
  VectorXd omega = VectorXd::Zero(model_.nv());
  for (int i = 0; i < rows(); ++i) omega(coordinates_[i]) += w(i);
  midpointVelocityHessian(model_, set_, ws_, omega, z, h_, free_h_ ? 2 * knotVars() : -1, H);
}

void SquaredNormCost::hessian(const VectorXd& z, const VectorXd& w, MatrixXd& H) const {
  // c = w_ Σ z_i²: ∇²c = 2 w_ I.
  H = MatrixXd::Identity(z.size(), z.size()) * (2.0 * w(0) * w_);
}

void QuadraticSegmentCost::hessian(const VectorXd& z, const VectorXd& w, MatrixXd& H) const {
  // c = w_ h (w0 y0ᵀRy0 + wc ycᵀRyc + w1 y1ᵀRy1), y_c explicit or ½(y0 + y1).
  const int p = static_cast<int>(R_.size());
  const int nz = vars();
  const double h = free_h_ ? z(nz - 1) : h_;
  const double s = 2.0 * w(0) * w_ * h;
  H.setZero(nz, nz);
  H.block(0, 0, p, p).diagonal() = s * rule_.w0 * R_;
  H.block(p, p, p, p).diagonal() = s * rule_.w1 * R_;
  if (explicit_mid_) {
    const int pc = static_cast<int>(R_mid_.size());
    H.block(2 * p, 2 * p, pc, pc).diagonal() = s * rule_.wc * R_mid_;
  } else {  // y_c = ½(y0 + y1): ¼ s wc R in each of the four blocks
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < 2; ++b) H.block(a * p, b * p, p, p).diagonal() += 0.25 * s * rule_.wc * R_;
  }
  if (free_h_) {
    VectorXd value;
    MatrixXd jac;
    evaluate(z, value, &jac);
    const Eigen::RowVectorXd dc_dy = w(0) * jac.leftCols(nz - 1) / h;
    H.row(nz - 1).head(nz - 1) = dc_dy;
    H.col(nz - 1).head(nz - 1) = dc_dy.transpose();
  }
}

}  // namespace dircon::transcription
