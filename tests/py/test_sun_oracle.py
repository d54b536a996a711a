"""The plant's solar ephemerides and the firmware's almanac (through build/host/tools/sun_print)
against JPL's DE421 read by skyfield (an implementation neither was derived from; test-only,
DE421 from the skyfield-data package, loaded offline from its local file).

Truth: skyfield's apparent geocentric Sun (light time, annual aberration, deflection) in the
ITRS without polar motion, rotated back by the Earth rotation angle: N = R3(-ERA) E, the
plant's N (equator of date, x at the CIO, E = R3(ERA) N), which is also the firmware's (it
rotates its field into N by its ERA).  The firmware's est_sun almanac in its mean equator and
equinox of date axes is compared there (its ephemeris error); its est_sun_dir_N, the almanac
rotated by GMST - ERA, in N (the reference the estimator uses); taking the equinox-of-date
vector as N would cost the equinox-CIO offset (0.36 deg in 2026).  The plant's dates are UTC."""
import datetime as dt
import subprocess
import warnings

import numpy as np
import pytest

from conftest import BUILD

PRINT = BUILD / "host" / "tools" / "sun_print"
pytestmark = pytest.mark.skipif(not PRINT.exists(), reason=f"not built: {PRINT}")

ARCSEC = np.pi / 180.0 / 3600.0
J2000 = dt.datetime(2000, 1, 1, 12)


def dates(y0, y1, n, seed):
    """n UTC instants between the years y0 and y1 (whole seconds), with their Julian dates."""
    rng = np.random.default_rng(seed)
    a, b = dt.datetime(y0, 1, 1), dt.datetime(y1, 1, 1)
    secs = np.sort(rng.integers(0, int((b - a).total_seconds()), n))
    cal = [a + dt.timedelta(seconds=int(s)) for s in secs]
    jd = np.array([2451545.0 + (c - J2000).total_seconds() / 86400.0 for c in cal])
    return cal, jd


def oracle(cal):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # skyfield-data's IERS table age: ERA not taken from it
        import skyfield_data
        from skyfield.api import Loader
        from skyfield.earthlib import earth_rotation_angle
        from skyfield.framelib import ICRS_to_J2000, itrs
        load = Loader(skyfield_data.get_skyfield_data_path())
        ts = load.timescale(builtin=True)
        eph = load("de421.bsp")
        t = ts.utc([c.year for c in cal], [c.month for c in cal], [c.day for c in cal],
                   [c.hour for c in cal], [c.minute for c in cal], [c.second for c in cal])
        app = eph["earth"].at(t).observe(eph["sun"]).apparent()
        e = app.frame_xyz(itrs).au
        era = 2.0 * np.pi * earth_rotation_angle(t.whole, t.ut1_fraction)
        c, s = np.cos(era), np.sin(era)
        n = np.array([c * e[0] - s * e[1], s * e[0] + c * e[1], e[2]])
        g = app.position.au  # GCRS
        mod = np.einsum("ijn,jn->in", t.P, ICRS_to_J2000 @ g)
    unit = lambda v: (v / np.linalg.norm(v, axis=0)).T
    return unit(n), unit(mod), np.linalg.norm(g, axis=0)


