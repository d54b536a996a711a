"""tools/adcs_harness/report/report_calc.py (the report's own computations) against independent numerics, and one
cheap end-to-end run of tools/adcs_harness/report/report.py (paper 001 section, ~3 s) for results.json's shape.
The gain design is tests/py/test_report_gains.py; the SIL runner options the report's runs
use, tests/py/test_sil_ground.py.

Truth used here:
- the time-optimal bound against a numerical optimum: bisection on T of an LP feasibility
  problem over piecewise-constant controls with the exact discretization of the motor
  (scipy.optimize.linprog), which the closed form must not beat and must match as N grows;
- the orbit-mean projection against the closed-form integrals of the direct dipole;
- the dimensionless comparison against synthetic runs with known offsets.
"""
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import linprog

from adcs_harness.report import report_calc as rc

ROOT = Path(__file__).resolve().parents[2]
BUILD = Path(os.environ.get("ADCS_BUILD", ROOT / "build"))


# ---- time-optimal bound ------------------------------------------------------------------

def lp_min_time(phi0, w, tg, rate_max, n=300):
    """Smallest T for which piecewise-constant |u| <= 1 on n intervals reaches (phi0, 0) from
    rest with |phi'| <= rate_max at the nodes (between nodes phi' is monotone)."""

    def feasible(T):
        h = T / n
        e = math.exp(-h / tg)
        # x_{k+1} = Ad x_k + Bd u_k, x = (phi, phi')
        Ad = np.array([[1.0, tg * (1 - e)], [0.0, e]])
        Bd = np.array([w * (h - tg * (1 - e)), w * (1 - e)])
        # x_k = sum_j<k Ad^(k-1-j) Bd u_j
        G = np.zeros((n + 1, 2, n))
        for k in range(1, n + 1):
            G[k] = Ad @ G[k - 1]
            G[k][:, k - 1] += Bd
        A_eq = G[n]
        b_eq = np.array([phi0, 0.0])
        A_ub = np.vstack([G[1:, 1, :], -G[1:, 1, :]])
        b_ub = np.full(2 * n, rate_max)
        r = linprog(np.zeros(n), A_ub=A_ub, b_ub=b_ub, A_eq=A_eq, b_eq=b_eq,
                    bounds=[(-1, 1)] * n, method="highs")
        return r.status == 0

    lo, hi = 0.0, 1.0
    while not feasible(hi):
        lo, hi = hi, 2 * hi
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if feasible(mid):
            hi = mid
        else:
            lo = mid
    return hi


@pytest.mark.parametrize("phi0,w,tg,rate_max", [
    (math.radians(100), 0.2, 3.33, 0.08),      # rate-limited, a long acceleration
    (0.5, 0.1, 3.33, 10.0),                    # never reaches the rate limit: bang-bang
    (math.radians(100), 2.2, 3.33, 0.08),      # the paper-001 case of the report
])
def test_time_optimal_bound_matches_lp_optimum(phi0, w, tg, rate_max):
    b = rc.time_optimal_bound(phi0, w, tg, rate_max)
    t_lp = lp_min_time(phi0, w, tg, rate_max)
    # the LP's controls are a subset: it cannot beat the bound, and converges onto it
    assert t_lp >= b["T"] * (1 - 1e-6)
    assert t_lp <= b["T"] * 1.01 + 0.05
    assert b["rate_limited"] == (rate_max < w and b["t_coast"] > 0)


def test_time_optimal_bound_pieces_consistent():
    b = rc.time_optimal_bound(math.radians(100), 0.2, 3.33, 0.08)
    assert b["rate_limited"] and b["peak_rate"] == pytest.approx(0.08)
    assert b["T"] == pytest.approx(b["t_accel"] + b["t_coast"] + b["t_brake"])
    # slower than the kinematic floor phi0 / rate_max, faster than accel + coast at half rate
    assert b["T"] > math.radians(100) / 0.08


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf"), "x"])
def test_time_optimal_bound_rejects_bad_input(bad):
    with pytest.raises(ValueError):
        rc.time_optimal_bound(bad, 1.0, 1.0, 1.0)
    with pytest.raises(ValueError):
        rc.time_optimal_bound(1.0, 1.0, bad, 1.0)


# ---- projection ------------------------------------------------------------------------

