dataset:
  depth_scale: auto
  format: auto
