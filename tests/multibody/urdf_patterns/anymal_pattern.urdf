<?xml version="1.0"?>
<!-- Pattern: ANYmal: a floating base whose base link's <inertia> is (0, 0, 3e-6), a real defect (it violates the triangle inequality), four legs with feet on fixed joints. -->
<robot name="anymal_pattern">
  <link name="base">
    <inertial><origin xyz="-0.02 0 0"/><mass value="16.8"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="3e-06"/></inertial>
    <visual><geometry><mesh filename="package://meshes/anymal_base.dae"/></geometry></visual><collision><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision>
  </link>
  <link name="LF_HIP">
    <inertial><origin xyz="0 0 0"/><mass value="1.4"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0026"/></inertial>
  </link>
  <link name="LF_THIGH">
    <inertial><origin xyz="0 0 -0.1"/><mass value="1.6"/><inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.0025"/></inertial>
  </link>
  <link name="LF_SHANK">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="LF_FOOT"/>
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/><child link="LF_HIP"/><origin xyz="0.3 0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/>
  </joint>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/><child link="LF_THIGH"/><origin xyz="0.06 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/><child link="LF_SHANK"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="LF_shank_fixed_LF_FOOT" type="fixed">
    <parent link="LF_SHANK"/><child link="LF_FOOT"/><origin xyz="0 0 -0.33"/>
  </joint>
  <link name="RF_HIP">
    <inertial><origin xyz="0 0 0"/><mass value="1.4"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0026"/></inertial>
  </link>
  <link name="RF_THIGH">
    <inertial><origin xyz="0 0 -0.1"/><mass value="1.6"/><inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.0025"/></inertial>
  </link>
  <link name="RF_SHANK">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="RF_FOOT"/>
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/><child link="RF_HIP"/><origin xyz="0.3 -0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/>
  </joint>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/><child link="RF_THIGH"/><origin xyz="0.06 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/><child link="RF_SHANK"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="RF_shank_fixed_RF_FOOT" type="fixed">
    <parent link="RF_SHANK"/><child link="RF_FOOT"/><origin xyz="0 0 -0.33"/>
  </joint>
  <link name="LH_HIP">
    <inertial><origin xyz="0 0 0"/><mass value="1.4"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0026"/></inertial>
  </link>
  <link name="LH_THIGH">
    <inertial><origin xyz="0 0 -0.1"/><mass value="1.6"/><inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.0025"/></inertial>
  </link>
  <link name="LH_SHANK">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="LH_FOOT"/>
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/><child link="LH_HIP"/><origin xyz="-0.3 0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/>
  </joint>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/><child link="LH_THIGH"/><origin xyz="0.06 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/><child link="LH_SHANK"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="LH_shank_fixed_LH_FOOT" type="fixed">
    <parent link="LH_SHANK"/><child link="LH_FOOT"/><origin xyz="0 0 -0.33"/>
  </joint>
  <link name="RH_HIP">
    <inertial><origin xyz="0 0 0"/><mass value="1.4"/><inertia ixx="0.0026" ixy="0" ixz="0" iyy="0.0026" iyz="0" izz="0.0026"/></inertial>
  </link>
  <link name="RH_THIGH">
    <inertial><origin xyz="0 0 -0.1"/><mass value="1.6"/><inertia ixx="0.018" ixy="0" ixz="0" iyy="0.018" iyz="0" izz="0.0025"/></inertial>
  </link>
  <link name="RH_SHANK">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.005" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0002"/></inertial>
  </link>
  <link name="RH_FOOT"/>
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/><child link="RH_HIP"/><origin xyz="-0.3 -0.1 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.72" upper="0.49" effort="80" velocity="7.5"/>
  </joint>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/><child link="RH_THIGH"/><origin xyz="0.06 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/><child link="RH_SHANK"/><origin xyz="0 0 -0.25"/><axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="80" velocity="7.5"/>
  </joint>
  <joint name="RH_shank_fixed_RH_FOOT" type="fixed">
    <parent link="RH_SHANK"/><child link="RH_FOOT"/><origin xyz="0 0 -0.33"/>
  </joint>
</robot>
