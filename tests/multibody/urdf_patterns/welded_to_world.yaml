urdf: welded_to_world.urdf
planar: true
actuated: [shoulder]
