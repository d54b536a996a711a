"""Paper 000's ground-stand experiment end to end (issue 18): the firmware flies law (7) on
the stand from its first cycle (sim/scenarios/stand.scn with the paper's model gains,
stand_designed.scn with gains designed for the stand), and the outputs mean something there.

Truths the code under test did not produce:
- the paper's Table 1 model column and Table 3 rows, through tools/adcs_harness/report/similarity.py's factors
  (themselves checked against the paper in test_similarity.py), read against the scenario
  text parsed here;
- an independent oracle: the one-axis stand under the continuous law (7), integrated by
  scipy from the site field and the reference heading (nothing of sim/ or firmware/);
- the work-energy balance of the turn (the firmware's commanded dipole times the field,
  against the plant's kinetic energy), and the torque-free closed forms of the exact model
  (energy constant) and of the paper's eq. (11) (phi' = phi'0 exp(-a2 (phi - phi0) / a1)).
"""
import json
import math
import re
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "e2e"))
import silutil as su  # noqa: E402
from adcs_harness.report import similarity  # noqa: E402

SCN = su.ROOT / "sim" / "scenarios"
HAVE = su.real_bin("adcs_sil1").exists()
pytestmark = pytest.mark.skipif(not HAVE, reason="adcs_sil1 not built (make _sil-bins)")

UNIT = {"-": 1.0, "rad": 1.0, "deg": math.pi / 180, "1/s": 1.0, "rad/s": 1.0,
        "deg/s": math.pi / 180, "N*m": 1.0, "N*m*s": 1.0, "kg*m^2": 1.0, "A*m^2": 1.0,
        "uT": 1e-6, "T": 1.0, "h": 3600.0, "s": 1.0, "m": 1.0, "V": 1.0,
        "N*m*s/rad": 1.0}
ORBITAL_KEYS = ("detumble_time_s", "orbits", "orbit_period_s", "attitude_target",
                "final_attitude_error_deg", "max_attitude_error_last_orbit_deg",
                "detumble_threshold_deg_s")
EARTH_OMEGA = 7.2921150e-5
W0_FULL = math.sqrt(3.986004418e14 / (6371e3 + 550e3) ** 3)   # 550 km, paper 000
MEAN_DIPOLE_MAX = 1.66 * 0.9   # coil limit x the largest on-time fraction of a period


def scn(path, seen=None):
    """key -> value text of a scenario file and its includes (later lines win)."""
    out = {}
    for line in Path(path).read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        m = re.match(r"([\w.]+)\s*=\s*(.+)$", line)
        if not m:
            continue
        if m.group(1) == "include":
            out.update(scn(Path(path).parent / m.group(2).strip()))
        else:
            out[m.group(1)] = m.group(2).strip()
    return out


def num(text):
    """'1 2 3 unit' -> SI array (or scalar)."""
    *vals, unit = text.split()
    v = np.array([float(x) for x in vals]) * UNIT[unit]
    return v[0] if len(v) == 1 else v


def run(tmp, name, *extra):
    out = tmp / name
    r = su.sil_run("--single-process", "--out", out, *extra, name, timeout=300)
    assert r.returncode == 0, r.stderr
    return out, su.summary(out), su.stats(out), np.genfromtxt(out / "sil.csv", delimiter=",",
                                                               names=True)


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("stand")
    return {n: run(tmp, n) for n in ("stand", "stand_designed")}


def phi_of(d, n):
    qv = np.stack([d["q_BO_x"], d["q_BO_y"], d["q_BO_z"]], axis=1)
    return np.unwrap(2.0 * np.arctan2(qv @ n, d["q_BO_w"]))


def reference_axes(heading_rad):
    """Body axes at phi = 0 in the lab (NED): n = body y up, body x at the heading."""
    x = np.array([math.cos(heading_rad), math.sin(heading_rad), 0.0])
    y = np.array([0.0, 0.0, -1.0])
    return x, y, np.cross(x, y)


