dataset: {format: [tum]}
