"""Golden vectors: numpy/scipy (and published models') truth for the C suites, written into build/gen."""