def oracle(stand, k_s, k_w, t_end):
    """phi(t) of the stand under the continuous law (7), by scipy: (n^T J n) phi'' =
    n . (L x B), L = sat_x([k_S S + k_w w] x B / |B|^2), S = 2 sin(phi) n, w = phi' n,
    B in body axes turned from the reference by phi about n (n = body y here)."""
    from scipy.integrate import solve_ivp
    assert stand["axis"] == [0, 1, 0]
    b_l = np.array(stand["field_lab_T"])
    x, y, z = reference_axes(math.radians(stand["heading_deg"]))
    b0 = np.array([x @ b_l, y @ b_l, z @ b_l])
    n = np.array([0.0, 1.0, 0.0])
    j = stand["inertia_axis_kgm2"]

    def field(phi):   # the body turned by +phi about y: body-frame vectors turn by -phi
        c, s = math.cos(phi), math.sin(phi)
        return np.array([c * b0[0] - s * b0[2], b0[1], s * b0[0] + c * b0[2]])

    def rhs(_, v):
        phi, w = v
        b = field(phi)
        u = k_s * 2.0 * math.sin(phi) * n + k_w * w * n
        m_x = np.clip(np.cross(u, b)[0] / (b @ b), -MEAN_DIPOLE_MAX, MEAN_DIPOLE_MAX)
        return [w, np.cross([m_x, 0.0, 0.0], b) @ n / j]

    t = np.arange(0.0, t_end, 1.0)
    sol = solve_ivp(rhs, (0.0, t[-1]), [stand["phi0_rad"], stand["phidot0_rad_s"]], t_eval=t,
                    rtol=1e-9, atol=1e-12, max_step=1.0)
    return sol.t, sol.y[0]


def settling(t, phi, band_deg):
    err = np.degrees(np.abs(phi))
    out = np.nonzero(err > band_deg)[0]
    return t[out[-1] + 1] if len(out) and out[-1] + 1 < len(t) else (t[0] if not len(out)
                                                                      else None)


def test_stand_scenario_is_the_papers_model_column():
    """Table 1's model column and Table 3's model rows, from the factors, in stand.scn."""
    f = similarity.paper_factors_from_parameters()
    p = scn(SCN / "stand.scn")
    assert np.allclose(num(p["body.inertia"]), 0.59)            # Table 1: J model
    assert np.allclose(num(p["coil.max_dipole"]), 1.66)         # Table 1: L model
    assert num(p["fw.coil.m_max"]) == pytest.approx(1.66)
    assert num(p["stand.field"]) == pytest.approx(51e-6)        # the site's |B| (paper)
    assert num(p["stand.declination"]) == pytest.approx(math.radians(7.0))
    assert num(p["stand.latitude"]) == pytest.approx(math.radians(55.75222))
    # Table 3 gains: 0.004 / K_kS = 1.05e-3 printed 0.001; 0.01 / K_komega (11.3 with the
    # J's own 33.9, 11.5 printed) = 8.7e-4 to two digits
    assert num(p["fw.magctrl.k_s"]) == pytest.approx(f.to_model("k_S", 0.004), rel=0.06)
    assert num(p["fw.magctrl.k_w"]) == pytest.approx(0.01 / 11.5, rel=1e-2)
    # time 2 h -> 0.67 h, the rate 0.0017 -> 0.0051 1/s (x 1/K_omega = 3), phi0 = 0.1 rad
    assert num(p["run.duration"]) == pytest.approx(f.to_model("t", 2 * 3600.0), rel=0.02)
    assert num(p["stand.phidot0"]) == pytest.approx(f.to_model("omega", 0.0017), rel=0.02)
    assert num(p["stand.phi0"]) == pytest.approx(0.1)


def test_gyro_calibration_is_the_parts_bias_plus_the_earths_rotation_there():
    p = scn(SCN / "stand.scn")
    lat = num(p["stand.latitude"])
    x, y, z = reference_axes(num(p["stand.heading"]))
    w_l = EARTH_OMEGA * np.array([math.cos(lat), 0.0, -math.sin(lat)])
    want = num(p["gyro.bias"]) + np.array([x @ w_l, y @ w_l, z @ w_l])
    got = [num(p[f"fw.gyro.bias_{c}"]) for c in "xyz"]
    assert got == pytest.approx(want, rel=1e-6)


