# Simple pendulum about the y axis (planar, x-z plane). Known answers:
# H = m l^2 + I_yy, gravity torque = m g l sin(q).
name: pendulum
urdf: pendulum.urdf
floating_base: none
planar: true
actuated: [pivot]
torque_limits: {pivot: 20}
contacts:
  - {name: bob, link: arm, point: [0, 0, -1]}
