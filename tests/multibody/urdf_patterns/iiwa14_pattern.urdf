<?xml version="1.0"?>
<!-- Pattern: KUKA iiwa14: a fixed 7-joint arm whose links carry meshes and collision shapes, an end-effector frame on a fixed joint. -->
<robot name="iiwa14_pattern">
  <link name="iiwa_link_0">
    <inertial><origin xyz="-0.1 0 0.07"/><mass value="5.0"/><inertia ixx="0.05" ixy="0" ixz="0" iyy="0.06" iyz="0" izz="0.03"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_0.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="iiwa_link_1">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="4.0"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_1.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/><child link="iiwa_link_1"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="320" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_2">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="3.6"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_2.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/><child link="iiwa_link_2"/><origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="320" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_3">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="3.2"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_3.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/><child link="iiwa_link_3"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="176" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_4">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="2.8"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_4.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/><child link="iiwa_link_4"/><origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="176" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_5">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="2.4"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_5.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/><child link="iiwa_link_5"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="176" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_6">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="2.0"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_6.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/><child link="iiwa_link_6"/><origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-2.09" upper="2.09" effort="176" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_7">
    <inertial><origin xyz="0 -0.03 0.12"/><mass value="1.5999999999999996"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link_7.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/><child link="iiwa_link_7"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.96" upper="2.96" effort="176" velocity="1.48"/>
  </joint>
  <link name="iiwa_link_ee"/>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/><child link="iiwa_link_ee"/><origin xyz="0 0 0.045"/>
  </joint>
</robot>
