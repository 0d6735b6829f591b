fx: [
