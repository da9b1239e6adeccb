urdf: joint_friction.urdf
ignore_joint_friction: true
