dataset:
  format: tum
  depth_scale: 1000
