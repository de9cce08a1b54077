"""Pure, vectorised physics: SI floats or numpy arrays in, SI out, no I/O."""
