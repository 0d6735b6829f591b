depth_scale: 5000
