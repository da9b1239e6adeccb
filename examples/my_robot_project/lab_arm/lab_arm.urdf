<?xml version="1.0"?>
<!-- The lab's own robot: a 0.5 kg arm of length 0.6 m (bob at the tip),
     hinged about the world y axis at the origin; q = 0 hangs down. -->
<robot name="lab_arm">
  <link name="base"/>
  <link name="arm">
    <inertial>
      <origin xyz="0 0 -0.6" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <joint name="shoulder" type="continuous">
    <parent link="base"/>
    <child link="arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
</robot>