def test_stand_run_flies_law_7_from_the_first_cycle_with_stand_outputs(runs):
    for name, (out, s, st, d) in runs.items():
        assert np.all(d["fw_mode"] == 2), name                 # STABILIZE throughout
        assert s["n_mode_transitions"] == 0
        for k in ORBITAL_KEYS:
            assert k not in s, (name, k)
        assert (out / "stand.png").exists() and (out / "modes.png").exists()
        assert not (out / "attitude_vs_u.png").exists() and not (out / "wheels.png").exists()
        assert s["stand"]["model"] == "exact" and s["stand"]["axis"] == [0, 1, 0]
        # tau = omega0 t of the model over its 0.67 h = the full scale's over 2 h
        assert s["stand_tau_end"] == pytest.approx(W0_FULL * 7200.0, rel=0.02)
        assert s["stand_omega0_rad_s"] == pytest.approx(
            W0_FULL / similarity.paper_factors_as_printed().K_omega0, rel=1e-2)
        phi = phi_of(d, np.array(s["stand"]["axis"]))
        assert s["stand_phi_final_deg"] == pytest.approx(math.degrees(phi[-1]), abs=1e-6)
        assert s["stand_peak_dipole_Am2"] == pytest.approx(np.abs(d["fw_dipole_x_Am2"]).max())
        assert s["stand_energy_initial_J"] == pytest.approx(
            0.5 * 0.59 * s["stand"]["phidot0_rad_s"] ** 2, rel=1e-6)
        # one coil: the firmware never commands y or z
        assert np.all(d["fw_dipole_y_Am2"] == 0) and np.all(d["fw_dipole_z_Am2"] == 0)


def test_the_commanded_dipole_is_what_turns_the_stand(runs):
    """Work-energy: the change of 1/2 J phi'^2 between rows is the work of the firmware's
    commanded dipole in the site field, n . (m_cmd x B) dphi, to a few per cent."""
    for name, (out, s, st, d) in runs.items():
        n = np.array(s["stand"]["axis"])
        phi = phi_of(d, n)
        b = np.stack([d[f"b_{c}_T"] for c in "xyz"], axis=1)
        m = np.stack([d["fw_dipole_x_Am2"], np.zeros(len(d)), np.zeros(len(d))], axis=1)
        torque = np.cross(m, b) @ n
        # torque of row k+1 (the means over its cycles) acts between rows k and k+1
        work = np.cumsum(torque[1:] * np.diff(phi))
        de = d["energy_J"][1:] - d["energy_J"][0]
        scale = np.abs(de).max()
        assert np.abs(work - de).max() < 0.05 * scale, name


def test_paper_gains_fly_the_limit_cycle_the_physics_predicts(runs):
    """k_omega / k_S = 0.87 s: on the stand the linear damping ratio is 0.004 and the
    saturated law switches within 0.13 deg of phi = 0, inside the 1 s magnetic period's lag:
    the turn does not settle.  The SIL's first swing is the oracle's."""
    out, s, st, d = runs["stand"]
    p = scn(SCN / "stand.scn")
    k_s, k_w = num(p["fw.magctrl.k_s"]), num(p["fw.magctrl.k_w"])
    stand = s["stand"]
    b_l = np.array(stand["field_lab_T"])
    x, y, z = reference_axes(math.radians(stand["heading_deg"]))
    f = (z @ b_l) ** 2 / (b_l @ b_l)      # torque authority about n at the reference
    zeta = k_w * math.sqrt(f) / (2.0 * math.sqrt(2.0 * k_s * stand["inertia_axis_kgm2"]))
    assert zeta < 0.01
    assert s["stand_settling_time_s"] is None
    t = d["t_s"]
    phi = phi_of(d, np.array(stand["axis"]))
    first = phi[: np.argmax(phi < 0)].max()    # the first swing's peak
    assert s["stand_max_abs_phi_last_quarter_deg"] > 0.8 * math.degrees(first)
    to, po = oracle(stand, k_s, k_w, 600.0)
    assert math.degrees(po[: np.argmax(po < 0)].max()) == pytest.approx(math.degrees(first),
                                                                         abs=1.0)
    # the first swing's return through phi = 0 (phi0 > 0), SIL and oracle
    assert t[np.argmax(phi < 0)] == pytest.approx(to[np.argmax(po < 0)], rel=0.03)


