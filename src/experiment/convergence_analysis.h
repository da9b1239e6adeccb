#pragma once
// Small numerical helpers of the convergence-order experiment.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "common/random.h"
#include "multibody/kkt.h"

namespace dircon::experiment {

/// Least-squares fit log e = p log h + log K over the points with e > floor.
/// stderr_p is the standard error of the slope (NaN with fewer than 3 points).
struct PowerFit {
  double order = std::nan("");
  double stderr_order = std::nan("");
  double coefficient = std::nan("");  ///< K
  int points = 0;
};

inline PowerFit fitPowerLaw(const std::vector<double>& h, const std::vector<double>& e, double floor) {
  std::vector<double> X, Y;
  for (size_t i = 0; i < h.size(); ++i)
    if (std::isfinite(e[i]) && e[i] > floor && h[i] > 0) {
      X.push_back(std::log(h[i]));
      Y.push_back(std::log(e[i]));
    }
  PowerFit f;
  f.points = static_cast<int>(X.size());
  if (f.points < 2) return f;
  const int n = f.points;
  double mx = 0, my = 0;
  for (int i = 0; i < n; ++i) {
    mx += X[i] / n;
    my += Y[i] / n;
  }
  double sxx = 0, sxy = 0;
  for (int i = 0; i < n; ++i) {
    sxx += (X[i] - mx) * (X[i] - mx);
    sxy += (X[i] - mx) * (Y[i] - my);
  }
  f.order = sxy / sxx;
  f.coefficient = std::exp(my - f.order * mx);
  if (n >= 3) {
    double rss = 0;
    for (int i = 0; i < n; ++i) {
      const double r = Y[i] - (my + f.order * (X[i] - mx));
      rss += r * r;
    }
    f.stderr_order = std::sqrt(rss / (n - 2) / sxx);
  }
  return f;
}

/// The seed of one system's random stream, from the run's seed and the
/// system's label (a fixed hash, so it replays everywhere): adding or editing
/// one system does not change the others.
inline std::uint64_t systemSeed(std::uint64_t run_seed, const std::string& label) {
  return run_seed * 1000003ULL + fnv1a64(label) % 1000003ULL;
}

/// The least-norm force with the same generalized force Jᵀλ (λ is not unique
/// when J is rank-deficient): λ_ln = (Jᵀ)⁺ Jᵀ λ.
inline Eigen::VectorXd leastNormForce(const Eigen::MatrixXd& J, const Eigen::VectorXd& lambda) {
  if (J.rows() == 0) return lambda;
  return multibody::leastNormSolution(J.transpose(), J.transpose() * lambda);
}

}  // namespace dircon::experiment
