ransac:
  min_inliers: 2
