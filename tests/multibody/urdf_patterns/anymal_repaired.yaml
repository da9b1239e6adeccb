name: anymal_repaired
urdf: anymal_pattern.urdf
floating_base: spatial
inertia_repair: balance
