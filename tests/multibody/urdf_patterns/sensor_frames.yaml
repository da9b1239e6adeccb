urdf: sensor_frames.urdf
planar: true
actuated: [shoulder, elbow]
contacts:
  - {name: tip, link: tool_tip, point: [0, 0, 0]}
