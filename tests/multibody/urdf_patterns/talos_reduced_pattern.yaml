name: talos_reduced_pattern
urdf: talos_reduced_pattern.urdf
floating_base: spatial
inertia_repair: balance
