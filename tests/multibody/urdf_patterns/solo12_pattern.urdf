<?xml version="1.0"?>
<!-- Pattern: Solo12 quadruped: a floating base, four legs of three revolute joints, massless feet on fixed joints. -->
<robot name="solo12_pattern">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="1.25"/><inertia ixx="0.0043" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.019"/></inertial>
    <visual><geometry><mesh filename="package://meshes/solo_body.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="FL_SHOULDER">
    <inertial><origin xyz="0 0 0"/><mass value="0.14"/><inertia ixx="8e-05" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="FL_UPPER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.15"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="2e-05"/></inertial>
  </link>
  <link name="FL_LOWER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.03"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="2e-06"/></inertial>
  </link>
  <link name="FL_FOOT"/>
  <joint name="FL_HAA" type="revolute">
    <parent link="base_link"/><child link="FL_SHOULDER"/><origin xyz="0.19 0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <joint name="FL_HFE" type="revolute">
    <parent link="FL_SHOULDER"/><child link="FL_UPPER_LEG"/><origin xyz="0 0.02 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="FL_KFE" type="revolute">
    <parent link="FL_UPPER_LEG"/><child link="FL_LOWER_LEG"/><origin xyz="0 0 -0.16"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="FL_ANKLE" type="fixed">
    <parent link="FL_LOWER_LEG"/><child link="FL_FOOT"/><origin xyz="0 0 -0.16"/>
  </joint>
  <link name="FR_SHOULDER">
    <inertial><origin xyz="0 0 0"/><mass value="0.14"/><inertia ixx="8e-05" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="FR_UPPER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.15"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="2e-05"/></inertial>
  </link>
  <link name="FR_LOWER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.03"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="2e-06"/></inertial>
  </link>
  <link name="FR_FOOT"/>
  <joint name="FR_HAA" type="revolute">
    <parent link="base_link"/><child link="FR_SHOULDER"/><origin xyz="0.19 -0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <joint name="FR_HFE" type="revolute">
    <parent link="FR_SHOULDER"/><child link="FR_UPPER_LEG"/><origin xyz="0 0.02 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="FR_KFE" type="revolute">
    <parent link="FR_UPPER_LEG"/><child link="FR_LOWER_LEG"/><origin xyz="0 0 -0.16"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="FR_ANKLE" type="fixed">
    <parent link="FR_LOWER_LEG"/><child link="FR_FOOT"/><origin xyz="0 0 -0.16"/>
  </joint>
  <link name="HL_SHOULDER">
    <inertial><origin xyz="0 0 0"/><mass value="0.14"/><inertia ixx="8e-05" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="HL_UPPER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.15"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="2e-05"/></inertial>
  </link>
  <link name="HL_LOWER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.03"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="2e-06"/></inertial>
  </link>
  <link name="HL_FOOT"/>
  <joint name="HL_HAA" type="revolute">
    <parent link="base_link"/><child link="HL_SHOULDER"/><origin xyz="-0.19 0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <joint name="HL_HFE" type="revolute">
    <parent link="HL_SHOULDER"/><child link="HL_UPPER_LEG"/><origin xyz="0 0.02 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="HL_KFE" type="revolute">
    <parent link="HL_UPPER_LEG"/><child link="HL_LOWER_LEG"/><origin xyz="0 0 -0.16"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="HL_ANKLE" type="fixed">
    <parent link="HL_LOWER_LEG"/><child link="HL_FOOT"/><origin xyz="0 0 -0.16"/>
  </joint>
  <link name="HR_SHOULDER">
    <inertial><origin xyz="0 0 0"/><mass value="0.14"/><inertia ixx="8e-05" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="HR_UPPER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.15"/><inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="2e-05"/></inertial>
  </link>
  <link name="HR_LOWER_LEG">
    <inertial><origin xyz="0 0 -0.08"/><mass value="0.03"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="2e-06"/></inertial>
  </link>
  <link name="HR_FOOT"/>
  <joint name="HR_HAA" type="revolute">
    <parent link="base_link"/><child link="HR_SHOULDER"/><origin xyz="-0.19 -0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="2.7" velocity="30"/>
  </joint>
  <joint name="HR_HFE" type="revolute">
    <parent link="HR_SHOULDER"/><child link="HR_UPPER_LEG"/><origin xyz="0 0.02 0"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="HR_KFE" type="revolute">
    <parent link="HR_UPPER_LEG"/><child link="HR_LOWER_LEG"/><origin xyz="0 0 -0.16"/><axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="2.7" velocity="30"/>
  </joint>
  <joint name="HR_ANKLE" type="fixed">
    <parent link="HR_LOWER_LEG"/><child link="HR_FOOT"/><origin xyz="0 0 -0.16"/>
  </joint>
</robot>
