width: 1.5
