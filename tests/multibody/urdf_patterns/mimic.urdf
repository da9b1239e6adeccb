<?xml version="1.0"?>
<!-- Pattern: a parallel gripper whose second finger mimics the first. -->
<robot name="mimic">
  <link name="palm"/>
  <link name="finger_a">
    <inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <link name="finger_b">
    <inertial><mass value="0.1"/><inertia ixx="1e-4" ixy="0" ixz="0" iyy="1e-4" iyz="0" izz="1e-4"/></inertial>
  </link>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="palm"/><child link="finger_a"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
  </joint>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="palm"/><child link="finger_b"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.1"/>
    <mimic joint="finger_a_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
