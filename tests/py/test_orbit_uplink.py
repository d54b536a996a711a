"""The firmware's orbit uplink fitted to the truth (tools/adcs_harness/uplink/orbit_uplink.py) and the on-board orbit
error after one uplink (tools/c/orbit_error.c, the flown float est_orbit / est_field / est_sun
against the plant), issue 16 item 3.

Independent truths: the truth orbit is orbit_dump's (the plant's propagator, itself tested
against scipy and brahe in test_orbit_cowell.py); the firmware model is re-implemented in
double in orbit_uplink.fw_propagate from est_orbit.c's equations; the field is ppigrf's
IGRF-14 (degree 13) at both positions; the Earth rotation and the sun's frame offset
(GMST - ERA) are tle_uplink's formulas.
"""
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
from adcs_harness.uplink import orbit_uplink as ou  # noqa: E402
from adcs_harness.uplink import tle_uplink as tu  # noqa: E402

SCN = ROOT / "sim" / "scenarios"
ORBIT_ERROR = ROOT / "build" / "host" / "tools" / "orbit_error"
TOOL = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "uplink" / "orbit_uplink.py")]
pytestmark = pytest.mark.skipif(not ou.ORBIT_DUMP.exists() or not ORBIT_ERROR.exists(),
                                reason="orbit_dump / orbit_error not built")


def scn_lines(path: Path) -> dict:
    """The scenario's keys after its includes (later lines override): key -> value text."""
    out = {}
    for ln in path.read_text().splitlines():
        ln = ln.split("#", 1)[0].strip()
        if "=" not in ln:
            continue
        k, v = (s.strip() for s in ln.split("=", 1))
        if k == "include":
            out.update(scn_lines(path.parent / v))
        else:
            out[k] = v
    return out


def fw_orbit(keys: dict) -> dict:
    return {k[len("fw.orbit."):]: float(v.split()[0]) for k, v in keys.items()
            if k.startswith("fw.orbit.")}


ORBITING = [p for p in sorted(SCN.glob("*.scn"))
            if scn_lines(p).get("stand.enabled") != "true"]


@pytest.mark.parametrize("path", ORBITING, ids=lambda p: p.stem)
def test_shipped_scenario_uplink_is_the_fit_of_its_truth(path):
    """Every orbiting scenario carries fw.orbit.* lines (one uplink per truth: no firmware
    default silently standing in for the orbit), and, unless they come from its TLE
    (test_tle_uplink checks those), they are what orbit_uplink fits to its truth now."""
    keys = scn_lines(path)
    have = fw_orbit(keys)
    assert set(have) == set(tu.param_rows()), f"{path.name}: fw.orbit.* lines incomplete"
    if "orbit.tle" in keys or "orbit.tle_file" in keys:
        return
    want, _, rms = ou.uplink(path, j2=bool(have["j2"]))
    tol = {"sma_m": 0.05, "ecc": 1e-9, "epoch_jd_frac": 0.0}
    for k, v in want.items():
        t = tol.get(k, 1e-6)  # degrees, and exact for the integers
        d = abs(have[k] - v)
        if k.endswith("_deg"):
            d = abs((d + 180.0) % 360.0 - 180.0)
        assert d <= t + 1e-9 * abs(v), f"{path.name}: fw.orbit.{k} = {have[k]}, fit gives {v}"
    # the residual is the model's missing short-period terms (J2: ~5 km), 0 for two-body
    if keys.get("orbit.model") == "cowell":
        assert 3e3 < rms < 7e3
    else:
        assert rms < 1.0


def test_fit_recovers_two_body_elements(tmp_path):
    """A Kepler truth with e, argp, M0 set: the J2-free fit gives its elements back."""
    s = tmp_path / "k.scn"
    s.write_text("include = " + str(SCN / "paper000_fig2.scn") + "\norbit.eccentricity = 0.01 -\n"
                 "orbit.arg_perigee = 30 deg\norbit.mean_anomaly = 100 deg\n"
                 "orbit.raan = 20 deg\norbit.inclination = 60 deg\n")
    p, el, rms = ou.uplink(s, j2=False)
    assert rms < 0.01
    assert abs(p["sma_m"] - 6921e3) < 1e-3 and abs(p["ecc"] - 0.01) < 1e-10
    for k, v in (("inc_deg", 60), ("raan_deg", 20), ("argp_deg", 30), ("ma0_deg", 100)):
        assert abs(p[k] - v) < 1e-7, k


def test_cli_errors_are_one_line():
    p = subprocess.run(TOOL + ["nope.scn"], capture_output=True, text=True)
    assert p.returncode == 1 and p.stderr.startswith("orbit_uplink: ") and "Traceback" not in p.stderr
    p = subprocess.run(TOOL + [str(SCN / "default.scn"), "--span-orbits", "0"],
                       capture_output=True, text=True)
    assert p.returncode == 2 and "--span-orbits" in p.stderr


