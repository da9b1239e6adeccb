<?xml version="1.0"?>
<!-- Pattern: a double pendulum whose elbow mimics its shoulder (q_elbow = -0.5 q_shoulder + 0.2):
     a mimic row on a system whose H depends on q (the term-Hessian checks of tests/dircon). -->
<robot name="mimic_double_pendulum">
  <link name="frame"/>
  <link name="upper">
    <inertial><origin xyz="0 0 -0.4"/><mass value="1.5"/><inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="lower">
    <inertial><origin xyz="0 0 -0.25"/><mass value="0.8"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="frame"/><child link="upper"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="lower"/><origin xyz="0 0 -0.8"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
    <mimic joint="shoulder" multiplier="-0.5" offset="0.2"/>
  </joint>
</robot>
