fx: 220.9
fy: 221.3
cx: 87.5
cy: 71.5
k1: -0.84
range_type: radial
