#pragma once
// Tiny mechanical systems with closed-form answers, built from URDF strings.
#include <cmath>
#include <string>

#include "transcription/transcription.h"
#include "multibody/model.h"

namespace dircon::testing {

/// A 1 kg slider along world x. `damping` gives v̇ = -damping·v when
/// unactuated; `actuated` adds a force input with |u| <= 1.
inline multibody::Model slider(double damping, bool actuated) {
  const std::string urdf = R"(<robot name="slider">
    <link name="base"/>
    <link name="cart"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="x" type="prismatic"><parent link="base"/><child link="cart"/><axis xyz="1 0 0"/>
      <limit lower="-10" upper="10" effort="1" velocity="10"/></joint>
  </robot>)";
  multibody::ModelOptions opt;
  opt.planar = true;
  if (actuated) opt.actuated = {"x"};
  if (damping > 0) opt.springs["x"] = {0.0, damping, 0.0};
  return multibody::buildModel(urdf, opt, "slider.urdf");
}

/// A small, well-conditioned planar robot with contacts: a 5 kg box on a
/// planar floating base with one actuated 1 kg leg; contacts at the leg's
/// foot and at the box's two lower corners. n = 4, m = 1.
inline multibody::Model boxWithLeg() {
  const std::string urdf = R"(<robot name="box_with_leg">
    <link name="box"><inertial><mass value="5"/><inertia ixx="0.2" iyy="0.25" izz="0.2" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="leg"><inertial><origin xyz="0 0 -0.25"/><mass value="1"/><inertia ixx="0.03" iyy="0.03" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="hip" type="revolute"><parent link="box"/><child link="leg"/><axis xyz="0 1 0"/>
      <limit lower="-2" upper="2" effort="50" velocity="10"/></joint>
  </robot>)";
  multibody::ModelOptions opt;
  opt.floating_base = multibody::FloatingBase::kPlanar;
  opt.actuated = {"hip"};
  opt.contacts = {{"foot", "leg", Eigen::Vector3d(0, 0, -0.5)},
                  {"corner_front", "box", Eigen::Vector3d(0.3, 0, -0.2)},
                  {"corner_back", "box", Eigen::Vector3d(-0.3, 0, -0.2)}};
  return multibody::buildModel(urdf, opt, "box_with_leg.urdf");
}

/// A mode of boxWithLeg() exercising every term kind: the foot and both
/// corners held, 3 knots, a free time step, a Coulomb cone on the foot and a
/// polyhedral one on the back corner; rows chosen at a tilted pose.
inline transcription::ModeSpec boxWithLegMode() {
  transcription::ModeSpec mode;
  mode.contacts = {"foot", "corner_front", "corner_back"};
  mode.num_knots = 3;
  mode.h = 0.1;
  mode.free_time_step = true;
  mode.q_nominal = Eigen::Vector4d(0.0, 0.2, 0.0, 0.0);
  mode.friction["foot"] = {0.8, transcription::FrictionModel::kCone, 4};
  mode.friction["corner_back"] = {0.8, transcription::FrictionModel::kPolyhedral, 4};
  return mode;
}

}  // namespace dircon::testing

namespace dircon::testing {

/// The same physical pendulum in two coordinate systems, for known-answer
/// tests that must agree (issue: "one physical optimal-control problem posed
/// in two coordinate systems"): a rigid body of mass 1 kg, inertia 0.05
/// kg m² about its COM, whose pivot end sits l = 0.5 m from the COM, driven
/// by a torque u about the pivot (the y axis, planar x-z).
///   minimal:  one revolute joint `pivot`, q = θ (0: hanging).
///   maximal:  the free planar body (x, z, θ of its COM: sliders of 1e-9 kg,
///             every moving link needs a mass) pinned at its pivot end to the
///             world origin by a point loop (2 rows); u acts on θ.
/// θ is the same angle in both: the COM is at −R_y(θ)(0, 0, l).
constexpr double kPendulumArm = 0.5;

inline multibody::Model pendulumMinimal() {
  const std::string urdf = R"(<robot name="pendulum_minimal">
    <link name="world"/>
    <link name="body"><inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="pivot" type="revolute"><parent link="world"/><child link="body"/><axis xyz="0 1 0"/>
      <limit lower="-100" upper="100" effort="1000" velocity="100"/></joint>
  </robot>)";
  multibody::ModelOptions opt;
  opt.planar = true;
  opt.actuated = {"pivot"};
  return multibody::buildModel(urdf, opt, "pendulum_minimal.urdf");
}

inline multibody::Model pendulumMaximal() {
  const std::string urdf = R"(<robot name="pendulum_pinned_body">
    <link name="world"/>
    <link name="slider_x"><inertial><mass value="1e-9"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="slider_z"><inertial><mass value="1e-9"/><inertia ixx="1e-9" iyy="1e-9" izz="1e-9" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <link name="body"><inertial><mass value="1"/><inertia ixx="0.05" iyy="0.05" izz="0.05" ixy="0" ixz="0" iyz="0"/></inertial></link>
    <joint name="x" type="prismatic"><parent link="world"/><child link="slider_x"/><axis xyz="1 0 0"/>
      <limit lower="-10" upper="10" effort="0" velocity="100"/></joint>
    <joint name="z" type="prismatic"><parent link="slider_x"/><child link="slider_z"/><axis xyz="0 0 1"/>
      <limit lower="-10" upper="10" effort="0" velocity="100"/></joint>
    <joint name="theta" type="revolute"><parent link="slider_z"/><child link="body"/><axis xyz="0 1 0"/>
      <limit lower="-100" upper="100" effort="1000" velocity="100"/></joint>
  </robot>)";
  multibody::ModelOptions opt;
  opt.planar = true;
  opt.actuated = {"theta"};
  multibody::ModelOptions::LoopSpec pin;
  pin.name = "pin";
  pin.kind = multibody::LoopConstraint::Kind::kPointToWorld;
  pin.a = {"pivot_end", "body", Eigen::Vector3d(0, 0, kPendulumArm)};
  opt.loops = {pin};
  opt.home = {{"z", -kPendulumArm}};  // hanging at rest
  return multibody::buildModel(urdf, opt, "pendulum_pinned_body.urdf");
}

/// Maximal coordinates (x, z, θ) of the pinned body at angle θ, and their rates.
inline Eigen::VectorXd pendulumMaximalState(double theta, double theta_dot) {
  Eigen::VectorXd x(6);
  const double l = kPendulumArm;
  // COM = −R_y(θ)(0, 0, l) = (−l sin θ, −l cos θ)·... with R_y(θ)(0,0,l) = (l sin θ, 0, l cos θ).
  x << -l * std::sin(theta), -l * std::cos(theta), theta, -l * std::cos(theta) * theta_dot,
      l * std::sin(theta) * theta_dot, theta_dot;
  return x;
}

}  // namespace dircon::testing
