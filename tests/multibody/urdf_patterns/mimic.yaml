urdf: mimic.urdf
