range_type: [radial]
