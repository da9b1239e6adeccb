#pragma once
// Central finite differences and a tolerance-stated matrix comparison for
// checking exact (autodiff / implicit) derivatives.
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "multibody/scalar.h"

namespace dircon::multibody::testing {

/// Default relative step: h_j = kFdStep · max(1, |z_j|). The central
/// difference has truncation error O(h²) and round-off O(ε|g|/h) ≈ 1e-10|g|.
constexpr double kFdStep = 1e-6;
/// Default tolerance: |A_ij − F_ij| ≤ kFdTolerance · max(1, max|F|).
constexpr double kFdTolerance = 1e-6;

/// ∂g/∂z by central differences, column j = (g(z + h_j e_j) − g(z − h_j e_j)) / 2h_j.
/// g: Eigen::VectorXd -> Eigen::VectorXd.
template <class G>
Eigen::MatrixXd centralDifference(const G& g, const Eigen::VectorXd& z, double rel_step = kFdStep) {
  const Eigen::VectorXd g0 = g(z);
  Eigen::MatrixXd D(g0.size(), z.size());
  for (Eigen::Index j = 0; j < z.size(); ++j) {
    const double h = rel_step * std::max(1.0, std::abs(z(j)));
    Eigen::VectorXd zp = z, zm = z;
    zp(j) += h;
    zm(j) -= h;
    D.col(j) = (g(zp) - g(zm)) / (2.0 * h);
  }
  return D;
}

/// ∂g/∂z by forward-mode autodiff (multibody::AD), kMaxDirections columns
/// per pass. g: a generic callable taking and returning an Eigen vector of
/// the scalar it is called with.
template <class G>
Eigen::MatrixXd autodiffJacobian(const G& g, const Eigen::VectorXd& z) {
  using AD = dircon::multibody::AD;
  constexpr int w = dircon::multibody::kMaxDirections;
  Eigen::MatrixXd D;
  for (Eigen::Index j0 = 0; j0 < z.size(); j0 += w) {
    Eigen::Matrix<AD, Eigen::Dynamic, 1> za(z.size());
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      za(i) = AD(z(i), dircon::multibody::ADDerivatives::Zero());
      if (i >= j0 && i < j0 + w) za(i).derivatives()(i - j0) = 1.0;
    }
    const Eigen::Matrix<AD, Eigen::Dynamic, 1> ga = g(za);
    if (j0 == 0) D.resize(ga.size(), z.size());
    for (Eigen::Index i = 0; i < ga.size(); ++i)
      for (Eigen::Index j = j0; j < std::min<Eigen::Index>(z.size(), j0 + w); ++j) D(i, j) = ga(i).derivatives()(j - j0);
  }
  return D;
}

/// Success iff `A` and `R` have the same shape and max_ij |A_ij − R_ij| ≤ tol · scale.
/// On failure the message names `what`, the worst entry and both values.
inline ::testing::AssertionResult matricesAgreeScaled(const std::string& what, const Eigen::MatrixXd& A,
                                                      const Eigen::MatrixXd& R, double tol, double scale,
                                                      const char* reference = "finite difference") {
  if (A.rows() != R.rows() || A.cols() != R.cols())
    return ::testing::AssertionFailure() << what << ": shape " << A.rows() << "x" << A.cols() << " vs "
                                         << reference << " " << R.rows() << "x" << R.cols();
  if (R.size() == 0) return ::testing::AssertionSuccess();
  if (!A.allFinite()) return ::testing::AssertionFailure() << what << ": non-finite entry";
  Eigen::Index i, j;
  const double err = (A - R).cwiseAbs().maxCoeff(&i, &j);
  if (err <= tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": entry (" << i << ", " << j << ") " << A(i, j) << " vs "
                                       << reference << " " << R(i, j) << ", |error| " << err << " > tol " << tol
                                       << " * scale " << scale;
}

/// Success iff `analytic` and `fd` have the same shape and
/// max_ij |A_ij − F_ij| ≤ tol · max(1, max_ij |F_ij|). On failure the message
/// names `what`, the worst entry and both values.
inline ::testing::AssertionResult matricesAgree(const std::string& what, const Eigen::MatrixXd& analytic,
                                                const Eigen::MatrixXd& fd, double tol = kFdTolerance) {
  const double scale = fd.size() ? std::max(1.0, fd.cwiseAbs().maxCoeff()) : 1.0;
  return matricesAgreeScaled(what, analytic, fd, tol, scale);
}

/// Relative agreement with a reference (e.g. autodiff):
/// max_ij |A_ij − R_ij| ≤ tol · max(max_ij |R_ij|, floor). The floor keeps a
/// block that is structurally zero (its entries pure round-off, e.g. v̇ of a
/// pendulum whose bob is held) from demanding agreement of round-off.
inline ::testing::AssertionResult matricesAgreeRelative(const std::string& what, const Eigen::MatrixXd& A,
                                                        const Eigen::MatrixXd& R, double tol,
                                                        const char* reference = "autodiff", double floor = 1e-3) {
  const double scale = R.size() ? std::max(R.cwiseAbs().maxCoeff(), floor) : 1.0;
  return matricesAgreeScaled(what, A, R, tol, scale, reference);
}

}  // namespace dircon::multibody::testing
