#pragma once
// Test systems for the IDA stepper and the IDA reference:
//  - robot(name): robots/<name>/model.yaml,
//  - pendulumPinnedFloating: robots/pendulum as a planar floating body (x, z,
//    pitch) whose pivot is held by a point-to-world loop, optionally also by a
//    redundant contact at the same point (4 rows, rank 2).
#include <string>

#include <Eigen/Core>
#include <Eigen/SVD>

#include "multibody/dynamics.h"
#include "multibody/model.h"

namespace dircon::integration::test {

/// robots/<name>/model.yaml (pendulum: bob of 1 kg at 1 m, I_cm = 0.001, nu = 1).
inline multibody::Model robot(const std::string& name) {
  return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/" + name + "/model.yaml");
}

/// The pendulum in maximal coordinates q = (x, z, θ). Loop "pivot" holds the
/// arm's origin at the world origin; contact "pivot_contact" is the same
/// point (for a rank-deficient set). Actuated: base_pitch (same torque as the
/// pendulum's pivot motor). With x = z = 0, θ matches the pendulum's q.
inline multibody::Model pendulumPinnedFloating() {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="pendulum_pinned_floating">
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -1" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
</robot>)";
  multibody::ModelOptions opt;
  opt.floating_base = multibody::FloatingBase::kPlanar;
  opt.planar = true;
  opt.actuated = {"base_pitch"};
  opt.contacts = {{"pivot_contact", "arm", Eigen::Vector3d::Zero()}};
  multibody::ModelOptions::LoopSpec loop;
  loop.name = "pivot";
  loop.kind = multibody::LoopConstraint::Kind::kPointToWorld;
  loop.a = {"pivot", "arm", Eigen::Vector3d::Zero()};
  loop.anchor_W = Eigen::Vector3d::Zero();
  opt.loops = {loop};
  return multibody::buildModel(urdf, opt, "test_systems.h:pendulum_pinned_floating");
}

/// x = (q, v) with v = speed * n, n the unit null vector of J(q) with the
/// largest weight on coordinate `lead` (a velocity on the manifold; q is
/// assumed to close the loops). No constraints: v = speed * e_lead.
inline Eigen::VectorXd tangentState(const multibody::Model& model, const multibody::ConstraintSet& set,
                                    const Eigen::VectorXd& q, double speed, int lead = 0) {
  const int n = model.nq();
  Eigen::VectorXd x(2 * n);
  x.head(n) = q;
  Eigen::VectorXd dir = Eigen::VectorXd::Unit(n, lead);
  if (multibody::constraintRows(model, set) > 0) {
    multibody::Data<double> data(model);
    multibody::forwardKinematics(model, data, q);
    Eigen::MatrixXd J;
    multibody::constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
    // Project e_lead onto null(J): dir - J⁺ J dir.
    dir -= J.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(J * dir);
    dir.normalize();
  }
  x.tail(n) = speed * dir;
  return x;
}

/// The least-norm input u that holds x = (q, 0) still (v̇ = 0) with the
/// set's constraint forces: [B  Jᵀ] (u; λ) = C(q, 0), least squares.
inline Eigen::VectorXd holdingInput(const multibody::Model& model, const multibody::ConstraintSet& set,
                                    const Eigen::VectorXd& q) {
  multibody::Data<double> data(model);
  const Eigen::VectorXd v = Eigen::VectorXd::Zero(model.nv());
  multibody::forwardKinematics(model, data, q, v);
  const Eigen::VectorXd C = multibody::biasForces(model, data, q, v);
  Eigen::MatrixXd J;
  multibody::constraintKinematics<double>(model, data, set, nullptr, &J, nullptr);
  Eigen::MatrixXd A(model.nv(), model.nu() + J.rows());
  A << model.B, J.transpose();
  const Eigen::VectorXd sol = A.jacobiSvd(Eigen::ComputeThinU | Eigen::ComputeThinV).solve(C);
  return sol.head(model.nu());
}

}  // namespace dircon::integration::test