def test_mean_projection_closed_form():
    # polar direct dipole: b ~ (cos u, -2 sin u, 0); <cos^2/(1+3 sin^2)> = 1/3,
    # <4 sin^2/(1+3 sin^2)> = 2/3 (from <1/(1+3 sin^2)> = 1/2)
    P = rc.mean_projection(math.pi / 2)
    assert np.allclose(P, np.diag([2 / 3, 1 / 3, 1.0]), atol=1e-9)
    # equatorial orbit: the field is along the normal, constant
    P0 = rc.mean_projection(0.0)
    assert np.allclose(P0, np.diag([1.0, 1.0, 0.0]), atol=1e-12)


def test_orbit_radius_for_rate_inverts_mean_motion():
    a = 6921e3
    assert rc.orbit_radius_for_rate(math.sqrt(rc.EARTH_MU / a ** 3)) == pytest.approx(a)


# ---- dimensionless comparison -----------------------------------------------------------

def _motion(tau, offset=0.0):
    a = 2.9 * np.sin(0.7 * tau) + offset          # sweeps through the +-pi wrap
    q = np.stack([np.cos(a / 2), np.sin(a / 2), 0 * a, 0 * a], 1)
    return {"alpha": rc.wrap_pi(a), "beta": 0.1 * np.cos(tau), "gamma": 0.05 * tau,
            "w": np.stack([np.cos(tau), np.sin(tau), 0 * tau], 1), "q": q}


def test_dimensionless_mismatch_same_motion_different_grids():
    ta = np.linspace(0, 4 * np.pi, 4000)
    tb = np.linspace(0, 4 * np.pi + 0.01, 1500)
    m = rc.dimensionless_mismatch(ta, _motion(ta), tb, _motion(tb), 4 * np.pi)
    assert m["max_dimensionless_mismatch"] < 2e-4


def test_dimensionless_mismatch_sees_an_offset():
    ta = np.linspace(0, 4 * np.pi, 4000)
    tb = np.linspace(0, 4 * np.pi + 0.01, 1500)
    m = rc.dimensionless_mismatch(ta, _motion(ta), tb, _motion(tb, 0.01), 4 * np.pi)
    assert m["max_dalpha_rad"] == pytest.approx(0.01, abs=2e-4)
    assert m["max_attitude_rad"] == pytest.approx(0.01, abs=2e-4)
    with pytest.raises(ValueError):
        rc.dimensionless_mismatch(ta, _motion(ta), tb[:100], {k: v[:100] for k, v in _motion(tb).items()},
                                  4 * np.pi)


def test_derive_scenario_replaces_and_appends():
    src = "a.b = 1 s   # c\nx.y = 2 m\n# a.b = 9 s\n"
    out = rc.derive_scenario(src, {"a.b": "3 s", "n.m": "4 -"}, drop=("x.y",))
    lines = [ln for ln in out.splitlines() if ln and not ln.startswith("#")]
    assert lines == ["a.b = 3 s", "n.m = 4 -"]


# ---- end to end: one cheap section ------------------------------------------------------

def run_report(out, *args, timeout):
    """tools/adcs_harness/report/report.py --build BUILD --out out ARGS, which must succeed (skip: not built)."""
    sil = BUILD / "host" / "sil" / "adcs_sil1"
    if not sil.exists():
        pytest.skip(f"not built: {sil}")
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "adcs_harness" / "report" / "report.py"), "--build", str(BUILD),
                        "--out", str(out), *args], capture_output=True, text=True, timeout=timeout)
    assert r.returncode == 0, r.stderr


def test_report_paper001_section_results_json(tmp_path):
    run_report(tmp_path, "--only", "paper001", timeout=120)
    res = json.loads((tmp_path / "results.json").read_text())
    for k in ("K_J", "K_B", "K_L", "K_omega0", "K_t", "K_phi", "K_omega", "K_M", "K_kS", "K_komega"):
        assert k in res["similarity"]
    p = res["paper001"]
    for k in ("beta", "gamma", "mu", "H0_xi", "slew_time_s", "time_optimal_bound_s",
              "peak_voltage_V", "final_error_deg"):
        assert p[k] is not None, k
    # the firmware's plan against the paper's printed values (rounded to 2 digits)
    assert np.allclose(p["beta"], [-0.64, 0.37, 0.68], atol=0.015)
    assert np.allclose(p["mu"], [0.0, -0.80, 0.57], atol=0.025)
    assert abs(p["H0_xi"][0] - 11.6) < 0.5 and abs(p["H0_xi"][1] + 16.0) < 0.5
    assert p["peak_voltage_V"] <= 24.0 + 1e-6
    assert p["slew_time_s"] >= p["time_optimal_bound_s"]
    assert "REPORT.md" in os.listdir(tmp_path) and (tmp_path / "paper001_fig3.png").exists()


