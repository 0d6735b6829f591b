dataset:
  ? [format]
  : tum
