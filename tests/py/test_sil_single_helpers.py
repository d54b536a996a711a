"""The single-process runner's two helper processes (sim/sil/sil_field_ahead.c: orbit/IGRF
knots computed ahead; sim/sil/sil_record.c: the CSV and sim-time log writer).  That their
outputs are byte-identical to the two-process run is test_sil_scenarios'
test_real_run_byte_identical_across_transports_and_seed_matters; here: that the knots really
come from the helper, that the writer's errors reach the exit status, that a killed run loop
loses nothing it handed over, and that no helper outlives its run."""
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
import silutil as su  # noqa: E402

SIL1 = su.real_bin("adcs_sil1")
DEFAULT = su.ROOT / "sim" / "scenarios" / "default.scn"
N_CSV_FIELDS = 67

pytestmark = pytest.mark.skipif(not SIL1.exists(), reason=f"{SIL1} not built")


def sil1(*args, **kw):
    return subprocess.run([str(SIL1), *map(str, args)], capture_output=True, text=True,
                          timeout=120, **kw)


def helpers_of(tag):
    """PIDs of processes whose command line names tag (a forked helper keeps its parent's)."""
    r = subprocess.run(["pgrep", "-f", str(tag)], capture_output=True, text=True)
    return [int(p) for p in r.stdout.split()]


def test_knots_come_from_the_helper_and_no_helper_outlives_the_run(tmp_path):
    r = sil1("--scenario", DEFAULT, "--out", tmp_path, "--duration-s", 600, "--progress")
    assert r.returncode == 0, r.stderr
    m = re.search(r"computed ahead by the helper process: (\d+), by the plant itself: (\d+)",
                  r.stderr)
    assert m, r.stderr
    ahead, own = int(m.group(1)), int(m.group(2))
    assert ahead + own == 6001  # one knot per 0.1 s cycle, both ends
    assert ahead > 0
    assert helpers_of(tmp_path) == []


def test_writer_failure_is_an_io_error_with_a_message(tmp_path):
    (tmp_path / "sil.csv").symlink_to("/dev/full")  # every write fails: ENOSPC
    r = sil1("--scenario", DEFAULT, "--out", tmp_path, "--duration-s", 200)
    assert r.returncode == 4, r.stderr  # SIL_EXIT_IO
    assert "writing the outputs" in r.stderr and "failed" in r.stderr
    assert '"status": 4' in (tmp_path / "run_stats.json").read_text()
    # the other file was still written in full
    assert (tmp_path / "sil_sim.lcmlog").stat().st_size > 100000


def test_killed_run_loop_keeps_every_row_it_handed_over(tmp_path):
    p = subprocess.Popen([SIL1, "--scenario", DEFAULT, "--out", tmp_path],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    csv = tmp_path / "sil.csv"
    t0 = time.monotonic()
    while (not csv.exists() or csv.stat().st_size < 200000) and time.monotonic() - t0 < 30:
        time.sleep(0.02)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=10)
    t0 = time.monotonic()
    while helpers_of(tmp_path) and time.monotonic() - t0 < 20:
        time.sleep(0.05)  # the writer drains the ring, then exits
    assert helpers_of(tmp_path) == []
    text = csv.read_text()
    assert text.endswith("\n")  # whole rows only
    rows = text.splitlines()[1:]
    assert len(rows) > 100
    seqs = [int(r.split(",")[1]) for r in rows]
    assert all(len(r.split(",")) == N_CSV_FIELDS for r in rows)
    assert seqs == list(range(0, 10 * len(rows), 10))  # nothing lost in between


def test_no_helpers_same_bytes_on_one_core(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    ra = sil1("--scenario", DEFAULT, "--out", a, "--duration-s", 300, "--progress")
    rb = sil1("--scenario", DEFAULT, "--out", b, "--duration-s", 300, "--progress",
              "--no-helpers")
    assert ra.returncode == 0 and rb.returncode == 0, ra.stderr + rb.stderr
    assert "no helper processes (--no-helpers)" in rb.stderr
    assert "computed ahead by the helper process" in ra.stderr
    for f in ("sil.csv", "sil_sim.lcmlog"):
        assert (a / f).read_bytes() == (b / f).read_bytes(), f
