name: atlas_fixed_pattern
urdf: atlas_fixed_pattern.urdf
floating_base: spatial
actuated: [back_bkz, l_leg_hpy, l_leg_kny, l_leg_aky, r_leg_hpy, r_leg_kny, r_leg_aky]
contacts:
  - {name: l_sole, link: l_foot_sensor, point: [0, 0, 0]}
