"""The plant's Cowell truth orbit (sim/plant/orbit_cowell.c, sampled by tools/orbit_dump)
against an independent integration: scipy solve_ivp DOP853 (rtol 1e-12) of an acceleration
written here from the definitions (J2..J6 from the zonal potential's gradient with numpy's
Legendre series, drag with the co-rotating atmosphere and Vallado's table 8-4), from an
initial state converted here with scipy's Rotation.

Error budget (550 km, e = 0.001, i = 97.6 deg, drag B = 0.022 m^2/kg, 1 day): position error
of the plant's RK4 grid + interpolant at the default 5 s step, asserted below 5 mm after one
orbit and 0.1 m after a day (measured 1.3 mm and 2.6 cm; the oracle's own error at rtol 1e-12
is ~1e-4 m/day).  The step study prints the error for several steps (`pytest -s`); the table
is in sim/plant/orbit_cowell.h.
"""
import subprocess

import numpy as np
import pytest
from numpy.polynomial import legendre as npleg
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from conftest import BUILD

DUMP = BUILD / "host" / "tools" / "orbit_dump"

GM = 3.986004418e14          # EGM-96
R_GRAV = 6378136.3           # EGM-96 reference radius
C_N0 = {2: -0.484165371736e-3, 3: 0.957254173792e-6, 4: 0.539873863789e-6,
        5: 0.685323207893e-7, 6: -0.149957994714e-6}  # EGM-96 normalised zonal C(n,0)
J_N = {n: -np.sqrt(2 * n + 1) * c for n, c in C_N0.items()}
# EGM2008's (tide-free), what brahe uses: for the comparison with brahe only.
C_N0_EGM2008 = {2: -0.484165143790815e-3, 3: 0.957161207093473e-6, 4: 0.539965866638991e-6,
                5: 0.686702913736681e-7, 6: -0.149953927978527e-6}
J_N_EGM2008 = {n: -np.sqrt(2 * n + 1) * c for n, c in C_N0_EGM2008.items()}
OMEGA_E = 7.2921150e-5
R_EQ = 6378137.0
FLAT = 1 / 298.257223563
ATM = np.array([  # Vallado 4th ed. table 8-4: h0 km, rho0 kg/m^3, H km
    (0, 1.225, 7.249), (25, 3.899e-2, 6.349), (30, 1.774e-2, 6.682), (40, 3.972e-3, 7.554),
    (50, 1.057e-3, 8.382), (60, 3.206e-4, 7.714), (70, 8.770e-5, 6.549),
    (80, 1.905e-5, 5.799), (90, 3.396e-6, 5.382), (100, 5.297e-7, 5.877),
    (110, 9.661e-8, 7.263), (120, 2.438e-8, 9.473), (130, 8.484e-9, 12.636),
    (140, 3.845e-9, 16.149), (150, 2.070e-9, 22.523), (180, 5.464e-10, 29.740),
    (200, 2.789e-10, 37.105), (250, 7.248e-11, 45.546), (300, 2.418e-11, 53.628),
    (350, 9.518e-12, 53.298), (400, 3.725e-12, 58.515), (450, 1.585e-12, 60.828),
    (500, 6.967e-13, 63.822), (600, 1.454e-13, 71.835), (700, 3.614e-14, 88.667),
    (800, 1.170e-14, 124.64), (900, 5.245e-15, 181.05), (1000, 3.019e-15, 268.00)])

CASE = dict(a=6378137.0 + 550e3, e=0.001, i=np.radians(97.6), raan=0.3, argp=0.2, m0=1.0,
            cd=2.2, area=1.0, mass=100.0)
DAY = 86400.0


def density(h_m):
    h = max(h_m / 1000.0, 0.0)
    row = ATM[np.searchsorted(ATM[:, 0], h, side="right") - 1]
    return row[1] * np.exp(-(h - row[0]) / row[2])


def zonal_accel(r, nmax, J=J_N):
    """-grad of -U, U = GM/r (1 - sum J_n (R/r)^n P_n(z/r)), by the chain rule on (r, s)."""
    rn = np.linalg.norm(r)
    s = r[2] / rn
    dU_dr = -GM / rn ** 2
    dU_ds = 0.0
    for n in range(2, nmax + 1):
        c = np.zeros(n + 1)
        c[n] = 1.0
        pn, dpn = npleg.legval(s, c), npleg.legval(s, npleg.legder(c))
        q = (R_GRAV / rn) ** n
        dU_dr += GM * J[n] * q * pn * (n + 1) / rn ** 2
        dU_ds -= GM / rn * J[n] * q * dpn
    # grad r = r^, grad s = (z^ - s r^)/r
    rhat = r / rn
    return dU_dr * rhat + dU_ds * (np.array([0.0, 0.0, 1.0]) - s * rhat) / rn


