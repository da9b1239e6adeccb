<?xml version="1.0"?>
<!-- Pattern: Franka Panda: a fixed 7-joint arm, a hand on fixed joints and two prismatic fingers, the second mimicking the first (multiplier 1, offset 0). -->
<robot name="panda_pattern">
  <link name="panda_link0">
    <inertial><origin xyz="0 0 0"/><mass value="0.6"/><inertia ixx="0.003" ixy="0" ixz="0" iyy="0.003" iyz="0" izz="0.003"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link0.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="panda_link1">
    <inertial><origin xyz="0 0 -0.05"/><mass value="2.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link1.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link2">
    <inertial><origin xyz="0 0 -0.05"/><mass value="1.8"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link2.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/><origin xyz="0 0 0.15"/><axis xyz="0 1 0"/>
    <limit lower="-1.76" upper="1.76" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link3">
    <inertial><origin xyz="0 0 -0.05"/><mass value="1.6"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link3.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link4">
    <inertial><origin xyz="0 0 -0.05"/><mass value="1.4"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link4.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/><origin xyz="0 0 0.15"/><axis xyz="0 -1 0"/>
    <limit lower="-3.07" upper="-0.07" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link5">
    <inertial><origin xyz="0 0 -0.05"/><mass value="1.2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link5.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link6">
    <inertial><origin xyz="0 0 -0.05"/><mass value="1.0"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link6.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/><origin xyz="0 0 0.15"/><axis xyz="0 -1 0"/>
    <limit lower="-0.02" upper="3.75" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link7">
    <inertial><origin xyz="0 0 -0.05"/><mass value="0.7999999999999998"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
    <visual><geometry><mesh filename="package://meshes/link7.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link8"/>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/><origin xyz="0 0 0.107"/>
  </joint>
  <link name="panda_hand">
    <inertial><origin xyz="0 0 0"/><mass value="0.73"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/></inertial>
    <visual><geometry><mesh filename="package://meshes/hand.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/><child link="panda_hand"/><origin xyz="0 0 0"/>
  </joint>
  <link name="panda_leftfinger">
    <inertial><origin xyz="0 0 0"/><mass value="0.015"/><inertia ixx="2.4e-06" ixy="0" ixz="0" iyy="2.4e-06" iyz="0" izz="1e-06"/></inertial>
  </link>
  <link name="panda_rightfinger">
    <inertial><origin xyz="0 0 0"/><mass value="0.015"/><inertia ixx="2.4e-06" ixy="0" ixz="0" iyy="2.4e-06" iyz="0" izz="1e-06"/></inertial>
  </link>
  <joint name="panda_finger_joint1" type="prismatic">
    <parent link="panda_hand"/><child link="panda_leftfinger"/><origin xyz="0 0 0.0584"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
  </joint>
  <joint name="panda_finger_joint2" type="prismatic">
    <parent link="panda_hand"/><child link="panda_rightfinger"/><origin xyz="0 0 0.0584"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="panda_finger_joint1"/>
  </joint>
</robot>
