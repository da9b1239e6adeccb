name: talos_reduced_unrepaired
urdf: talos_reduced_pattern.urdf
floating_base: spatial
