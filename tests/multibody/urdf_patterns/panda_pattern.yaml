name: panda_pattern
urdf: panda_pattern.urdf
actuated: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7,
           panda_finger_joint1]
home: {panda_joint4: -1.5, panda_joint6: 1.5, panda_finger_joint1: 0.02}
