dataset:
  scale: 3