def test_report_cli_help_and_bad_build(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "adcs_harness" / "report" / "report.py"), "--help"],
                       capture_output=True, text=True)
    assert r.returncode == 0 and "results.json" in r.stdout
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "adcs_harness" / "report" / "report.py"), "--build",
                        str(tmp_path / "nope"), "--out", str(tmp_path / "o"), "--only", "paper001"],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "not built" in r.stderr


def test_quat_angle_between_small_and_large_angles_vs_scipy():
    from scipy.spatial.transform import Rotation
    rng = np.random.default_rng(3)
    for ang in (1e-7, 1e-4, 0.3, 3.0):
        ra = Rotation.random(random_state=rng)
        rb = ra * Rotation.from_rotvec(ang * np.array([0.6, 0.0, 0.8]))
        qa = np.roll(ra.as_quat(), 1)[None]   # scalar first
        qb = -np.roll(rb.as_quat(), 1)[None]  # sign flip: the same attitude
        assert rc.quat_angle_between(qa, qb)[0] == pytest.approx(ang, rel=1e-6)


# ---- report_analysis on synthetic runs with known answers -------------------------------

def test_orbit_stats_capture_time_and_criterion():
    from adcs_harness.report import report_analysis as ra
    t = np.arange(0.0, 1000.0, 1.0)
    err = np.where(t < 300, 30.0, 1.0)
    err[500] = 6.0                       # one excursion above 5 deg: captured after it
    st = ra.orbit_stats({"t_s": t, "att_err_deg": err}, period=400.0)
    assert st["captured"] and st["capture_time_s"] == 501.0 and st["final_error_deg"] == 1.0
    assert st["max_error_deg"] == 30.0
    err[950] = 5.0                       # within the last quarter orbit (t >= 899): not captured
    st = ra.orbit_stats({"t_s": t, "att_err_deg": err}, period=400.0)
    assert not st["captured"] and st["max_error_last_quarter_deg"] == 5.0


def test_slew_metrics_on_a_synthetic_slew():
    from adcs_harness.report import report_analysis as ra
    t = np.arange(0.0, 30.0, 0.5)
    mode = np.where(t < 2, 2, np.where(t < 20, 3, 4))
    e = np.array([0.0, 0.0, 1.0])
    ang = np.clip((t - 2) / 18, 0, 1) * math.radians(90)   # 90 deg about z, done at 20 s
    q = np.stack([np.cos(ang / 2), 0 * t, 0 * t, np.sin(ang / 2)], 1)
    w = np.zeros((len(t), 3))
    w[(t >= 2) & (t < 20), 2] = math.radians(90) / 18
    U = np.zeros((len(t), 3))
    U[t == 3.0, 1] = -7.5
    H = np.full((len(t), 3), 0.15)
    qt = np.array([math.cos(math.radians(45)), 0, 0, math.sin(math.radians(45))])
    m = ra.slew_metrics(t, mode, q, w, H, U, e, qt)
    assert m["t_slew_start_s"] == 2.0 and m["slew_time_s"] == 18.0
    assert m["final_error_deg"] == pytest.approx(0.0, abs=1e-6)
    assert m["error_at_end_of_run_deg"] == pytest.approx(0.0, abs=1e-6)
    assert m["peak_voltage_V"] == 7.5 and m["wheel_speed_peak_rad_s"] == pytest.approx(1.0)
    assert m["peak_phidot_rad_s"] == pytest.approx(math.radians(90) / 18)
    with pytest.raises(ValueError):
        ra.slew_metrics(t, np.full(len(t), 2), q, w, H, U, e, qt)


def test_report_cli_bad_option_is_one_usage_error(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "adcs_harness" / "report" / "report.py"), "--only", "paper9"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "invalid choice" in r.stderr and "Traceback" not in r.stderr
    # an output directory that cannot be made: one line, exit 1
    blocker = tmp_path / "file"
    blocker.write_text("x")
    r = subprocess.run([sys.executable, str(ROOT / "tools" / "adcs_harness" / "report" / "report.py"), "--out",
                        str(blocker / "out"), "--only", "paper001"], capture_output=True, text=True)
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "error" in r.stderr