def accel(r, v, nmax=6, drag=True, J=J_N):
    a = zonal_accel(r, nmax, J)
    if drag:
        rn = np.linalg.norm(r)
        h = rn - R_EQ * (1 - FLAT * (r[2] / rn) ** 2)
        vr = v - np.cross([0.0, 0.0, OMEGA_E], r)
        a = a - 0.5 * density(h) * CASE["cd"] * CASE["area"] / CASE["mass"] * np.linalg.norm(vr) * vr
    return a


def initial_state(c):
    from scipy.optimize import brentq
    e, m0 = c["e"], c["m0"]
    E = brentq(lambda x: x - e * np.sin(x) - m0, m0 - 1.0, m0 + 1.0, xtol=1e-15)
    nu = 2 * np.arctan2(np.sqrt(1 + e) * np.sin(E / 2), np.sqrt(1 - e) * np.cos(E / 2))
    p = c["a"] * (1 - e * e)
    rr = p / (1 + e * np.cos(nu))
    rot = Rotation.from_euler("ZXZ", [c["raan"], c["i"], c["argp"]])
    r = rot.apply([rr * np.cos(nu), rr * np.sin(nu), 0.0])
    v = rot.apply(np.sqrt(GM / p) * np.array([-np.sin(nu), e + np.cos(nu), 0.0]))
    return r, v


def oracle(ts, nmax=6, drag=True, J=J_N):
    r0, v0 = initial_state(CASE)
    sol = solve_ivp(lambda t, y: np.concatenate([y[3:], accel(y[:3], y[3:], nmax, drag, J)]),
                    (0.0, ts[-1]), np.concatenate([r0, v0]), method="DOP853", t_eval=ts,
                    rtol=1e-12, atol=np.r_[1e-6 * np.ones(3), 1e-9 * np.ones(3)])
    assert sol.success
    return sol.y.T


def plant(step, dt, tend, nmax=6, drag=True, third=False):
    kv = dict(CASE, model=2, zonal=nmax, drag=int(drag), third=int(third), step=step, tend=tend,
              dt=dt)
    args = [f"{k}={float(v)!r}" for k, v in kv.items()]
    out = subprocess.run([str(DUMP)] + args, check=True, capture_output=True, text=True).stdout
    return np.loadtxt(out.splitlines())


@pytest.fixture(scope="module")
def truth():
    if not DUMP.exists():
        pytest.skip(f"{DUMP} not built (make all)")
    dt = 50.0 / 3.0  # output times mostly between the plant's nodes: tests the interpolant
    ts = np.arange(0.0, DAY + dt / 2, dt)
    return ts, oracle(ts)


def errors(ts, ref, got):
    period = 2 * np.pi * np.sqrt(CASE["a"] ** 3 / GM)
    k1 = int(np.argmin(abs(ts - period)))
    dp = np.linalg.norm(got[:, 1:4] - ref[:, :3], axis=1)
    dv = np.linalg.norm(got[:, 4:7] - ref[:, 3:], axis=1)
    return dp[k1], dp[-1], dv[-1], dp.max()


def test_initial_state_matches(truth):
    ts, ref = truth
    got = plant(5.0, ts[1], 0.0)
    np.testing.assert_allclose(got[1:4], ref[0, :3], atol=1e-6)
    np.testing.assert_allclose(got[4:7], ref[0, 3:], atol=1e-9)


@pytest.mark.parametrize("step", [2.0, 5.0, 10.0, 20.0, 30.0])
def test_step_study(truth, step):
    ts, ref = truth
    got = plant(step, ts[1], ts[-1])
    np.testing.assert_allclose(got[:, 0], ts, rtol=0, atol=1e-6)
    e1, eday, evday, emax = errors(ts, ref, got)
    print(f"\nstep {step:5.1f} s: position error 1 orbit {e1:.3e} m, 1 day {eday:.3e} m "
          f"(max {emax:.3e} m), velocity 1 day {evday:.3e} m/s")
    if step == 5.0:  # the default (ORBIT_COWELL_STEP_DEFAULT_S)
        assert e1 < 5e-3 and eday < 0.1, (e1, eday)
    elif step == 10.0:  # RK4's h^4: twice the step, ~16x the error
        assert 5e-3 < e1 < 0.05 and 0.1 < eday < 1.0, (e1, eday)


def test_zonal_only_and_drag_matter(truth):
    """The drag and the J3..J6 terms are really in (not a no-op matching a no-op)."""
    ts, ref = truth
    j2_only = oracle(ts, nmax=2, drag=True)
    no_drag = oracle(ts, nmax=6, drag=False)
    assert np.linalg.norm(j2_only[-1, :3] - ref[-1, :3]) > 100.0
    assert np.linalg.norm(no_drag[-1, :3] - ref[-1, :3]) > 10.0
    got = plant(5.0, ts[1], ts[-1], nmax=2, drag=True)
    assert np.linalg.norm(got[-1, 1:4] - j2_only[-1, :3]) < 0.1


