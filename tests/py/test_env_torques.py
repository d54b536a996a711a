"""SRP and drag in a whole plant run (tests/e2e/env_torques.scn: the default run with the
precise Sun, the conical shadow, SRP and drag on, one orbit): the largest torques it reports
in run_stats.json lie in the range computed by hand from its plates, and the shipped default
reports none.

The body is a 1 m cube (faces A = 1 m^2, c_spec 0.1, c_diff 0.2) whose centre is c = 0.1 m
along body y from the centre of mass.  For a cube each lit face's own torque about the cube
centre sums to zero (the normal parts act along the faces' axes, the parts along the light
or the flow add to s x s = 0), so tau = c x F_total:
  SRP:  |F| = P A [(1 - c_spec) sum cos + 2 sum (c_spec cos^2 + c_diff cos / 3)], between
        1 + c_spec + 2 c_diff / 3 = 1.233 (Sun along a face normal) and 1.990 (along a
        diagonal) times P A, P = 4.56e-6 N/m^2 (1 AU / r)^2, r = 0.9833 AU in January;
        |tau| <= |c| 1.990 P A = 9.38e-7 N m, and once the body holds the orbital frame
        (y radial) the Sun 10 deg off the orbit plane comes perpendicular to y each orbit:
        the maximum is at least ~|c| 1.233 P A = 5.8e-7 N m (bound taken at 0.4 x 9.38e-7).
  Drag: rho at the height above the WGS-84 ellipsoid, which on this polar orbit of radius
        6921 km +- 15 km (the J2 swing of the Cowell truth's radius) runs from 527.9 km
        (equator) to 579.2 km (pole): 6.967e-13 exp(-(h - 500 km) / 63.822 km)
        (Vallado table 8-4),
        |v_rel| between v - 0 and sqrt(v^2 + (omega_E a)^2) = 7589..7606 m/s (polar orbit),
        |F| = 1/2 rho C_d A |v|^2 sum cos, sum cos between 1 and sqrt 3; the stabilized body
        flies x along the flow, perpendicular to c, so the maximum lies between
        |c| q C_d A (0.9 for the flow's 3.8 deg tilt) and |c| sqrt(3) q C_d A."""
import json
import math
import subprocess

import pytest

from conftest import BUILD, ROOT

SIL = BUILD / "host" / "sil" / "adcs_sil1"
pytestmark = pytest.mark.skipif(not SIL.exists(), reason=f"not built: {SIL}")

AU_OVER_R_JAN = 1.0 / 0.9833
P = 4.56e-6 * AU_OVER_R_JAN**2
A, C, SPEC, DIFF, CD = 1.0, 0.1, 0.1, 0.2, 2.2
MU, A_ORB, OMEGA_E = 3.986004418e14, 6371.0e3 + 550.0e3, 7.2921150e-5


def run(scn, out):
    p = subprocess.run([str(SIL), "--scenario", str(scn), "--out", str(out)], capture_output=True,
                       text=True, timeout=300, cwd=ROOT)
    assert p.returncode == 0, p.stderr[-2000:]
    return json.loads((out / "run_stats.json").read_text())


def test_env_torques_in_hand_range(tmp_path):
    st = run(ROOT / "tests/e2e/env_torques.scn", tmp_path)
    srp_hi = C * P * A * 1.990
    srp_lo = 0.4 * srp_hi
    r_eq, f = 6378.137e3, 1.0 / 298.257223563
    # the truth is a Cowell orbit started circular (osculating) at 6921 km: J2 makes the
    # radius swing by some km (J2 R^2 / a ~ 6.3 km); the heights are taken 15 km either way
    dr = 15e3
    h_eq, h_pole = A_ORB - dr - r_eq, A_ORB + dr - r_eq * (1.0 - f)
    rho_hi, rho_lo = (6.967e-13 * math.exp(-(h - 500e3) / 63.822e3) for h in (h_eq, h_pole))
    v = math.sqrt(MU / A_ORB)
    q_lo, q_hi = 0.5 * rho_lo * v**2, 0.5 * rho_hi * (v**2 + (OMEGA_E * A_ORB) ** 2)
    aero_lo, aero_hi = 0.9 * C * q_lo * CD * A, C * math.sqrt(3.0) * q_hi * CD * A
    print(f"SRP max {st['max_abs_torque_srp_Nm']:.4g} N m in [{srp_lo:.4g}, {srp_hi:.4g}]; "
          f"drag max {st['max_abs_torque_aero_Nm']:.4g} N m in [{aero_lo:.4g}, {aero_hi:.4g}]; "
          f"min lit {st['min_lit_fraction']}")
    assert srp_lo <= st["max_abs_torque_srp_Nm"] <= srp_hi
    assert aero_lo <= st["max_abs_torque_aero_Nm"] <= aero_hi
    assert st["min_lit_fraction"] == 0.0  # the orbit crosses the umbra


def test_default_reports_no_env_torques(tmp_path):
    scn = tmp_path / "short.scn"
    scn.write_text(f"include = {ROOT / 'sim/scenarios/default.scn'}\nrun.duration = 60 s\n")
    st = run(scn, tmp_path)
    assert "max_abs_torque_srp_Nm" not in st and "max_abs_torque_aero_Nm" not in st
