# A model file as a new user writes it: the URDF and the base kind only.
urdf: dummy_root.urdf
floating_base: spatial
