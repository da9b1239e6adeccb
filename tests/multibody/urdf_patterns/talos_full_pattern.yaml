name: talos_full_pattern
urdf: talos_full_pattern.urdf
floating_base: spatial
actuated: [torso_1_joint, arm_left_1_joint, gripper_left_joint, arm_right_1_joint, gripper_right_joint,
           leg_l_leg_hpy, leg_l_leg_kny, leg_l_leg_aky, leg_r_leg_hpy, leg_r_leg_kny, leg_r_leg_aky]
home: {gripper_left_joint: -0.5}
