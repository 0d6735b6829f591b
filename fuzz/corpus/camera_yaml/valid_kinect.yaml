# the 7-Scenes sample
width: 640
height: 480
fx: 585.0
fy: 585.0
cx: 320.0
cy: 240.0
k1: 0.0
k2: 0.0
p1: 0.0
p2: 0.0
k3: 0.0
depth_scale: 1000.0
range_type: z
