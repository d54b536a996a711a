"""The SIL runner's options for the report's controller-only runs (adcs_sil1 and
tools/adcs_harness/run/sil_run.py): --command-mode, --through-end, --slew-plan/--plan, --fw-stats, and their
bad-input errors.  Truth: the scenario text and the run's arithmetic (cycle k at k * cycle),
the plant's own record of the mode changes (run_stats.json, written by the plant side, not by
the ground segment), an equilibrium that law (7) must leave alone, and the geometry of the
commanded slew (axis and angle from the scenario file)."""
import json
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
from adcs_harness.report import report_calc as rc  # noqa: E402
import silutil as su  # noqa: E402

SIL1 = su.real_bin("adcs_sil1")
SCN = su.ROOT / "sim" / "scenarios"
pytestmark = pytest.mark.skipif(not SIL1.exists(), reason=f"not built: {SIL1}")


def sil1(*args, timeout=120):
    return subprocess.run([str(SIL1), *map(str, args)], capture_output=True, text=True,
                          timeout=timeout)


def variant(tmp_path, base, overrides):
    p = tmp_path / f"{base}_variant.scn"
    src = (SCN / f"{base}.scn").read_text()
    if "field.igrf_file" in src:
        overrides = {"field.igrf_file": str(su.ROOT / "sim" / "data" / "igrf14coeffs.txt"),
                     **overrides}
    p.write_text(rc.derive_scenario(src, overrides))
    return p


def csv(out):
    return np.genfromtxt(Path(out) / "sil.csv", delimiter=",", names=True)


@pytest.mark.parametrize("args,msg", [
    (["--command-mode", "1x:2"], "the time wants a number"),
    (["--command-mode", "nan:2"], "the time wants a number"),
    (["--command-mode", "-1:2"], "the time wants a number"),
    (["--command-mode", ":2"], "the time wants a number"),
    (["--command-mode", "2"], "wants T:MODE"),
    (["--command-mode", "1:9"], "the mode wants 0..4"),
    (["--command-mode", "1:stabilize"], "the mode wants 0..4"),
    (["--command-mode", "1:"], "the mode wants 0..4"),
    (["--command-mode"], "missing value"),
    (["--plan"], "missing value"),
    (["--command-mode", "1:2"] * 9, "at most 8"),
    # the options report_loop had, as the SIL runner spells them
    (["--duration-s", "nan"], "--duration-s wants a number"),
    (["--csv-every", "3x"], "--csv-every wants a number"),
    (["--bogus"], "unknown option"),
])
def test_sil1_ground_options_reject_bad_input(args, msg):
    r = sil1("--scenario", SCN / "paper000_fig2.scn", "--check", *args)
    # one message line first (the usage may follow), exit 2, nothing run
    assert r.returncode == 2 and msg in r.stderr.splitlines()[0], r.stderr


def test_sil1_missing_scenario_is_named():
    r = sil1("--scenario", "/nonexistent.scn", "--check", "--command-mode", "1:2")
    assert r.returncode == 2 and "/nonexistent.scn: cannot open" in r.stderr


def test_sil1_ground_options_need_the_firmware_app():
    exe = su.standin_bin("adcs_sil1")
    if not exe.exists():
        pytest.skip(f"not built: {exe}")
    r = subprocess.run([str(exe), "--scenario", str(su.ROOT / "tests" / "e2e" / "standin.scn"),
                        "--fw-stats", "/dev/null", "--check"], capture_output=True, text=True)
    assert r.returncode == 2 and "need the firmware app" in r.stderr


def test_sil1_unwritable_outputs_fail_with_exit_4(tmp_path):
    scn = variant(tmp_path, "paper001_slew", {"fw.mode.tt_t_s": "0 s", "fw.mode.auto": "0 -"})
    r = sil1("--scenario", scn, "--duration-s", 1, "--truth-attitude",
             "--plan", tmp_path / "nodir" / "plan.json")
    assert r.returncode == 4 and "cannot write the slew plan" in r.stderr
    r = sil1("--scenario", scn, "--duration-s", 1, "--fw-stats", tmp_path / "nodir" / "s.json")
    assert r.returncode == 4 and "cannot write" in r.stderr


