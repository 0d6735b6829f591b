fx: -1
fy: 1
cx: 0
cy: 0
