fx: .nan
fy: 1
cx: 0
cy: 0
