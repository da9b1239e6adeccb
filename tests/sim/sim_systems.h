#pragma once
// Small test systems for the simulator, built in code (multibody::buildModel):
//  - block(gravity): a 1 kg point block on two prismatic joints (world x,
//    then z), one contact "foot" at its centre; planar (x, z rows). A slope
//    of angle α is the flat ground with gravity tilted by α.
//  - rod(): a uniform 1 kg, 1 m rod on a planar floating base (x, z, pitch),
//    body frame at its centre, I_cm,yy = m L² / 12; contacts "end_a" and
//    "end_b" at x = ∓0.5 m along the rod.
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "multibody/model.h"

namespace dircon::sim::test {

inline multibody::Model block(const Eigen::Vector3d& gravity_W) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="block">
  <link name="ground"/>
  <link name="slider_x">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1e-09"/>
      <inertia ixx="1e-12" ixy="0" ixz="0" iyy="1e-12" iyz="0" izz="1e-12"/></inertial>
  </link>
  <link name="block">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/></inertial>
  </link>
  <joint name="slide_x" type="prismatic">
    <parent link="ground"/><child link="slider_x"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="10"/>
  </joint>
  <joint name="slide_z" type="prismatic">
    <parent link="slider_x"/><child link="block"/><origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-1000" upper="1000" effort="0" velocity="10"/>
  </joint>
</robot>)";
  multibody::ModelOptions opt;
  opt.planar = true;
  opt.contacts = {{"foot", "block", Eigen::Vector3d::Zero()}};
  opt.gravity_W = gravity_W;
  return multibody::buildModel(urdf, opt, "tests/sim/sim_systems.h:block");
}

/// Gravity of magnitude g tilted by α about y, so that the flat ground is a
/// slope descending towards +x: g_W = g (sin α, 0, -cos α).
inline Eigen::Vector3d tiltedGravity(double alpha, double g = 9.81) {
  return {g * std::sin(alpha), 0.0, -g * std::cos(alpha)};
}

inline multibody::Model rod() {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="rod">
  <link name="rod">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1.0"/>
      <inertia ixx="1e-4" ixy="0" ixz="0" iyy="0.08333333333333333" iyz="0" izz="0.08333333333333333"/></inertial>
  </link>
</robot>)";
  multibody::ModelOptions opt;
  opt.floating_base = multibody::FloatingBase::kPlanar;
  opt.planar = true;
  opt.contacts = {{"end_a", "rod", Eigen::Vector3d(-0.5, 0, 0)}, {"end_b", "rod", Eigen::Vector3d(0.5, 0, 0)}};
  return multibody::buildModel(urdf, opt, "tests/sim/sim_systems.h:rod");
}

}  // namespace dircon::sim::test
