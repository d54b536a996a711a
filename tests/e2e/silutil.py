"""Helpers for the SIL end-to-end tests (tests/py/test_sil_*.py)."""
import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("ADCS_BUILD", ROOT / "build"))
PY = sys.executable
RUNNER = ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"
STANDIN_SCN = ROOT / "tests" / "e2e" / "standin.scn"
NETNS = ("ip link set lo up; ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo; ")

sys.path.insert(0, str(BUILD / "gen" / "lcm" / "py"))


def standin_bin(name):
    return BUILD / "host" / "sil-standin" / name


def real_bin(name):
    return BUILD / "host" / "sil" / name


def sil_run(*args, timeout=300):
    """Runs tools/adcs_harness/run/sil_run.py; returns CompletedProcess (stdout/stderr text)."""
    cmd = [PY, str(RUNNER), "--build", str(BUILD), "--quiet", *map(str, args)]
    return subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)


def in_netns(script, timeout=120):
    """Runs a bash script inside a fresh private network namespace."""
    return subprocess.run(["unshare", "-n", "bash", "-c", NETNS + script],
                          capture_output=True, text=True, timeout=timeout)


def read_log(path):
    """[(timestamp, channel, decoded message)] of an LCM log file, decoded with the
    lcm-gen Python types."""
    import lcm
    import adcs
    types = {"ADCS_SENSORS": adcs.sensor_sample_t, "ADCS_CYCLE": adcs.cycle_output_t,
             "ADCS_TRUTH": adcs.truth_t, "ADCS_EVENT": adcs.event_t,
             "ADCS_TLM": adcs.telemetry_t}
    out = []
    for ev in lcm.EventLog(str(path), "r"):
        t = types.get(ev.channel)
        out.append((ev.timestamp, ev.channel, t.decode(ev.data) if t else ev.data))
    return out


def summary(out):
    return json.loads((Path(out) / "summary.json").read_text())


def stats(out):
    return json.loads((Path(out) / "run_stats.json").read_text())
