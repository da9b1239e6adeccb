name: iiwa14_pattern
urdf: iiwa14_pattern.urdf
actuated: [iiwa_joint_1, iiwa_joint_2, iiwa_joint_3, iiwa_joint_4, iiwa_joint_5, iiwa_joint_6, iiwa_joint_7]
