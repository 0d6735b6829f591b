features:
  type: orb
  max_features: 500
consistency:
  bounds: exact
  min_tracked_steps: 10
matching: {ratio: 0.7, mutual_check: false}
