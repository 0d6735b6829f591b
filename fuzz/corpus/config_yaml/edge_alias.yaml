a: &x {b: *x}
