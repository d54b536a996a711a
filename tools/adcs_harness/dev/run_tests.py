#!/usr/bin/env python3
"""Run every test suite of the project and print one closing line "N passed, N failed".

Check suites report their counts through $ADCS_TEST_COUNTS (see tests/unit/check_main.c);
pytest through its JUnit XML; an extra command counts as one test unless it writes
"<run> <failed>" to $ADCS_TEST_COUNTS itself.  Exit status is non-zero on any failure.
"""
import argparse
import os
import subprocess
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path


def read_counts(path: Path):
    try:
        run, failed = path.read_text().split()[:2]
        return int(run), int(failed)
    except (OSError, ValueError):
        return None


def run_logged(name, cmd, logdir: Path, env_extra=None, shell=False):
    log = logdir / (name.replace("/", "_") + ".log")
    counts = logdir / (name.replace("/", "_") + ".counts")
    counts.unlink(missing_ok=True)
    env = dict(os.environ)
    env["ADCS_TEST_COUNTS"] = str(counts)
    env.update(env_extra or {})
    t0 = time.monotonic()
    with open(log, "w") as f:
        rc = subprocess.call(cmd, stdout=f, stderr=subprocess.STDOUT, env=env, shell=shell)
    return rc, read_counts(counts), log, time.monotonic() - t0


def tail(log: Path, n=40):
    lines = log.read_text(errors="replace").splitlines()
    return "\n".join("    " + line for line in lines[-n:])


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", default="build", help="build directory")
    ap.add_argument("--variants", nargs="*", default=["host"], help="build variants to run")
    ap.add_argument("--unit", nargs="*", default=[], help="unit test names (fw/test_x, ...)")
    ap.add_argument("--pytest", nargs="*", default=[], help="pytest paths")
    ap.add_argument("--extra", action="append", default=[], help="NAME=shell command")
    args = ap.parse_args()

    logdir = Path(args.build) / "test-logs"
    logdir.mkdir(parents=True, exist_ok=True)
    total_pass = total_fail = 0
    failures = []

    def account(label, rc, counts, log, dt):
        nonlocal total_pass, total_fail
        if counts is None:
            counts = (1, 0 if rc == 0 else 1)
        run, failed = counts
        if rc != 0 and failed == 0:  # crashed or exited badly after counting
            failed = max(1, failed)
            run = max(run, failed)
        total_pass += run - failed
        total_fail += failed
        status = "ok  " if failed == 0 else "FAIL"
        print(f"[{status}] {label:<40} {run - failed:4d} passed {failed:3d} failed  {dt:6.1f}s",
              flush=True)
        if failed:
            failures.append((label, log))

    for variant in args.variants:
        for name in args.unit:
            exe = Path(args.build) / variant / "tests" / name
            rc, counts, log, dt = run_logged(f"{variant}/{name}", [str(exe)], logdir)
            account(f"check {variant}/{name}", rc, counts, log, dt)

    for entry in args.extra:
        name, _, cmd = entry.partition("=")
        rc, counts, log, dt = run_logged(f"extra_{name}", cmd, logdir, shell=True)
        account(f"extra {name}", rc, counts, log, dt)

    if args.pytest:
        xml = logdir / "pytest.xml"
        xml.unlink(missing_ok=True)
        cmd = [sys.executable, "-m", "pytest", "-q", "-rs", f"--junitxml={xml}", *args.pytest]
        # under make test every binary is built first: a test skipped as "not built" is a
        # missing EXTRA_TEST_DEPS entry, failed by tests/py/conftest.py instead of skipped
        rc, _, log, dt = run_logged("pytest", cmd, logdir, env_extra={"ADCS_TESTS_BUILT": "1"})
        counts = None
        if xml.exists():
            root = ET.parse(xml).getroot()
            suites = [root] if root.tag == "testsuite" else list(root)
            tests = sum(int(s.get("tests", 0)) for s in suites)
            bad = sum(int(s.get("failures", 0)) + int(s.get("errors", 0)) for s in suites)
            skipped = sum(int(s.get("skipped", 0)) for s in suites)
            counts = (tests - skipped, bad)
            if skipped:
                print(f"       pytest skipped {skipped} (reasons in {log})")
        if rc == 5:  # pytest: no tests collected
            rc, counts = 0, (0, 0)
        account("pytest " + " ".join(args.pytest), rc, counts, log, dt)

    for label, log in failures:
        print(f"\n--- {label}: last lines of {log}")
        print(tail(log))
    print(f"{total_pass} passed, {total_fail} failed")
    return 1 if total_fail else 0


if __name__ == "__main__":
    sys.exit(main())