def test_against_brahe(truth):
    """The same run with the forces of a published package, brahe (test-only): its closed-form
    J2..J6 zonal acceleration scaled to the plant's GM (brahe's is 3.986004415e14, EGM-96's
    ...418e14: alone 0.25 m/day along-track) and its drag acceleration (its own co-rotating
    wind) with the table-8-4 density, integrated by DOP853.  brahe's zonal coefficients are
    EGM2008's, not EGM-96's (J2 differs by 5e-7, J5 by 2e-3 relative), which alone moves the
    orbit by ~0.9 m in a day.  So: (1) this file's oracle with EGM2008's J_n reproduces brahe
    (checks the oracle's gravity and drag against the package; asserted 1 cm/day), and (2) the
    plant is as far from brahe as the EGM-96/EGM2008 difference says (within 0.1 m/day)."""
    bh = pytest.importorskip("brahe")
    ts, ref = truth
    gm_scale = GM / bh.GM_EARTH
    eye = np.eye(3)

    def f(t, y):
        rn = np.linalg.norm(y[:3])
        h = rn - R_EQ * (1 - FLAT * (y[2] / rn) ** 2)
        a = gm_scale * bh.accel_earth_zonal_gravity(y[:3], 6)
        a = a + bh.accel_drag(y, density(h), CASE["mass"], CASE["area"], CASE["cd"], eye)
        return np.concatenate([y[3:], a])

    r0, v0 = initial_state(CASE)
    sol = solve_ivp(f, (0.0, ts[-1]), np.concatenate([r0, v0]), method="DOP853", t_eval=ts,
                    rtol=1e-12, atol=np.r_[1e-6 * np.ones(3), 1e-9 * np.ones(3)])
    assert sol.success
    bra = sol.y.T
    ref08 = oracle(ts, J=J_N_EGM2008)
    o1, oday, _, omax = errors(ts, bra, np.c_[ts, ref08])
    got = plant(5.0, ts[1], ts[-1])
    got_as_ref = np.c_[ts, ref[:, :3], ref[:, 3:]]
    e1, eday, evday, _ = errors(ts, bra, got)
    c1, cday, _, _ = errors(ts, bra, got_as_ref)  # EGM-96 oracle vs brahe: the coefficients
    print(f"\noracle (EGM2008 J_n) vs brahe: 1 orbit {o1:.3e} m, 1 day {oday:.3e} m"
          f"\nplant vs brahe: position 1 orbit {e1:.3e} m, 1 day {eday:.3e} m, velocity 1 day "
          f"{evday:.3e} m/s; EGM-96 oracle vs brahe: 1 orbit {c1:.3e} m, 1 day {cday:.3e} m")
    assert omax < 0.01, omax
    assert abs(eday - cday) < 0.1 and abs(e1 - c1) < 5e-3, (e1, c1, eday, cday)


def test_sun_and_moon_against_brahe(truth):
    """orbit.third_body: the plant's sun (sun.c) and moon (Montenbruck & Gill series) against
    brahe's third-body accelerations (its own low-precision ephemerides) added to this file's
    zonal + drag oracle.  The sun and moon move the orbit by tens of metres in a day; the
    budget is the 5 s RK4 error (2.6 cm/day) plus the two ephemerides' differences: asserted
    0.1 m/day, and the effect itself > 1 m (not a no-op)."""
    bh = pytest.importorskip("brahe")
    ts, ref = truth
    epoch = bh.Epoch.from_jd(2461041.5, bh.TimeSystem.UTC)  # orbit_dump's default epoch

    def f(t, y):
        e = epoch + float(t)
        a = accel(y[:3], y[3:]) + bh.accel_third_body_sun(e, y[:3]) + bh.accel_third_body_moon(e, y[:3])
        return np.concatenate([y[3:], a])

    r0, v0 = initial_state(CASE)
    sol = solve_ivp(f, (0.0, ts[-1]), np.concatenate([r0, v0]), method="DOP853", t_eval=ts,
                    rtol=1e-12, atol=np.r_[1e-6 * np.ones(3), 1e-9 * np.ones(3)])
    assert sol.success
    got = plant(5.0, ts[1], ts[-1], third=True)
    e1, eday, evday, _ = errors(ts, sol.y.T, got)
    effect = np.linalg.norm(sol.y.T[-1, :3] - ref[-1, :3])
    print(f"\nsun + moon: effect after 1 day {effect:.3e} m; plant vs oracle with brahe's "
          f"third bodies: 1 orbit {e1:.3e} m, 1 day {eday:.3e} m, velocity {evday:.3e} m/s")
    assert effect > 1.0, effect
    assert e1 < 5e-3 and eday < 0.1, (e1, eday)
