"""adcs_sil1 --transport direct (issue 17 item 7): the plant loop hands each sample to the
firmware link itself, no message bus; the same records in the same order as the memq run,
so sil.csv and sil_sim.lcmlog are byte for byte the memq run's (memq's own equality to the
two-process run: test_sil_scenarios)."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
import silutil as su  # noqa: E402

SIL1 = su.real_bin("adcs_sil1")
SCN = su.ROOT / "sim" / "scenarios"

pytestmark = pytest.mark.skipif(not SIL1.exists(), reason=f"{SIL1} not built")


def sil1(*args):
    return subprocess.run([str(SIL1), *map(str, args)], capture_output=True, text=True,
                          timeout=300)


@pytest.mark.parametrize("extra", [
    ("--scenario", SCN / "default.scn", "--duration-s", 900),
    # the slew (mode events, plan), a thinned sim log, odd telemetry, a ground command,
    # no helper processes
    ("--scenario", SCN / "paper001_slew.scn", "--sim-log-every", 3, "--tlm-every", 7,
     "--command-mode", "150:SAFE", "--through-end", "--no-helpers"),
], ids=["default_900s", "slew_options"])
def test_direct_byte_identical_to_memq(tmp_path, extra):
    outs = {}
    for tr in ("memq", "direct"):
        out = tmp_path / tr
        out.mkdir()
        r = sil1("--transport", tr, "--out", out, *extra)
        assert r.returncode == 0, r.stderr
        outs[tr] = out
        assert json.loads((out / "run_stats.json").read_text())["transport"] == tr
    for name in ("sil.csv", "sil_sim.lcmlog"):
        a, b = ((outs[t] / name).read_bytes() for t in ("memq", "direct"))
        assert len(a) > 1000
        assert a == b, f"{name}: direct differs from memq"


def test_direct_refuses_can_and_unknown_transports(tmp_path):
    r = sil1("--transport", "direct", "--can", "--scenario", SCN / "default.scn", "--out",
             tmp_path)
    assert r.returncode == 2 and "--can needs the memq transport" in r.stderr
    r = sil1("--transport", "udpm", "--scenario", SCN / "default.scn", "--check")
    assert r.returncode == 2 and "--transport wants memq or direct" in r.stderr


def test_runner_direct_equals_memq_and_refuses_what_it_cannot_do(tmp_path):
    """tools/adcs_harness/run/sil_run.py --direct (tools/adcs_harness/run/longrun.py's transport): the memq run's outputs, the
    transport named in summary.json; with --can or two processes a one-line refusal."""
    outs = {}
    for name, extra in (("memq", []), ("direct", ["--direct"])):
        r = su.sil_run("--single-process", *extra, "--out", tmp_path / name, "--duration-s",
                       600, "--no-plots", "default")
        assert r.returncode == 0, r.stderr
        outs[name] = tmp_path / name
    for f in ("sil.csv", "sil_sim.lcmlog"):
        assert (outs["direct"] / f).read_bytes() == (outs["memq"] / f).read_bytes(), f
    assert json.loads((outs["direct"] / "summary.json").read_text())["transport"] == "direct"
    for bad in (["--direct", "--single-process", "--can"], ["--direct"]):
        r = su.sil_run(*bad, "--out", tmp_path / "bad", "--duration-s", 10, "default")
        assert r.returncode == 2 and "--direct needs --single-process" in r.stderr, r.stderr
        assert "Traceback" not in r.stderr
