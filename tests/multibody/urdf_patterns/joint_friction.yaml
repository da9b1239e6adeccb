urdf: joint_friction.urdf
