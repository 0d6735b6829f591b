{fx: 1, fy: 1, cx: 0, cy: 0, width: 2, height: 2}
