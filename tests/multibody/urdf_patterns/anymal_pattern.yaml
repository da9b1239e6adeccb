name: anymal_pattern
urdf: anymal_pattern.urdf
floating_base: spatial
