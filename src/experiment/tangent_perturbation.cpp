#include "experiment/tangent_perturbation.h"

#include <cmath>
#include <sstream>

#include <Eigen/QR>
#include <Eigen/SVD>

#include "common/error.h"
#include "common/random.h"
#include "multibody/constraints.h"
#include "multibody/kinematics.h"

namespace dircon::experiment {

namespace {

struct Rows {
  Eigen::VectorXd phi, Jdotv;
  Eigen::MatrixXd J;
};

Rows rowsAt(const multibody::Model& model, multibody::Data<double>& data, const multibody::ConstraintSet& set,
            const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  Rows r;
  multibody::forwardKinematics(model, data, q, v);
  multibody::constraintKinematics(model, data, set, &r.phi, &r.J, &r.Jdotv);
  return r;
}

/// An orthonormal basis (columns) of null(A).
Eigen::MatrixXd nullSpace(const Eigen::MatrixXd& A) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const double tol = 1e-10 * std::max(1.0, svd.singularValues().size() ? svd.singularValues()(0) : 0.0);
  int rank = 0;
  for (Eigen::Index i = 0; i < svd.singularValues().size(); ++i) rank += svd.singularValues()(i) > tol;
  return svd.matrixV().rightCols(A.cols() - rank);
}

}  // namespace

Eigen::VectorXd perturbOnManifold(const multibody::Model& model, const std::vector<std::string>& contacts,
                                  const Eigen::VectorXd& x0, double size, std::mt19937_64& rng) {
  const char* where = "perturbOnManifold";
  if (!(size > 0.0) || !std::isfinite(size)) {
    std::ostringstream os;
    os << where << ": argument 'size' = " << size << " must be positive and finite";
    throw ArgumentError(os.str());
  }
  const int n = model.nv();
  if (x0.size() != 2 * n || !x0.allFinite())
    throw ArgumentError(std::string(where) + ": argument 'x0' is not a finite state of " + std::to_string(2 * n) + " entries");
  const multibody::ConstraintSet set = multibody::makeConstraintSet(model, contacts);
  multibody::Data<double> data(model);
  const Rows r0 = rowsAt(model, data, set, x0.head(n), x0.tail(n));
  // F = [J 0; J̇ J], J̇ by the derivative of J v along v (central difference of J in q).
  Eigen::MatrixXd Jdot = Eigen::MatrixXd::Zero(r0.J.rows(), n);
  const double eps = 1e-6;
  const Rows rp = rowsAt(model, data, set, x0.head(n) + eps * x0.tail(n), x0.tail(n));
  const Rows rm = rowsAt(model, data, set, x0.head(n) - eps * x0.tail(n), x0.tail(n));
  Jdot = (rp.J - rm.J) / (2 * eps);
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(2 * r0.J.rows(), 2 * n);
  F.topLeftCorner(r0.J.rows(), n) = r0.J;
  F.bottomLeftCorner(r0.J.rows(), n) = Jdot;
  F.bottomRightCorner(r0.J.rows(), n) = r0.J;
  const Eigen::MatrixXd P = nullSpace(F);
  Eigen::VectorXd y(P.cols());
  for (Eigen::Index i = 0; i < y.size(); ++i) y(i) = standardNormal(rng);
  Eigen::VectorXd x = x0 + size * P * (y / y.norm());
  // Back onto the manifold: φ(q) = φ(q₀), then J(q) v = 0 (held contacts).
  Eigen::VectorXd q = x.head(n), v = x.tail(n);
  for (int it = 0;; ++it) {
    const Rows r = rowsAt(model, data, set, q, v);
    const Eigen::VectorXd e = r.phi - r0.phi;
    if (e.cwiseAbs().maxCoeff() <= 1e-12) break;
    if (it == 20) throw ArgumentError(std::string(where) + ": the perturbed state does not project onto the manifold");
    q -= r.J.completeOrthogonalDecomposition().solve(e);
  }
  const Rows r = rowsAt(model, data, set, q, v);
  const Eigen::MatrixXd N = nullSpace(r.J);
  v = N * (N.transpose() * v);
  x << q, v;
  return x;
}

}  // namespace dircon::experiment
