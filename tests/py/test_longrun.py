"""tools/adcs_harness/run/longrun.py: the orbit-by-orbit split of the attitude error against a hand-built series,
and the tool end to end on a short run (its outputs, its one-line errors)."""
import json
import math
import subprocess
import sys

import numpy as np
import pytest
from conftest import BUILD, ROOT
from adcs_harness.run import longrun  # noqa: E402

TOOL = ROOT / "tools" / "adcs_harness" / "run" / "longrun.py"


def test_per_orbit_split_against_a_built_series(tmp_path):
    P, dt = 5700.0, 10.0
    t = np.arange(0.0, 3.5 * P, dt)
    u = np.mod(0.3 + 2 * math.pi * t / P, 2 * math.pi)  # starts mid-turn, wraps each orbit
    att = 1.0 + np.floor(t / P)                           # orbit k (from 0) holds k + 1 ...
    att[int(1.5 * P / dt)] = 50.0                         # ... and one spike in orbit 1
    f = tmp_path / "sil.csv"
    f.write_text("t_s,u_rad,att_err_deg\n" + "".join(
        f"{float(a)!r},{float(b)!r},{float(c)!r}\n" for a, b, c in zip(t, u, att)))
    orbits = longrun.per_orbit(f)
    assert [o["orbit"] for o in orbits] == [0, 1, 2]      # the half orbit at the end: left out
    assert [o["max_deg"] for o in orbits] == [1.0, 50.0, 3.0]
    assert orbits[0]["t_start_s"] == 0.0 and orbits[1]["t_start_s"] == pytest.approx(P, abs=dt)
    assert orbits[2]["mean_deg"] == pytest.approx(3.0)


@pytest.mark.skipif(not (BUILD / "host/sil/adcs_sil1").exists(), reason="adcs_sil1 not built")
def test_tool_on_two_orbits(tmp_path):
    r = subprocess.run([sys.executable, str(TOOL), "default_7d", "--duration-s", "17500",
                        "--out", str(tmp_path / "o"), "--build", str(BUILD)],
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    res = json.loads((tmp_path / "o" / "longrun.json").read_text())
    assert res["orbits"] == 3 and res["sim_time_s"] == pytest.approx(17500, abs=1)
    assert (tmp_path / "o" / "error_per_orbit.png").stat().st_size > 1000
    assert not (tmp_path / "o" / "sil_sim.lcmlog").exists()  # long runs: no sim log
    # the per-orbit worst against the CSV itself
    from adcs_harness.run import sil_run
    c = sil_run.load_csv(tmp_path / "o" / "sil.csv")
    assert max(o["max_deg"] for o in res["per_orbit"]) <= c["att_err_deg"].max()
    assert res["per_orbit"][0]["max_deg"] == pytest.approx(
        c["att_err_deg"][c["t_s"] < res["per_orbit"][1]["t_start_s"]].max())
    assert [o["orbit"] for o in res["per_orbit"]] == [0, 1, 2]


def test_errors_are_one_line(tmp_path):
    r = subprocess.run([sys.executable, str(TOOL), "no_such_scenario", "--out",
                        str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines()[-1].startswith("[longrun] error: the run failed")
    r = subprocess.run([sys.executable, str(TOOL), "--csv-every", "0"], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 2 and "--csv-every" in r.stderr
