features: 3
