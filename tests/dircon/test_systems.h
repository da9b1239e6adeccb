#pragma once
// Tiny mechanical systems with closed-form answers, built from URDF strings.
#include <string>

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

}  // namespace dircon::testing
