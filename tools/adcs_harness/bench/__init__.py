"""make bench: SIL transport, PIL and Monte Carlo throughput, printed as ratios from one run."""
