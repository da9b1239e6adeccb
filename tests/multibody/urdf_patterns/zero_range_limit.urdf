<?xml version="1.0"?>
<!-- Pattern: a revolute joint locked by a [0, 0] limit (as some exporters
     write a joint that should be fixed). -->
<robot name="zero_range_limit">
  <link name="base"/>
  <link name="arm">
    <inertial><origin xyz="0 0 -0.5"/><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="hand">
    <inertial><origin xyz="0 0 -0.1"/><mass value="0.3"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><axis xyz="0 1 0"/>
    <limit effort="10" velocity="5"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="arm"/><child link="hand"/><origin xyz="0 0 -1"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0" effort="10" velocity="5"/>
  </joint>
</robot>
