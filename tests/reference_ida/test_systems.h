#pragma once
// Small test systems for the IDA reference, built from URDF strings so the
// tests do not depend on files being edited elsewhere:
//  - pendulum (robots/pendulum, ODE, 1 dof, actuated),
//  - pendulumMaximal: the same pendulum as a planar floating body (x, z,
//    pitch) whose pivot is held by a point-to-world loop, optionally also by a
//    redundant contact at the same point (4 rows, rank 2),
//  - fourBar: a planar parallelogram four-bar (3 joints, 2 loop rows, 1 dof).
#include <string>

#include <Eigen/Core>

#include "multibody/model.h"

namespace dircon::reference::test {

/// robots/pendulum: bob of 1 kg at 1 m, I_cm = 0.001, pivot about y, nu = 1.
inline multibody::Model pendulum() {
  return multibody::loadModel(std::string(DIRCON_ROBOTS_DIR) + "/pendulum/model.yaml");
}

/// The pendulum in maximal coordinates q = (x, z, θ). Loop "pivot" holds the
/// arm's origin at the world origin; contact "pivot_contact" is the same
/// point (for a rank-deficient set). Actuated: base_pitch (same torque as the
/// pendulum's pivot motor). With x = z = 0, θ matches the pendulum's q.
inline multibody::Model pendulumMaximal() {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="pendulum_maximal">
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
  return multibody::buildModel(urdf, opt, "test_systems.h:pendulum_maximal");
}

/// Link lengths of the four-bar: crank and rocker 1 m, coupler and ground 1.5 m.
constexpr double kFourBarCoupler = 1.5;

/// Planar parallelogram four-bar: crank (j1, hanging along -z), coupler (j2,
/// along +x), rocker (j3, along +z); loop "closure" holds the rocker tip at
/// (1.5, 0, 0). Rotation about +y by θ maps (0,0,-1) to (-sin θ, 0, -cos θ),
/// so q = (θ, -θ, θ) closes the loop for every θ (the coupler stays level)
/// and v = ω (1, -1, 1) is tangent to it. Actuated: j1.
inline multibody::Model fourBar() {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="four_bar">
  <link name="ground"/>
  <link name="crank">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1.0"/>
      <inertia ixx="0.0834" ixy="0" ixz="0" iyy="0.0834" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="coupler">
    <inertial><origin xyz="0.75 0 0"/><mass value="1.0"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.1876" iyz="0" izz="0.1876"/></inertial>
  </link>
  <link name="rocker">
    <inertial><origin xyz="0 0 0.5"/><mass value="1.0"/>
      <inertia ixx="0.0834" ixy="0" ixz="0" iyy="0.0834" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="j1" type="continuous">
    <parent link="ground"/><child link="crank"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="crank"/><child link="coupler"/><origin xyz="0 0 -1"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="j3" type="continuous">
    <parent link="coupler"/><child link="rocker"/><origin xyz="1.5 0 0"/><axis xyz="0 1 0"/>
  </joint>
</robot>)";
  multibody::ModelOptions opt;
  opt.planar = true;
  opt.actuated = {"j1"};
  multibody::ModelOptions::LoopSpec loop;
  loop.name = "closure";
  loop.kind = multibody::LoopConstraint::Kind::kPointToWorld;
  loop.a = {"tip", "rocker", Eigen::Vector3d(0, 0, 1)};
  loop.anchor_W = Eigen::Vector3d(kFourBarCoupler, 0, 0);
  opt.loops = {loop};
  return multibody::buildModel(urdf, opt, "test_systems.h:four_bar");
}

/// A state on the four-bar's manifold: q = (θ, -θ, θ), v = ω (1, -1, 1).
inline Eigen::VectorXd fourBarState(double theta, double omega) {
  Eigen::VectorXd x(6);
  x << theta, -theta, theta, omega, -omega, omega;
  return x;
}

}  // namespace dircon::reference::test
