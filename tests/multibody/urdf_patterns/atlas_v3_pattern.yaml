name: atlas_v3_pattern
urdf: atlas_v3_pattern.urdf
floating_base: spatial
actuated: [back_bkz, neck_ry, hokuyo_joint, l_leg_hpy, l_leg_kny, l_leg_aky, r_leg_hpy, r_leg_kny, r_leg_aky]
contacts:
  - {name: l_heel, link: l_foot, point: [-0.08, 0, -0.08]}
  - {name: r_heel, link: r_foot, point: [-0.08, 0, -0.08]}
