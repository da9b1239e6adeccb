<?xml version="1.0"?>
<!-- Pattern: massless and inertia-free links on fixed joints (an IMU frame
     without <inertial>, a camera frame with mass 0 and zero inertia, a
     point-mass tool with zero inertia) merged exactly into their parent. -->
<robot name="sensor_frames">
  <link name="base"/>
  <link name="upper">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.001"/>
    </inertial>
  </link>
  <link name="imu_link"/>
  <link name="camera_link">
    <inertial><mass value="0"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link>
  <link name="lower">
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="tool_tip"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="20" velocity="5"/>
  </joint>
  <joint name="imu_mount" type="fixed">
    <parent link="upper"/><child link="imu_link"/><origin xyz="0 0 -0.1" rpy="0 0 0"/>
  </joint>
  <joint name="camera_mount" type="fixed">
    <parent link="imu_link"/><child link="camera_link"/><origin xyz="0.05 0 0" rpy="0 0.2 0"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="lower"/><origin xyz="0 0 -0.5" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="tool_mount" type="fixed">
    <parent link="lower"/><child link="tool"/><origin xyz="0 0 -0.4" rpy="0 0 0"/>
  </joint>
  <joint name="tool_tip_frame" type="fixed">
    <parent link="tool"/><child link="tool_tip"/><origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
</robot>