def test_report_mc_section_is_the_campaigns_own_table(tmp_path):
    """The reduced default_mc section: REPORT.md carries mc/report.md's requirements table
    (the campaign's own numbers), its plots and the command of the full campaign."""
    run_report(tmp_path, "--only", "mc", "--mc-runs", "3", timeout=600)
    rep = (tmp_path / "REPORT.md").read_text()
    camp = (tmp_path / "mc" / "report.md").read_text()
    rows = [ln for ln in camp.splitlines() if ln.startswith("| detumble |")
            or ln.startswith("| pointing |")]
    assert len(rows) == 2 and all(row in rep for row in rows)
    assert "Clopper-Pearson" in rep and "`make mc CAMPAIGN=default_mc`" in rep
    assert "**3 runs**" in rep
    assert (tmp_path / "mc_detumble_time_s.png").exists()
    assert "![mc_detumble_time_s.png](mc_detumble_time_s.png)" in rep
    res = json.loads((tmp_path / "results.json").read_text())
    assert res["mc"]["runs"] == 3 and sum(res["mc"]["status"].values()) == 3
    assert len(res["mc"]["requirements"]) == 2
    # and the slew's campaign, the same way
    camp1 = (tmp_path / "mc_paper001" / "report.md").read_text()
    row = [ln for ln in camp1.splitlines() if ln.startswith("| pointing |")]
    assert len(row) == 1 and row[0] in rep and "`make mc CAMPAIGN=paper001_mc`" in rep
    assert res["mc_paper001"]["runs"] == 3 and sum(res["mc_paper001"]["status"].values()) == 3


def test_report_stand_section_against_closed_forms(tmp_path):
    """Section 8 (issue 18): its figures against truths the report did not compute: the
    torque-free closed forms (exact: energy kept; eq. (11): exp(-2 a2 dphi / a1) with a1, a2
    from the tilted axis and inertia here), the linear damping of each gain set from its gains
    and the site field, and the similarity's time scale (tau over 0.67 h = tau over 2 h)."""
    run_report(tmp_path, "--only", "stand", timeout=300)
    st = json.loads((tmp_path / "results.json").read_text())["stand"]
    m = st["models"]
    n = np.array([0.06, 1.0, 0.09]) / np.linalg.norm([0.06, 1.0, 0.09])
    jx, jy, jz, jxy = 0.62, 0.59, 0.55, 0.02
    a1 = n[1] - jxy / jy * n[0]
    a2 = (jx - jz) / jy * n[0] * n[2] - jxy / jy * n[1] * n[2]
    assert (m["a1"], m["a2"]) == pytest.approx((a1, a2), rel=1e-6)
    assert m["free_energy_ratio"]["exact"] == pytest.approx(1.0, abs=1e-9)
    assert m["free_energy_ratio"]["paper"] == pytest.approx(
        math.exp(-2 * a2 * math.radians(m["free_turn_deg"]) / a1), rel=1e-6)
    assert abs(m["free_energy_ratio"]["paper"] - 1) > 1e-3
    assert m["quadrature_max_dt_s"] < 1e-3
    g = st["gains"]
    for k, v in g.items():
        wn = math.sqrt(2 * v["f"] * v["k_s"] / 0.59)
        assert v["omega_n_rad_s"] == pytest.approx(wn, rel=1e-9)
        assert v["zeta"] == pytest.approx(v["f"] * v["k_w"] / (2 * 0.59 * wn), rel=1e-9)
    # f = (B_h / |B|)^2 with body x across B_h: cos^2 of the site's dip (IGRF, ~71 deg)
    assert g["paper"]["f"] == pytest.approx(math.cos(math.radians(71.5)) ** 2, abs=0.02)
    assert g["paper"]["zeta"] < 0.01 and 0.5 < g["designed"]["zeta"] < 0.6
    runs = st["runs"]
    assert runs["paper"]["stand_settling_time_s"] is None
    assert runs["designed"]["stand_settling_time_s"] is not None
    si = st["similarity"]
    assert si["tau_stand_end"] == pytest.approx(si["tau_full_end"], rel=0.02)
    assert si["t_full_s"] == pytest.approx(7200.0, abs=1.0)
    md = (tmp_path / "REPORT.md").read_text()
    assert "## 8. The ground stand experiment" in md
    assert (tmp_path / "stand_gains.png").exists() and (tmp_path / "stand_models.png").exists()
