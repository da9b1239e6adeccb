<?xml version="1.0"?>
<!-- Pattern: two pendulums on a fixed frame coupled by a mimic joint, q_b = -0.5 q_a + 0.2 (hand-derived reduced dynamics in test_public_urdfs.cpp). -->
<robot name="coupled_pendulums">
  <link name="frame"/>
  <link name="pendulum_a">
    <inertial><origin xyz="0 0 -0.4"/><mass value="1.5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="pendulum_b">
    <inertial><origin xyz="0 0 -0.25"/><mass value="0.8"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="joint_a" type="revolute">
    <parent link="frame"/><child link="pendulum_a"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="joint_b" type="revolute">
    <parent link="frame"/><child link="pendulum_b"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
    <mimic joint="joint_a" multiplier="-0.5" offset="0.2"/>
  </joint>
</robot>
