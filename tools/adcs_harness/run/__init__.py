"""A SIL run and its outputs: the runner, sil.csv reading, plots, per-orbit error, the stand's
figures, the I/O contract's Python view and the long single-process run."""
