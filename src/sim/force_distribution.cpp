#include "sim/force_distribution.h"

#include <cmath>
#include <vector>

#include <Eigen/SVD>

#include "common/check.h"
#include "multibody/kkt.h"
#include "qp/solver.h"

namespace dircon::sim {

using multibody::Model;

namespace {

/// One contact of the set as seen in the held rows.
struct HeldContact {
  int normal = -1;                 ///< position of its normal row in held.rows
  std::vector<int> tangential;     ///< positions of its tangential rows (sticking only)
  std::vector<int> axes;           ///< world axis of each tangential row
  bool sliding = false;
};

std::vector<HeldContact> heldContacts(const Model& model, const integration::StepperMode& mode,
                                      const integration::HeldRows& held) {
  const int nrow = integration::normalAxisRow(model);
  std::vector<HeldContact> out(mode.set.contacts.size());
  for (const auto& s : mode.sliding) out[s.k].sliding = true;
  for (size_t k = 0; k < out.size(); ++k) {
    const int off = multibody::contactRowOffset(model, mode.set, static_cast<int>(k));
    for (size_t i = 0; i < held.rows.size(); ++i) {
      const int a = held.rows[i] - off;
      if (a < 0 || a >= model.pointDim()) continue;
      if (a == nrow) {
        out[k].normal = static_cast<int>(i);
      } else {
        out[k].tangential.push_back(static_cast<int>(i));
        out[k].axes.push_back(model.constraint_axes[a]);
      }
    }
  }
  return out;
}

/// Friction rows of a sticking contact as (coefficients on Λ) ≤ 0.
std::vector<Eigen::VectorXd> coneRows(const HeldContact& c, double mu, Eigen::Index k) {
  std::vector<Eigen::VectorXd> rows;
  if (c.sliding || c.tangential.empty()) return rows;
  if (c.tangential.size() == 1) {
    for (double s : {1.0, -1.0}) {
      Eigen::VectorXd r = Eigen::VectorXd::Zero(k);
      r(c.tangential[0]) = s;
      r(c.normal) = -mu;
      rows.push_back(r);
    }
    return rows;
  }
  const double inscribed = mu * std::cos(M_PI / kFrictionFacets);
  for (int f = 0; f < kFrictionFacets; ++f) {
    const double phi = 2.0 * M_PI * f / kFrictionFacets;
    Eigen::VectorXd r = Eigen::VectorXd::Zero(k);
    for (size_t t = 0; t < c.tangential.size(); ++t)
      r(c.tangential[t]) = c.axes[t] == 0 ? std::cos(phi) : std::sin(phi);
    r(c.normal) = -inscribed;
    rows.push_back(r);
  }
  return rows;
}

bool admissible(const std::vector<HeldContact>& contacts, const Eigen::VectorXd& L, double mu, double tol) {
  for (const HeldContact& c : contacts) {
    if (c.normal < 0) continue;
    const double n = L(c.normal);
    if (n < -tol) return false;
    if (c.sliding) continue;
    double t2 = 0.0;
    for (int t : c.tangential) t2 += L(t) * L(t);
    if (std::sqrt(t2) > mu * n + tol) return false;
  }
  return true;
}

}  // namespace

Eigen::VectorXd admissibleForces(const Model& model, multibody::Data<double>& data,
                                 const integration::StepperMode& mode, double mu, const Eigen::VectorXd& lambda,
                                 double tol) {
  if (mode.set.contacts.empty()) return lambda;
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model, data, mode.set, nullptr, &J, nullptr);
  checkSize("admissibleForces", "lambda", lambda.size(), J.rows());
  const integration::HeldRows held = integration::heldRows(model, mode, J);
  const Eigen::Index k = static_cast<Eigen::Index>(held.rows.size());
  Eigen::VectorXd L0(k);
  for (Eigen::Index i = 0; i < k; ++i) L0(i) = lambda(held.rows[i]);
  const std::vector<HeldContact> contacts = heldContacts(model, mode, held);
  if (admissible(contacts, L0, mu, tol)) return lambda;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(held.W, Eigen::ComputeFullU);
  svd.setThreshold(multibody::kRankTolerance);
  const Eigen::Index r = svd.rank();
  if (r >= k) return lambda;
  const Eigen::MatrixXd N = svd.matrixU().rightCols(k - r);  // orthonormal basis of null(Wᵀ)
  std::vector<Eigen::VectorXd> rows;
  for (const HeldContact& c : contacts) {
    if (c.normal < 0) continue;
    Eigen::VectorXd n = Eigen::VectorXd::Zero(k);
    n(c.normal) = -1.0;
    rows.push_back(n);
    for (auto& f : coneRows(c, mu, k)) rows.push_back(f);
  }
  qp::Problem p;
  p.H = Eigen::MatrixXd::Identity(k - r, k - r);
  p.g = Eigen::VectorXd::Zero(k - r);
  p.A_eq.resize(0, k - r);
  p.b_eq.resize(0);
  p.C.resize(static_cast<Eigen::Index>(rows.size()), k - r);
  p.c_lo = Eigen::VectorXd::Constant(p.C.rows(), -INFINITY);
  p.c_hi.resize(p.C.rows());
  for (size_t i = 0; i < rows.size(); ++i) {  // row·(Λ₀ + N z) ≤ 0
    p.C.row(static_cast<Eigen::Index>(i)) = rows[i].transpose() * N;
    p.c_hi(static_cast<Eigen::Index>(i)) = -rows[i].dot(L0);
  }
  const qp::Result res = qp::solve(p);
  if (res.status != qp::Status::kOptimal) return lambda;
  return integration::fullForces(model, mode, held, L0 + N * res.x);
}

}  // namespace dircon::sim
