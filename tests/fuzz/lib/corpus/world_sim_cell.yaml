resolution_m: 0.02
workspace_min_W: [0.15, -0.45, -0.06]
workspace_max_W: [0.95, 0.45, 0.22]
max_range_m: 3.0
memory_cap_bytes: 67108864
unknown_policy: occupied_in_shadows
shadow_depth_m: 0.3
