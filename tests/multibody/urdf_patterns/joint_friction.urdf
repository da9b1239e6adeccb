<?xml version="1.0"?>
<!-- Pattern: joints with <dynamics damping friction> (a simulator-oriented
     URDF). Damping is used; Coulomb friction is not modelled. -->
<robot name="joint_friction">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <dynamics damping="0.7" friction="0.5"/>
  </joint>
</robot>
