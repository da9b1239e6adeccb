urdf: zero_range_limit.urdf
