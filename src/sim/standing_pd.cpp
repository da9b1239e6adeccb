#include "sim/standing_pd.h"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "common/check.h"
#include "common/error.h"
#include "multibody/constraints.h"
#include "multibody/dynamics.h"

namespace dircon::sim {

StandingPd::StandingPd(const multibody::Model& model, const Eigen::VectorXd& q_star,
                       const std::vector<std::string>& standing_contacts, const StandingPdGains& gains)
    : q_star_(q_star), nq_(model.nq()) {
  const char* where = "StandingPd";
  checkSize(where, "q_star", q_star.size(), model.nq());
  checkFinite(where, "q_star", q_star);
  if (!(gains.omega > 0.0) || !(gains.zeta > 0.0) || !std::isfinite(gains.omega) || !std::isfinite(gains.zeta))
    throw ArgumentError(std::string(where) + ": argument 'gains': omega and zeta must be positive and finite");
  const multibody::ConstraintSet set = multibody::makeConstraintSet(model, standing_contacts);
  multibody::Data<double> data(model);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nv());
  multibody::forwardKinematics(model, data, q_star, zero);
  const Eigen::VectorXd C = multibody::biasForces(model, data, q_star, zero);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
  // λ from the unactuated (floating-base) rows alone, least-norm, then u
  // from the rest: B u = C - Jᵀ λ.
  std::vector<int> free_rows;
  for (int i = 0; i < model.nv(); ++i)
    if (model.B.row(i).lpNorm<Eigen::Infinity>() == 0.0) free_rows.push_back(i);
  Eigen::MatrixXd Jt_free(free_rows.size(), J.rows());
  Eigen::VectorXd C_free(free_rows.size());
  for (size_t r = 0; r < free_rows.size(); ++r) {
    Jt_free.row(r) = J.col(free_rows[r]).transpose();
    C_free(r) = C(free_rows[r]);
  }
  const Eigen::VectorXd lambda = Jt_free.completeOrthogonalDecomposition().solve(C_free);
  u_hold_ = model.B.completeOrthogonalDecomposition().solve(C - J.transpose() * lambda);
  multibody::massMatrix(model, data);
  const Eigen::MatrixXd H_inv = data.H.llt().solve(Eigen::MatrixXd::Identity(model.nv(), model.nv()));
  kp_.resize(model.nu());
  kd_.resize(model.nu());
  for (int i = 0; i < model.nu(); ++i) {
    const int j = model.jointIndex(model.actuated[i]);
    joints_.push_back(j);
    const double inertia = 1.0 / H_inv(j, j);  // the joint's inertia with every other coordinate free
    kp_(i) = inertia * gains.omega * gains.omega;
    kd_(i) = 2.0 * gains.zeta * gains.omega * inertia;
  }
}

Eigen::VectorXd StandingPd::operator()(double, const Eigen::VectorXd& x) const {
  Eigen::VectorXd u = u_hold_;
  for (size_t i = 0; i < joints_.size(); ++i) {
    const int j = joints_[i];
    const auto k = static_cast<Eigen::Index>(i);
    u(k) += -kp_(k) * (x(j) - q_star_(j)) - kd_(k) * x(nq_ + j);
  }
  return u;
}

}  // namespace dircon::sim
