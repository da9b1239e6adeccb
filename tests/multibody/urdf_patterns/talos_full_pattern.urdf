<?xml version="1.0"?>
<!-- Pattern: TALOS full: a floating base, arms with force-torque and gripper frames on fixed joints, and grippers whose finger joints mimic the gripper joint (multiplier 1, and -1.0731 for the fingertips). -->
<robot name="talos_full_pattern">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="13.5"/><inertia ixx="0.11" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.07"/></inertial>
    <visual><geometry><mesh filename="package://meshes/base_link.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="torso_2_link">
    <inertial><origin xyz="0 0 0.2"/><mass value="17.0"/><inertia ixx="0.4" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.25"/></inertial>
  </link>
  <joint name="torso_1_joint" type="revolute">
    <parent link="base_link"/><child link="torso_2_link"/><origin xyz="0 0 0.07"/><axis xyz="0 0 1"/>
    <limit lower="-1.3" upper="1.3" effort="200" velocity="5.9"/>
  </joint>
  <link name="imu_link"/>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/><child link="imu_link"/><origin xyz="0.04 0 0"/>
  </joint>
  <link name="arm_left_1_link">
    <inertial><origin xyz="0 0 -0.1"/><mass value="2.7"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="arm_left_1_joint" type="revolute">
    <parent link="torso_2_link"/><child link="arm_left_1_link"/><origin xyz="0 0.2 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1.57" upper="0.79" effort="44" velocity="2.7"/>
  </joint>
  <link name="wrist_left_ft_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="wrist_left_ft_joint" type="fixed">
    <parent link="arm_left_1_link"/><child link="wrist_left_ft_link"/><origin xyz="0 0 -0.3"/>
  </joint>
  <link name="gripper_left_base_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="gripper_left_base_joint" type="fixed">
    <parent link="wrist_left_ft_link"/><child link="gripper_left_base_link"/><origin xyz="0 0 -0.05"/>
  </joint>
  <link name="gripper_left_motor_double_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.14"/><inertia ixx="5e-05" ixy="0" ixz="0" iyy="6e-05" iyz="0" izz="4e-05"/></inertial>
  </link>
  <joint name="gripper_left_joint" type="revolute">
    <parent link="gripper_left_base_link"/><child link="gripper_left_motor_double_link"/><origin xyz="0 0 -0.05"/><axis xyz="1 0 0"/>
    <limit lower="-0.96" upper="0" effort="1" velocity="1"/>
  </joint>
  <link name="gripper_left_inner_double_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="gripper_left_inner_double_joint" type="revolute">
    <parent link="gripper_left_base_link"/><child link="gripper_left_inner_double_link"/><origin xyz="0 0.02 -0.07"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="0" effort="1" velocity="1"/>
    <mimic joint="gripper_left_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="gripper_left_fingertip_1_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.03"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <joint name="gripper_left_fingertip_1_joint" type="revolute">
    <parent link="gripper_left_inner_double_link"/><child link="gripper_left_fingertip_1_link"/><origin xyz="0 0 -0.05"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.03" effort="1" velocity="1"/>
    <mimic joint="gripper_left_joint" multiplier="-1.0731" offset="0"/>
  </joint>
  <link name="arm_right_1_link">
    <inertial><origin xyz="0 0 -0.1"/><mass value="2.7"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="arm_right_1_joint" type="revolute">
    <parent link="torso_2_link"/><child link="arm_right_1_link"/><origin xyz="0 -0.2 0.3"/><axis xyz="0 1 0"/>
    <limit lower="-1.57" upper="0.79" effort="44" velocity="2.7"/>
  </joint>
  <link name="wrist_right_ft_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="wrist_right_ft_joint" type="fixed">
    <parent link="arm_right_1_link"/><child link="wrist_right_ft_link"/><origin xyz="0 0 -0.3"/>
  </joint>
  <link name="gripper_right_base_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="gripper_right_base_joint" type="fixed">
    <parent link="wrist_right_ft_link"/><child link="gripper_right_base_link"/><origin xyz="0 0 -0.05"/>
  </joint>
  <link name="gripper_right_motor_double_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.14"/><inertia ixx="5e-05" ixy="0" ixz="0" iyy="6e-05" iyz="0" izz="4e-05"/></inertial>
  </link>
  <joint name="gripper_right_joint" type="revolute">
    <parent link="gripper_right_base_link"/><child link="gripper_right_motor_double_link"/><origin xyz="0 0 -0.05"/><axis xyz="1 0 0"/>
    <limit lower="-0.96" upper="0" effort="1" velocity="1"/>
  </joint>
  <link name="gripper_right_inner_double_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="gripper_right_inner_double_joint" type="revolute">
    <parent link="gripper_right_base_link"/><child link="gripper_right_inner_double_link"/><origin xyz="0 0.02 -0.07"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="0" effort="1" velocity="1"/>
    <mimic joint="gripper_right_joint" multiplier="1" offset="0"/>
  </joint>
  <link name="gripper_right_fingertip_1_link">
    <inertial><origin xyz="0 0 0"/><mass value="0.03"/><inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/></inertial>
  </link>
  <joint name="gripper_right_fingertip_1_joint" type="revolute">
    <parent link="gripper_right_inner_double_link"/><child link="gripper_right_fingertip_1_link"/><origin xyz="0 0 -0.05"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="1.03" effort="1" velocity="1"/>
    <mimic joint="gripper_right_joint" multiplier="-1.0731" offset="0"/>
  </joint>
  <link name="leg_l_uleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="8.0"/><inertia ixx="0.11" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="leg_l_lleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="4.5"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="leg_l_foot">
    <inertial><origin xyz="0.03 0 -0.04"/><mass value="2.0"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="leg_l_leg_hpy" type="revolute">
    <parent link="base_link"/><child link="leg_l_uleg"/><origin xyz="0 0.09 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.6" effort="260" velocity="12"/>
  </joint>
  <joint name="leg_l_leg_kny" type="revolute">
    <parent link="leg_l_uleg"/><child link="leg_l_lleg"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="220" velocity="12"/>
  </joint>
  <joint name="leg_l_leg_aky" type="revolute">
    <parent link="leg_l_lleg"/><child link="leg_l_foot"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="220" velocity="12"/>
  </joint>
  <link name="leg_r_uleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="8.0"/><inertia ixx="0.11" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="leg_r_lleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="4.5"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="leg_r_foot">
    <inertial><origin xyz="0.03 0 -0.04"/><mass value="2.0"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="leg_r_leg_hpy" type="revolute">
    <parent link="base_link"/><child link="leg_r_uleg"/><origin xyz="0 -0.09 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.6" effort="260" velocity="12"/>
  </joint>
  <joint name="leg_r_leg_kny" type="revolute">
    <parent link="leg_r_uleg"/><child link="leg_r_lleg"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="220" velocity="12"/>
  </joint>
  <joint name="leg_r_leg_aky" type="revolute">
    <parent link="leg_r_lleg"/><child link="leg_r_foot"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="220" velocity="12"/>
  </joint>
</robot>
