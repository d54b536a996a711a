"""Shared pytest setup: the repository root and the build directory the tests use."""
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
# Tests find built binaries here; `make BUILD=...` passes its build dir through ADCS_BUILD.
BUILD = Path(os.environ.get("ADCS_BUILD", ROOT / "build"))
for p in (ROOT, ROOT / "hil"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))


import pytest  # noqa: E402


@pytest.hookimpl(hookwrapper=True)
def pytest_runtest_makereport(item, call):
    """Under make test (ADCS_TESTS_BUILT=1, tools/adcs_harness/dev/run_tests.py) every binary the tests use has
    been built: a skip because one is "not built" would hide a test that never ran (seen: the
    SGP4 and Sun oracles skipped in every clean clone).  It fails instead, naming the fix."""
    outcome = yield
    rep = outcome.get_result()
    if rep.skipped and os.environ.get("ADCS_TESTS_BUILT") == "1" and \
            "not built" in str(rep.longrepr):
        rep.outcome = "failed"
        rep.longrepr = (f"{rep.longrepr}\nunder make test this is a failure: the binary must "
                        "be a prerequisite of the tests (EXTRA_TEST_DEPS in its mk/ fragment)")
