,name: lacquey_fetch
r1_m: 0.055
