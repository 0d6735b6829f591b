features:
  type: surf
