<?xml version="1.0"?>
<!-- Pattern: Atlas v3-ish humanoid: a floating pelvis, revolute legs and torso, and a continuous (unlimited) lidar spindle joint. -->
<robot name="atlas_v3_pattern">
  <link name="pelvis">
    <inertial><origin xyz="0 0 0"/><mass value="14.0"/><inertia ixx="0.12" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="package://meshes/pelvis.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="utorso">
    <inertial><origin xyz="0 0 0.2"/><mass value="30.0"/><inertia ixx="1.4" ixy="0" ixz="0" iyy="1.1" iyz="0" izz="0.9"/></inertial>
  </link>
  <joint name="back_bkz" type="revolute">
    <parent link="pelvis"/><child link="utorso"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="12"/>
  </joint>
  <link name="head">
    <inertial><origin xyz="0 0 0"/><mass value="1.4"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.004"/></inertial>
  </link>
  <joint name="neck_ry" type="revolute">
    <parent link="utorso"/><child link="head"/><origin xyz="0.2 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="1.1" effort="5" velocity="6"/>
  </joint>
  <link name="hokuyo_link">
    <inertial><origin xyz="0.01 0 0.09"/><mass value="0.06"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.0011"/></inertial>
  </link>
  <joint name="hokuyo_joint" type="continuous">
    <parent link="head"/><child link="hokuyo_link"/><origin xyz="-0.04 0 0.1"/><axis xyz="1 0 0"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="l_uleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="8.0"/><inertia ixx="0.11" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="l_lleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="4.5"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="l_foot">
    <inertial><origin xyz="0.03 0 -0.04"/><mass value="2.0"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="l_leg_hpy" type="revolute">
    <parent link="pelvis"/><child link="l_uleg"/><origin xyz="0 0.09 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.6" effort="260" velocity="12"/>
  </joint>
  <joint name="l_leg_kny" type="revolute">
    <parent link="l_uleg"/><child link="l_lleg"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="220" velocity="12"/>
  </joint>
  <joint name="l_leg_aky" type="revolute">
    <parent link="l_lleg"/><child link="l_foot"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="220" velocity="12"/>
  </joint>
  <link name="r_uleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="8.0"/><inertia ixx="0.11" ixy="0" ixz="0" iyy="0.11" iyz="0" izz="0.02"/></inertial>
  </link>
  <link name="r_lleg">
    <inertial><origin xyz="0 0 -0.2"/><mass value="4.5"/><inertia ixx="0.08" ixy="0" ixz="0" iyy="0.08" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="r_foot">
    <inertial><origin xyz="0.03 0 -0.04"/><mass value="2.0"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.007" iyz="0" izz="0.008"/></inertial>
  </link>
  <joint name="r_leg_hpy" type="revolute">
    <parent link="pelvis"/><child link="r_uleg"/><origin xyz="0 -0.09 -0.1"/><axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.6" effort="260" velocity="12"/>
  </joint>
  <joint name="r_leg_kny" type="revolute">
    <parent link="r_uleg"/><child link="r_lleg"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="2.3" effort="220" velocity="12"/>
  </joint>
  <joint name="r_leg_aky" type="revolute">
    <parent link="r_lleg"/><child link="r_foot"/><origin xyz="0 0 -0.42"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="0.7" effort="220" velocity="12"/>
  </joint>
</robot>
