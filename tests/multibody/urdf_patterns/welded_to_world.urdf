<?xml version="1.0"?>
<!-- Pattern: a fixed-base arm on a heavy pedestal welded to the world (the
     root link and a fixed child carry mass). That mass never moves, but it
     is part of the robot's total mass and (constant) potential energy. -->
<robot name="welded_to_world">
  <link name="world_anchor"/>
  <link name="pedestal">
    <inertial><origin xyz="0 0 0.4"/><mass value="20"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="0.5"/></inertial>
  </link>
  <link name="arm">
    <inertial><origin xyz="0.25 0 0"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.05"/></inertial>
  </link>
  <joint name="bolt" type="fixed">
    <parent link="world_anchor"/><child link="pedestal"/><origin xyz="0.5 0 0"/>
  </joint>
  <joint name="shoulder" type="revolute">
    <parent link="pedestal"/><child link="arm"/><origin xyz="0 0 0.8"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="50" velocity="5"/>
  </joint>
</robot>
