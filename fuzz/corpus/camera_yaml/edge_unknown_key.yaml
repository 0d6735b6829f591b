fx: 500
fx: 600
focal: 3
