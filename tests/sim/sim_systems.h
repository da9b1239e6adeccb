#pragma once
// Small test systems for the simulator, built in code (multibody::buildModel):
//  - block(gravity): a 1 kg point block on two prismatic joints (world x,
//    then z), one contact "foot" at its centre; planar (x, z rows). A slope
//    of angle α is the flat ground with gravity tilted by α.
//  - rod(): a uniform 1 kg, 1 m rod on a planar floating base (x, z, pitch),
//    body frame at its centre, I_cm,yy = m L² / 12; contacts "end_a" and
//    "end_b" at x = ∓0.5 m along the rod.
#include <cmath>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "multibody/model.h"
#include "sim/simulator.h"

namespace dircon::sim::test {

/// u = 0 for every input.
inline Controller zeroController(const multibody::Model& m) {
  return [nu = m.nu()](double, const Eigen::VectorXd&) { return Eigen::VectorXd::Zero(nu); };
}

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

namespace dircon::sim::test {

/// A rigid box (mass m, full edge lengths L = (Lx, Ly, Lz)) on a spatial
/// floating base (x, y, z, roll, pitch, yaw), body frame at its centre of
/// mass, I_cm = m/12 diag(Ly²+Lz², Lx²+Lz², Lx²+Ly²); eight corner contacts
/// named c<sx><sy><sz> (signs p/m), the four bottom ones ("..m") first.
struct BoxSpec {
  double mass = 2.0;
  Eigen::Vector3d L{0.4, 0.3, 0.2};
};

inline Eigen::Matrix3d boxInertia(const BoxSpec& b) {
  const Eigen::Vector3d L2 = b.L.cwiseProduct(b.L);
  return (b.mass / 12.0 * Eigen::Vector3d(L2.y() + L2.z(), L2.x() + L2.z(), L2.x() + L2.y())).asDiagonal();
}

inline multibody::Model box(const BoxSpec& b = {}, const Eigen::Vector3d& gravity_W = {0, 0, -9.81}) {
  const Eigen::Matrix3d I = boxInertia(b);
  std::ostringstream urdf;
  urdf.precision(17);
  urdf << R"(<?xml version="1.0"?><robot name="box"><link name="box"><inertial>)"
       << R"(<origin xyz="0 0 0" rpy="0 0 0"/><mass value=")" << b.mass << R"("/><inertia ixx=")" << I(0, 0)
       << R"(" ixy="0" ixz="0" iyy=")" << I(1, 1) << R"(" iyz="0" izz=")" << I(2, 2)
       << R"("/></inertial></link></robot>)";
  multibody::ModelOptions opt;
  opt.floating_base = multibody::FloatingBase::kSpatial;
  opt.gravity_W = gravity_W;
  for (int sz : {-1, 1})
    for (int sx : {1, -1})
      for (int sy : {1, -1}) {
        const std::string name = std::string("c") + (sx > 0 ? 'p' : 'm') + (sy > 0 ? 'p' : 'm') + (sz > 0 ? 'p' : 'm');
        opt.contacts.push_back({name, "box", 0.5 * Eigen::Vector3d(sx * b.L.x(), sy * b.L.y(), sz * b.L.z())});
      }
  return multibody::buildModel(urdf.str(), opt, "tests/sim/sim_systems.h:box");
}

}  // namespace dircon::sim::test
