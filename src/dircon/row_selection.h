#pragma once
// Choosing which equality rows to impose so that Ipopt sees linearly
// independent equalities (a rank-deficient constraint Jacobian makes its KKT
// matrix singular: it then regularises every iteration and its multipliers
// are not unique).
#include <vector>

#include <Eigen/Core>
#include <Eigen/QR>

#include "multibody/dynamics.h"

namespace dircon::transcription {

/// Indices (into `candidates`) of the rows of J that stay linearly
/// independent once the rows `base` are held: the candidates' residuals
/// after projecting out span(J[base]), ranked by multibody::independentRows
/// (relative tolerance multibody::kRankTolerance). Empty if every candidate
/// lies in span(J[base]) to 1e-8 of J's largest row norm.
inline std::vector<int> independentOf(const Eigen::MatrixXd& J, const std::vector<int>& base,
                                      const std::vector<int>& candidates) {
  if (candidates.empty()) return {};
  Eigen::MatrixXd W(candidates.size(), J.cols());
  for (size_t i = 0; i < candidates.size(); ++i) W.row(i) = J.row(candidates[i]);
  if (!base.empty()) {
    Eigen::MatrixXd B(J.cols(), base.size());
    for (size_t i = 0; i < base.size(); ++i) B.col(i) = J.row(base[i]).transpose();
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(B);
    qr.setThreshold(multibody::kRankTolerance);
    const Eigen::MatrixXd Q = qr.householderQ() * Eigen::MatrixXd::Identity(J.cols(), qr.rank());
    W -= (W * Q) * Q.transpose();
  }
  const double scale = J.rowwise().norm().maxCoeff();
  if (!(W.rowwise().norm().maxCoeff() > 1e-8 * scale)) return {};
  std::vector<int> keep;
  multibody::independentRows(W, keep);
  return keep;
}

}  // namespace dircon::transcription