def run_orbit_error(scn: Path, days=7, step_h=24) -> dict:
    p = subprocess.run([str(ORBIT_ERROR), str(scn), str(days), str(step_h)], capture_output=True,
                       text=True, check=True)
    lines = p.stdout.splitlines()
    cols = lines[0].split()
    rows = np.array([[float(x) for x in ln.split()] for ln in lines[1:]])
    return {c: rows[:, k] for k, c in enumerate(cols)}


def ecef_field_dir(r_N: np.ndarray, jd: float) -> np.ndarray:
    """IGRF-14 (ppigrf, degree 13) field direction in N at r_N [m] and Julian date jd."""
    import datetime

    import ppigrf
    th = tu.era(jd)
    c, s = math.cos(th), math.sin(th)
    x, y, z = c * r_N[0] + s * r_N[1], -s * r_N[0] + c * r_N[1], r_N[2]
    r = math.sqrt(x * x + y * y + z * z)
    colat, lon = math.acos(z / r), math.atan2(y, x)
    date = datetime.datetime(2000, 1, 1, 12) + datetime.timedelta(days=jd - 2451545.0)
    br, bt, bp = (float(np.ravel(b)[0]) for b in
                  ppigrf.igrf_gc(r / 1e3, math.degrees(colat), math.degrees(lon), date))
    st, ct, sl, cl = math.sin(colat), math.cos(colat), math.sin(lon), math.cos(lon)
    b_e = np.array([br * st * cl + bt * ct * cl - bp * sl, br * st * sl + bt * ct * sl + bp * cl,
                    br * ct - bt * st])
    b_n = np.array([c * b_e[0] - s * b_e[1], s * b_e[0] + c * b_e[1], b_e[2]])
    return b_n / np.linalg.norm(b_n)


def test_orbit_error_table_against_an_independent_computation():
    """default: the tool's errors at 1, 3, 7 days are the numpy model's against orbit_dump's
    truth (position within 1 % + 0.3 km: the on-board float), the field angle ppigrf's between
    the two positions (within 0.3 deg: the on-board field stops at degree 8), the sun's within
    the almanac's 0.01 deg of the plant's apparent Sun; and every error grows from 1 to 3 to
    7 days."""
    scn = SCN / "default.scn"
    tab = run_orbit_error(scn)
    fw = fw_orbit(scn_lines(scn))
    el = {"a_m": fw["sma_m"], "e": fw["ecc"], "i": math.radians(fw["inc_deg"]),
          "raan": math.radians(fw["raan_deg"]), "argp": math.radians(fw["argp_deg"]),
          "m0": math.radians(fw["ma0_deg"]), "j2": bool(fw["j2"])}
    epoch_jd, t, r, v = ou.truth_samples(scn, 7 * 86400.0, 86400.0)
    rf = ou.fw_propagate(el, t)
    for day in (1, 3, 7):
        k = int(np.flatnonzero(np.isclose(tab["t_h"], 24.0 * day))[0])
        d = rf[day] - r[day]
        rh = r[day] / np.linalg.norm(r[day])
        hh = np.cross(r[day], v[day])
        hh /= np.linalg.norm(hh)
        comp = {"pos_km": np.linalg.norm(d), "along_km": d @ np.cross(hh, rh),
                "cross_km": d @ hh, "radial_km": d @ rh}
        for c, want in comp.items():
            assert abs(tab[c][k] - want / 1e3) < 0.01 * abs(want / 1e3) + 0.3, (day, c)
        # the float propagator against the double one: 39 m at 7 days, nearly all of it the
        # uplinked parameters' rounding to float (a to 0.5 m); the arithmetic adds ~1.5 m
        fw_c = np.array([tab[c][k] for c in ("fw_x_m", "fw_y_m", "fw_z_m")])
        assert np.linalg.norm(fw_c - rf[day]) < 100.0, day
        jd = epoch_jd + day
        ang = math.degrees(math.acos(np.clip(ecef_field_dir(r[day], jd) @
                                             ecef_field_dir(rf[day], jd), -1, 1)))
        assert abs(tab["field_deg"][k] - ang) < 0.3, (day, tab["field_deg"][k], ang)
        # est_sun (the almanac, turned into N by GMST - ERA) against the plant's apparent Sun:
        # within the almanac's accuracy (0.01 deg; both ends checked against DE421 in
        # test_sun_oracle.py) -- before est_sun was in N it was 0.31 deg off here
        assert 0.0 < tab["sun_deg"][k] < 0.011, (day, tab["sun_deg"][k])
    at = {d: int(np.flatnonzero(np.isclose(tab["t_h"], 24.0 * d))[0]) for d in (1, 3, 7)}
    for c in ("pos_km", "field_max_orbit_deg"):
        assert tab[c][at[1]] < tab[c][at[3]] < tab[c][at[7]], c
    assert tab["pos_km"][at[7]] > 50.0  # drag: the on-board model has none


def test_orbit_error_refuses_what_it_cannot_measure():
    for scn in ("stand.scn", "paper000_fig2.scn"):
        p = subprocess.run([str(ORBIT_ERROR), str(SCN / scn)], capture_output=True, text=True)
        assert p.returncode == 2 and re.match(r"orbit_error: .*IGRF", p.stderr), p.stderr
