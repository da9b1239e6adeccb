<?xml version="1.0"?>
<!-- Pattern: a floating base whose URDF root is a massless dummy link joined
     by a fixed joint (offset and rotated) to the real pelvis. The loader
     merges base_link and pelvis into one root body that carries the
     pelvis's mass. -->
<robot name="dummy_root">
  <link name="base_link"/>
  <link name="pelvis">
    <inertial>
      <origin xyz="0.02 0 0.05" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.3" ixy="0.01" ixz="0" iyy="0.25" iyz="0" izz="0.2"/>
    </inertial>
  </link>
  <link name="thigh">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="2"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <joint name="base_to_pelvis" type="fixed">
    <parent link="base_link"/><child link="pelvis"/>
    <origin xyz="0.1 0 -0.05" rpy="0 0 0.3"/>
  </joint>
  <joint name="hip" type="revolute">
    <parent link="pelvis"/><child link="thigh"/>
    <origin xyz="0 0.1 -0.1" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="100" velocity="10"/>
  </joint>
</robot>
