"""The ADCS harness, one package by concern (pyproject.toml installs it editable into .venv):
run (a SIL run and its outputs), campaign (Monte Carlo on Dask), pil (the flight image in the
loop), uplink (orbit and TLE uplink), report (make report), bench (make bench), golden (numpy/
scipy generators of the C suites' truth), dev (the build's own checks and test runner)."""
