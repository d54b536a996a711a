"""Monte Carlo campaigns: the .mc format and its dispersions, the Dask runner, its workers and
report."""
