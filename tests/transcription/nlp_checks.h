#pragma once
// Derivative checks of an assembled NLP, shared by the DIRCON tests: the
// sparse Jacobian against central differences, and Ipopt's own checker.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "nlp/ipopt_solver.h"
#include "nlp/problem.h"

namespace dircon::testing {

struct Mismatch {
  double worst = 0.0;  ///< max |analytic − FD| / (1 + max |FD row|)
  std::string where;
};

inline Eigen::MatrixXd denseJacobian(const nlp::Problem& p, const Eigen::VectorXd& z) {
  std::vector<int> r, c;
  p.jacobianStructure(r, c);
  Eigen::VectorXd vals;
  p.jacobianValues(z, vals);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(p.numConstraints(), p.numVariables());
  for (size_t k = 0; k < r.size(); ++k) J(r[k], c[k]) += vals(k);
  return J;
}

/// Compares J with central differences (step 1e-6) of the constraint values.
inline Mismatch compareWithCentralDifferences(const nlp::Problem& p, const Eigen::VectorXd& z,
                                              const Eigen::MatrixXd& J) {
  Mismatch m;
  const double step = 1e-6;
  Eigen::MatrixXd Jfd(J.rows(), J.cols());
  for (int j = 0; j < z.size(); ++j) {
    Eigen::VectorXd zp = z, zm = z, gp, gm;
    zp(j) += step;
    zm(j) -= step;
    p.constraints(zp, gp);
    p.constraints(zm, gm);
    Jfd.col(j) = (gp - gm) / (2 * step);
  }
  for (int i = 0; i < J.rows(); ++i) {
    const double scale = 1.0 + Jfd.row(i).cwiseAbs().maxCoeff();
    for (int j = 0; j < J.cols(); ++j) {
      const double e = std::abs(J(i, j) - Jfd(i, j)) / scale;
      if (e > m.worst) {
        m.worst = e;
        m.where = "row " + std::to_string(i) + ", " + p.variableName(j);
      }
    }
  }
  return m;
}

/// One term's Jacobian at z_local against central differences (step 1e-6) of
/// its values: max over entries of |J − J_fd| / (1 + max |J|).
inline double termJacobianMismatch(const nlp::Term& term, const Eigen::VectorXd& z) {
  Eigen::VectorXd value;
  Eigen::MatrixXd J;
  term.evaluate(z, value, &J);
  double worst = 0.0;
  for (int j = 0; j < z.size(); ++j) {
    Eigen::VectorXd zp = z, zm = z, fp, fm;
    zp(j) += 1e-6;
    zm(j) -= 1e-6;
    term.evaluate(zp, fp, nullptr);
    term.evaluate(zm, fm, nullptr);
    worst = std::max(worst, ((fp - fm) / 2e-6 - J.col(j)).cwiseAbs().maxCoeff() / (1.0 + J.cwiseAbs().maxCoeff()));
  }
  return worst;
}

/// The initial guess plus seeded N(0, sigma²) noise.
inline Eigen::VectorXd randomPoint(const nlp::Problem& p, unsigned seed, double sigma = 0.05) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  Eigen::VectorXd z = p.initialGuess();
  for (int i = 0; i < z.size(); ++i) z(i) += noise(rng);
  return z;
}

/// Randomises the initial guess around the nominal one (seeded), inside the bounds.
inline void randomiseGuess(nlp::Problem& p, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.1);
  for (int i = 0; i < p.numVariables(); ++i) {
    double z = p.initialGuess()(i) + noise(rng);
    z = std::max(z, p.variableLower()(i) + 1e-3);
    z = std::min(z, p.variableUpper()(i) - 1e-3);
    if (p.variableLower()(i) == p.variableUpper()(i)) z = p.variableLower()(i);
    p.setInitialGuess(i, z);
  }
}

/// Ipopt's first-order derivative checker at the initial guess (no iteration).
/// Ipopt's derivative checker at the starting point; with `second_order` it
/// also checks the exact Hessian of the Lagrangian (hessian.h).
inline nlp::SolveResult checkDerivatives(const nlp::Problem& p, double perturbation = 1e-7,
                                         bool second_order = false) {
  nlp::IpoptOptions o;
  o.derivative_test_perturbation = perturbation;
  o.derivative_test = true;
  if (second_order) {
    o.derivative_test_second_order = true;
    o.hessian_approximation = "exact";
  }
  o.max_iter = 0;  // the checker runs at the starting point, before any iteration
  o.derivative_test_tol = 1e-4;
  return nlp::solveWithIpopt(p, o);
}

}  // namespace dircon::testing
