#pragma once
// A static plan for the QP controller's tests and benchmark: a robot
// standing in its home pose on the listed contacts, x₀ = (q_home, 0), with
// the least-norm equilibrium u₀, λ₀ of C(q, 0) = B u + Jᵀλ, held for
// `duration` seconds (N = 10 spline intervals).
#include <string>
#include <vector>

#include <Eigen/QR>

#include "multibody/dynamics.h"
#include "trajectory/trajectory.h"

namespace dircon::control_testing {

/// The mode `name` of such a plan over [t0, t1].
inline trajectory::Mode standingMode(const multibody::Model& m, const std::vector<std::string>& contacts, double t0,
                                     double t1, const std::string& name, Eigen::VectorXd* u0_out = nullptr) {
  const int n = m.nq();
  const multibody::ConstraintSet set = multibody::makeConstraintSet(m, contacts);
  multibody::Data<double> data(m);
  const Eigen::VectorXd q = m.q_home, v = Eigen::VectorXd::Zero(n);
  multibody::forwardKinematics(m, data, q, v);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(m, data, set, nullptr, &J, nullptr);
  const Eigen::VectorXd C = multibody::biasForces(m, data, q, v);
  Eigen::MatrixXd BJ(n, m.nu() + J.rows());
  BJ << m.B, J.transpose();
  const Eigen::VectorXd ul = BJ.completeOrthogonalDecomposition().solve(C);
  const Eigen::VectorXd u0 = ul.head(m.nu()), lambda0 = ul.tail(J.rows());
  if (u0_out) *u0_out = u0;
  const int N = 10;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(N + 1, t0, t1);
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(2 * n, N + 1);
  X.topRows(n).colwise() = q;
  return trajectory::Mode{name, contacts, trajectory::CubicHermiteSpline(t, X, Eigen::MatrixXd::Zero(2 * n, N + 1)),
                          trajectory::FirstOrderHold(t, u0.replicate(1, N + 1)),
                          trajectory::FirstOrderHold(t, lambda0.replicate(1, N + 1)), t};
}

inline trajectory::Trajectory standingPlan(const multibody::Model& m, const std::vector<std::string>& contacts,
                                           double duration, Eigen::VectorXd* u0_out = nullptr) {
  return trajectory::Trajectory(m.name, m.nq(), m.nu(), {standingMode(m, contacts, 0.0, duration, "stand", u0_out)});
}

/// Every contact name of the model.
inline std::vector<std::string> allContacts(const multibody::Model& m) {
  std::vector<std::string> names;
  for (const auto& c : m.contacts) names.push_back(c.name);
  return names;
}

}  // namespace dircon::control_testing