def gmst_minus_era(cal):
    """skyfield's GMST - ERA [rad] (its IERS 2000 GMST less its ERA, both from UT1), wrapped."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        import skyfield_data
        from skyfield.api import Loader
        from skyfield.earthlib import earth_rotation_angle
        ts = Loader(skyfield_data.get_skyfield_data_path()).timescale(builtin=True)
        t = ts.utc([c.year for c in cal], [c.month for c in cal], [c.day for c in cal],
                   [c.hour for c in cal], [c.minute for c in cal], [c.second for c in cal])
        turns = t.gmst / 24.0 - earth_rotation_angle(t.whole, t.ut1_fraction)
    return 2.0 * np.pi * ((turns + 0.5) % 1.0 - 0.5)


def ours(jd):
    p = subprocess.run([str(PRINT), *[repr(float(j)) for j in jd]], capture_output=True,
                       text=True, timeout=60)
    assert p.returncode == 0, p.stderr
    return np.array([[float(x) for x in ln.split()] for ln in p.stdout.splitlines()])


def angle(a, b):
    a = a / np.linalg.norm(a, axis=1)[:, None]
    b = b / np.linalg.norm(b, axis=1)[:, None]
    return np.arctan2(np.linalg.norm(np.cross(a, b), axis=1), np.sum(a * b, axis=1))


def test_precise_sun_2000_2050():
    cal, jd = dates(2000, 2050, 1500, 1)
    o = ours(jd)
    n, _, r_au = oracle(cal)
    err = angle(o[:, 1:4], n) / ARCSEC
    dr = np.abs(o[:, 13] - r_au)
    print(f"precise sun 2000-2050: max {err.max():.3f}\" rms {np.sqrt(np.mean(err**2)):.3f}\"; "
          f"max |dr| {dr.max():.2e} AU")
    assert err.max() < 3.6  # the 0.001 deg target
    assert dr.max() < 2e-6


def test_models_2026_2030():
    """The measured errors of the three models over the mission years (printed; bounds a
    little above what was measured so a regression shows)."""
    cal, jd = dates(2026, 2031, 2000, 2)
    o = ours(jd)
    n, mod, _ = oracle(cal)
    e_new = angle(o[:, 1:4], n) / ARCSEC
    e_old = angle(o[:, 4:7], n) / ARCSEC
    e_old_mod = angle(o[:, 7:10], mod) / ARCSEC
    e_fw_mod = angle(o[:, 10:13], mod) / ARCSEC
    e_fw_eqx_as_n = angle(o[:, 10:13], n) / ARCSEC
    e_fw_n = angle(o[:, 14:17], n) / ARCSEC
    for name, e in (("precise (N)", e_new), ("plant almanac (N)", e_old),
                    ("plant almanac (mean of date)", e_old_mod),
                    ("firmware est_sun (mean of date)", e_fw_mod),
                    ("firmware est_sun_dir_N (N)", e_fw_n),
                    ("firmware mean-of-date vector taken as N", e_fw_eqx_as_n)):
        print(f"2026-2030 {name}: max {e.max():.2f}\" = {e.max() / 3600:.5f} deg, "
              f"rms {np.sqrt(np.mean(e**2)):.2f}\"")
    assert e_new.max() < 3.6
    assert e_old.max() < 0.01 * 3600 * 1.5  # the Almanac's stated ~0.01 deg
    assert e_fw_mod.max() < 0.01 * 3600 * 1.5
    assert e_fw_n.max() < 0.011 * 3600  # the reference the MEKF uses, in its N
    assert e_fw_eqx_as_n.max() > 0.3 * 3600  # without the rotation: the equinox-CIO offset


def test_firmware_gmst_minus_era_2000_2100():
    """The firmware's float GMST - ERA (the rotation from its almanac's axes into N) against
    skyfield's; 1" = 4.8e-6 rad would be 3e-4 deg on the sun reference."""
    cal, jd = dates(2000, 2100, 500, 3)
    d_fw = ours(jd)[:, 17]
    d_sf = gmst_minus_era(cal)
    err = np.abs(d_fw - d_sf) / ARCSEC
    print(f"GMST - ERA 2000-2100: firmware vs skyfield max {err.max():.2e}\" "
          f"(value {d_sf.min() / ARCSEC:.1f}..{d_sf.max() / ARCSEC:.1f}\")")
    assert err.max() < 0.01


R_E = 6371.0e3        # the plant's spherical Earth (EARTH_R_MEAN_M)
R_S = 6.957e8         # SUN_RADIUS_M
AU = 1.495978707e11


def lit_numeric(r, s, n=1000):
    """Lit fraction of a uniform solar disk seen from r (Sun centre s, Earth at 0): rays over
    the Sun's cone, equal solid angle each, blocked if they meet the Earth's sphere."""
    d = s - r
    u0 = d / np.linalg.norm(d)
    a = np.arcsin(R_S / np.linalg.norm(d))
    e1 = np.cross(u0, [0.0, 0.0, 1.0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(u0, e1)
    ct = 1.0 - (1.0 - np.cos(a)) * (np.arange(n) + 0.5) / n  # cos(theta) uniform: equal areas
    ph = 2.0 * np.pi * (np.arange(n) + 0.5) / n
    ct, ph = np.meshgrid(ct, ph, indexing="ij")
    st = np.sqrt(1.0 - ct**2)
    w = (ct[..., None] * u0 + (st * np.cos(ph))[..., None] * e1
         + (st * np.sin(ph))[..., None] * e2)
    b = w @ r
    hit = (b < 0.0) & (b * b - (r @ r - R_E**2) > 0.0)
    return 1.0 - hit.mean()


@pytest.mark.parametrize("psi_deg", [66.76, 66.85, 67.0, 67.1, 67.2, 67.26])
def test_penumbra_against_integration(psi_deg):
    """550 km, the Sun in the orbit plane: points across the penumbra (66.74..67.27 deg from
    the anti-sun axis)."""
    R = R_E + 550e3
    psi = np.radians(psi_deg)
    r = np.array([-R * np.cos(psi), R * np.sin(psi), 0.0])
    s = np.array([AU, 0.0, 0.0])
    p = subprocess.run([str(PRINT), "--lit", *[repr(float(x)) for x in (*r, *s)]],
                       capture_output=True, text=True, timeout=10)
    assert p.returncode == 0, p.stderr
    ours = float(p.stdout)
    ref = lit_numeric(r, s)
    print(f"psi {psi_deg} deg: lit {ours:.5f}, integrated {ref:.5f}")
    assert 0.0 < ref < 1.0
    assert abs(ours - ref) < 2e-3