def test_designed_gains_settle_as_the_oracle_does(runs):
    out, s, st, d = runs["stand_designed"]
    p = scn(SCN / "stand_designed.scn")
    k_s, k_w = num(p["fw.magctrl.k_s"]), num(p["fw.magctrl.k_w"])
    t = d["t_s"]
    to, po = oracle(s["stand"], k_s, k_w, t[-1] + 1)
    band = s["stand_band_deg"]
    t_sil, t_orc = s["stand_settling_time_s"], settling(to, po, band)
    # both inside the band within the first quarter (the exact instant hangs on whether the
    # undershoot, 3.5 deg here, crosses a 2 deg line a swing earlier or later)
    assert t_sil is not None and t_orc is not None
    assert max(t_sil, t_orc) < 0.25 * t[-1]
    phi = phi_of(d, np.array(s["stand"]["axis"]))
    # the saturated swing is the oracle's to 0.3 deg, the linear tail (gyro noise, its 5 s
    # low-pass and the 1 s magnetic period, none in the oracle) to 1.5 deg
    assert np.abs(np.degrees(phi - po[: len(phi)]))[t < 250].max() < 0.3
    assert np.abs(np.degrees(phi - po[: len(phi)])).max() < 1.5
    assert s["stand_phi_rms_last_quarter_deg"] < 0.5


@pytest.mark.parametrize("model", ["exact", "paper"])
def test_torque_free_turn_keeps_energy_exactly_and_eq_11_does_not(tmp_path, model):
    """Coils off (SAFE, no transitions), a suspension axis off body y and products of inertia:
    the exact model keeps 1/2 (n^T J n) phi'^2; the paper's eq. (11) gives
    phi' = phi'0 exp(-a2 (phi - phi0) / a1) (its a2 phi'^2 term does work no torque does),
    i.e. the quadrature (12) with M_bar = 0: t(phi) = integral of dphi / phi'(phi)."""
    scn_file = tmp_path / "free.scn"
    scn_file.write_text(
        f"include = {SCN / 'stand.scn'}\n"
        f"stand.model = {model}\n"
        "stand.axis = 0.059652050298988 0.994200838316466 0.089478075448482 -\n"
        "body.inertia = 0.62 0.59 0.55 kg*m^2\n"
        "body.products_of_inertia = 0.02 0.01 0 kg*m^2\n"
        "run.duration = 600 s\n"
        "fw.mode.tt_mode = -1 -\n")
    out = tmp_path / "o"
    r = su.sil_run("--single-process", "--out", out, scn_file, timeout=300)
    assert r.returncode == 0, r.stderr
    s, d = su.summary(out), np.genfromtxt(out / "sil.csv", delimiter=",", names=True)
    assert np.all(d["fw_mode"] == 0) and np.all(d["fw_dipole_x_Am2"] == 0)
    st = s["stand"]
    n = np.array(st["axis"])
    n = n / np.linalg.norm(n)
    jx, jy, jz, jxy, jxz = 0.62, 0.59, 0.55, 0.02, 0.01
    a1 = n[1] - jxy / jy * n[0]
    a2 = (jx - jz) / jy * n[0] * n[2] - jxy / jy * n[1] * n[2]
    assert (st["a1"], st["a2"]) == pytest.approx((a1, a2), rel=1e-6)
    e = d["energy_J"]
    phi = phi_of(d, n)
    phi0, w0 = st["phi0_rad"], st["phidot0_rad_s"]
    if model == "exact":
        assert np.abs(e / e[0] - 1).max() < 1e-9
    else:
        assert np.abs(e / e[0] - np.exp(-2 * a2 * (phi - phi0) / a1)).max() < 1e-6
        assert abs(e[-1] / e[0] - 1) > 1e-4              # the discrepancy is really there
        # (12) with M_bar = 0, in closed form: t = a1 (exp(a2 dphi / a1) - 1) / (a2 phi'0)
        t_q = a1 * (np.exp(a2 * (phi - phi0) / a1) - 1.0) / (a2 * w0)
        assert np.abs(t_q - d["t_s"]).max() < 1e-3 * d["t_s"][-1]