def test_sil_run_ground_options_errors(tmp_path):
    run = [sys.executable, str(su.ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), "paper000_fig2", "--out",
           str(tmp_path / "o"), "--no-plots", "--quiet"]
    r = subprocess.run(run + ["--command-mode", "1:2"], capture_output=True, text=True)
    assert r.returncode == 2 and "need --single-process" in r.stderr
    r = subprocess.run(run + ["--single-process", "--command-mode", "1:PONT"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "options rejected" in r.stderr and "PONT" in r.stderr
    assert "Traceback" not in r.stderr


def test_command_mode_time_through_end_and_fw_stats(tmp_path):
    # autonomous modes off: the firmware stays in its boot mode until the ground command
    scn = variant(tmp_path, "paper000_fig2", {"fw.mode.auto": "0 -"})
    out = tmp_path / "o"
    out.mkdir()
    r = sil1("--scenario", scn, "--out", out, "--duration-s", 20, "--csv-every", 5,
             "--command-mode", "4.97:STABILIZE", "--through-end", "--fw-stats", out / "fw.json",
             "--no-sim-log")
    assert r.returncode == 0, r.stderr
    st = json.loads((out / "fw.json").read_text())
    plant = json.loads((out / "run_stats.json").read_text())
    # 20 s of 0.1 s cycles and the one at t = 20 s: 201 cycles, CSV rows at 0, 0.5 .. 20 s
    assert st["cycles"] == plant["cycles"] == 201
    assert sum(st["mode_cycles"].values()) == 201
    t = csv(out)["t_s"]
    assert len(t) == 41 and t[-1] == pytest.approx(20.0) and t[0] == 0.0
    # the command is sent at the first cycle at or after 4.97 s (t = 5.0 s) and taken there;
    # the plant saw the same change in the answers it applied
    ev = [e for e in st["mode_events"] if e["to"] == 2]
    assert len(ev) == 1 and ev[0]["t_s"] == pytest.approx(5.0)
    tr = [m for m in plant["mode_transitions"] if m["to"] == 2]
    assert len(tr) == 1 and tr[0]["t_s"] == pytest.approx(5.0)
    assert st["stabilize_cycles"] == st["mode_cycles"]["STABILIZE"] == 201 - 50
    assert st["mode"] == 2 and st["cmd_rejects"] == 0
    # without --through-end the run ends one cycle earlier (the SIL's convention)
    r = sil1("--scenario", scn, "--out", out, "--duration-s", 20, "--csv-every", 5,
             "--no-sim-log")
    assert r.returncode == 0 and len(csv(out)["t_s"]) == 40
    assert json.loads((out / "run_stats.json").read_text())["cycles"] == 200


def test_equilibrium_holds_under_truth_attitude_and_stabilize(tmp_path):
    # body on the orbital frame at rest relative to it: law (7) must command nothing and the
    # truth must stay put (isotropic J: no gravity-gradient torque)
    scn = variant(tmp_path, "paper000_fig2", {"init.euler_yzx": "0 0 0 rad",
                                              "init.omega_BO": "0 0 0 1/s",
                                              "fw.mode.auto": "0 -", "fw.orbit.j2": "0 -",
                                              "fw.att.ext_bias": "0 -"})
    out = tmp_path / "o"
    out.mkdir()
    r = sil1("--scenario", scn, "--out", out, "--truth-attitude", "--command-mode", "0.05:2",
             "--duration-s", 300, "--through-end", "--fw-stats", out / "fw.json", "--no-sim-log")
    assert r.returncode == 0, r.stderr
    st = json.loads((out / "fw.json").read_text())
    assert st["stabilize_cycles"] == 3000 and st["att_ext_used"] == 3001
    assert st["saturated_cycles"] == 0 and st["law_errors"] == 0
    d = csv(out)
    assert np.max(d["att_err_deg"]) < 1e-6
    assert np.max(np.abs([d[f"fw_dipole_{c}_Am2"] for c in "xyz"])) < 1e-6


def test_slew_plan_is_the_commanded_slew(tmp_path):
    src = (SCN / "paper001_slew.scn").read_text()
    axis = np.array([float(re.search(rf"^fw\.slew\.axis_{c}\s*=\s*(\S+)", src, re.M).group(1))
                     for c in "xyz"])
    angle = float(re.search(r"^fw\.slew\.angle_deg\s*=\s*(\S+)", src, re.M).group(1))
    scn = variant(tmp_path, "paper001_slew", {"fw.mode.tt_t_s": "0 s", "fw.mode.auto": "0 -"})
    out = tmp_path / "o"
    r = subprocess.run([sys.executable, str(su.ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), str(scn),
                        "--single-process", "--out", str(out), "--no-plots", "--quiet",
                        "--truth-attitude", "--duration-s", "2", "--slew-plan", "--fw-stats"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    plan = json.loads((out / "slew_plan.json").read_text())
    assert plan["status"] == 0
    # the body starts on the orbital frame at rest: the plan is the scenario's slew
    assert np.allclose(plan["e_B"], axis / np.linalg.norm(axis), atol=1e-4)
    assert plan["phi0"] == pytest.approx(math.radians(angle), abs=1e-4)
    assert np.linalg.norm(plan["beta_B"]) == pytest.approx(1.0, abs=1e-5)
    R = np.array(plan["r_xi"])
    assert np.allclose(R.T @ R, np.eye(3), atol=1e-5)
    st = json.loads((out / "fw_stats.json").read_text())
    assert st["plan_written"] == 1 and st["mode_cycles"]["SLEW"] > 0
