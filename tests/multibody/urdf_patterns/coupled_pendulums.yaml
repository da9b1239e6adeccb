name: coupled_pendulums
urdf: coupled_pendulums.urdf
actuated: [joint_a]
home: {joint_a: 0.3}
