#include "sim/standing_pd.h"

#include <cmath>

#include <Eigen/SVD>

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
  Eigen::MatrixXd A(model.nv(), model.nu() + J.rows());
  A << model.B, J.transpose();
  u_hold_ = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(C).head(model.nu());
  multibody::massMatrix(model, data);
  kp_.resize(model.nu());
  kd_.resize(model.nu());
  for (int i = 0; i < model.nu(); ++i) {
    const int j = model.jointIndex(model.actuated[i]);
    joints_.push_back(j);
    kp_(i) = data.H(j, j) * gains.omega * gains.omega;
    kd_(i) = 2.0 * gains.zeta * gains.omega * data.H(j, j);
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
