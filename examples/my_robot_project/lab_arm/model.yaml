# A robot that lives in the user's project, not in the suite's robots/.
name: lab_arm
urdf: lab_arm.urdf
floating_base: none
planar: true
actuated: [shoulder]
torque_limits: {shoulder: 5}
contacts:
  - {name: tip, link: arm, point: [0, 0, -0.6]}
