"""FDIR end to end (issue 15 item 6): each fault flown in a short scenario (tests/e2e/fdir/),
checked for its detection (fault bit) within a time bound, the mode response and the
recovery, from sil.csv of the single-process SIL (simulated time only, no wall clock)."""
import csv
import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
SIL = ROOT / "build/host/sil/adcs_sil1"
SCN = ROOT / "tests/e2e/fdir"
SAFE, DETUMBLE, STABILIZE, SLEW, POINT = 0, 1, 2, 3, 4
F_GYRO_LOST, F_WHEELS_LOST, F_ACT = 1 << 1, 1 << 2, 1 << 3
F_WHEEL_RESP, F_MAG_NORM, F_TCU_LOST = 1 << 9, 1 << 10, 1 << 11


def fly(tmp_path, name, can=False):
    if not SIL.exists():
        subprocess.run(["make", "-s", str(SIL.relative_to(ROOT))], cwd=ROOT, check=True)
    out = tmp_path / name
    out.mkdir(parents=True, exist_ok=True)
    cmd = [str(SIL), "--scenario", str(SCN / f"{name}.scn"), "--out", str(out)]
    if can:
        cmd.insert(1, "--can")
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True, timeout=600)
    with open(out / "sil.csv") as f:
        return [(float(r["t_s"]), int(r["fw_mode"]), int(float(r["fw_faults"]))) for r in csv.DictReader(f)]


def first(rows, pred, after=0.0):
    return next((t for t, m, f in rows if t >= after and pred(m, f)), None)


def mode_at(rows, t_s):
    return next(m for t, m, f in rows if t >= t_s)


def test_gyro_stuck(tmp_path):
    rows = fly(tmp_path, "gyro_stuck")  # stuck 200-400 s in STABILIZE
    assert mode_at(rows, 199.0) == STABILIZE
    t = first(rows, lambda m, f: f & F_GYRO_LOST, 200.0)
    assert t is not None and t - 200.0 <= 30.1 + 5.0 + 0.2  # 300 repeats + sens.loss_s
    assert mode_at(rows, t) == DETUMBLE
    assert all(m == DETUMBLE for tt, m, f in rows if t <= tt < 400.0)  # no chatter
    t_ok = first(rows, lambda m, f: not f & F_GYRO_LOST, 400.0)
    assert t_ok is not None and t_ok - 400.0 <= 0.5
    t_st = first(rows, lambda m, f: m == STABILIZE, 400.0)
    assert t_st is not None and t_st - 400.0 <= 60.0 + 1.0  # rate-low dwell


@pytest.mark.parametrize("name,bit,bound", [("tach_stuck", F_WHEEL_RESP, 10.0),
                                            ("wheel_dead", F_WHEEL_RESP, 6.0),
                                            ("tach_dead", F_WHEELS_LOST, 5.0 + 0.2)])
def test_wheel_faults_in_slew(tmp_path, name, bit, bound):
    rows = fly(tmp_path, name)  # fault 75-135 s, slew from 70 s
    assert mode_at(rows, 74.0) == SLEW
    t = first(rows, lambda m, f: f & bit, 75.0)
    assert t is not None and t - 75.0 <= bound
    assert mode_at(rows, t) == STABILIZE  # attitude valid: wheels off, magnetic hold
    assert first(rows, lambda m, f: m in (SLEW, POINT), t) is None  # the slew is abandoned
    assert first(rows, lambda m, f: not f & (F_WHEEL_RESP | F_WHEELS_LOST), 135.0) is not None


def test_coil_open_can(tmp_path):
    rows = fly(tmp_path, "coil_open", can=True)  # coil x open from 30 s, DETUMBLE
    assert mode_at(rows, 29.0) == DETUMBLE
    t = first(rows, lambda m, f: f & F_ACT, 30.0)
    assert t is not None and t - 30.0 <= 3.0 + 2.0  # coil.fault_s + one magnetic period
    assert mode_at(rows, t) == SAFE
    assert all(m == SAFE and f & F_ACT for tt, m, f in rows if tt >= t)  # latched until ground
    # the coils off, paper000_fig2's noise-free gyro reads a torque-free spin bit for bit:
    # no torque acted, so its repeats are no frozen evidence (it was declared lost at ~65 s)
    assert first(rows, lambda m, f: f & F_GYRO_LOST) is None


def test_tcu_silent_and_reboot_can(tmp_path):
    rows = fly(tmp_path, "tcu_silent", can=True)  # silent 30-50 s; reboot at 100 s, 0.5 s
    t = first(rows, lambda m, f: f & F_TCU_LOST, 30.0)
    assert t is not None and t - 30.0 <= 0.3 + 1.0 + 1.0  # link timeout + tcu.loss_s
    assert mode_at(rows, t) == SAFE
    assert all(m == SAFE for tt, m, f in rows if t <= tt < 50.0)
    t_ok = first(rows, lambda m, f: not f & F_TCU_LOST, 50.0)
    assert t_ok is not None and t_ok - 50.0 <= 1.5
    t_dt = first(rows, lambda m, f: m == DETUMBLE, 50.0)
    assert t_dt is not None and t_dt - 50.0 <= 10.0 + 1.5  # safe hold
    # the 0.5 s reboot is shorter than tcu.loss_s: ridden through without SAFE
    assert first(rows, lambda m, f: m == SAFE or f & F_TCU_LOST, 95.0) is None


def test_mag_drift(tmp_path):
    rows = fly(tmp_path, "mag_drift")  # 35 nT/s from 120 s to 320 s, in POINT
    assert mode_at(rows, 119.0) == POINT
    assert first(rows, lambda m, f: f & F_MAG_NORM, 0.0) in (None,) or first(rows, lambda m, f: f & F_MAG_NORM) >= 120.0
    t = first(rows, lambda m, f: f & F_MAG_NORM, 120.0)
    # 2 uT of norm residual needs >= 57 s of drift at 35 nT/s (projection <= 1), + mag.norm_s
    assert t is not None and 120.0 + 57.0 + 30.0 <= t <= 120.0 + 200.0
    assert mode_at(rows, t) == DETUMBLE
    assert first(rows, lambda m, f: m != DETUMBLE, t) is None or first(rows, lambda m, f: m != DETUMBLE, t) > 320.0
    t_ok = first(rows, lambda m, f: not f & F_MAG_NORM, 320.0)
    assert t_ok is not None and t_ok - 320.0 <= 30.0 + 2.0
