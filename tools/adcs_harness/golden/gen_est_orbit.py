#!/usr/bin/env python3
"""Golden vectors for firmware/core/estimation/est_orbit.c and est_sun.c (double oracle).

Independent double-precision (numpy) implementation of the same physics: Kepler's
equation solved to 1e-15, J2 secular rates, IERS 2003 Earth rotation angle, the orbital
frame O, and the Astronomical Almanac low-precision sun (in its equinox of date axes and
rotated into N by the IERS 2003 GMST - ERA).  The element values are
rounded to float32 first, so the test measures only the error of the on-board float
arithmetic, not the rounding of the uploaded elements.  Also imported by gen_est_mekf.py.
"""
import math

import numpy as np

MU = 3.986004418e14
R_EQ = 6378.137e3
R_E = 6371.0e3
J2 = 1.08262668e-3
US_PER_DAY = 86400_000_000


def f32(x):
    return float(np.float32(x))


def elements(a, e, i, raan, argp, m0, j2, epoch_j2000_us, epoch_t_us):
    return dict(a=f32(a), e=f32(e), i=f32(i), raan=f32(raan), argp=f32(argp), m0=f32(m0),
                j2=bool(j2), epoch_j2000_us=int(epoch_j2000_us), epoch_t_us=int(epoch_t_us))


def rates(el):
    a, e, i = el["a"], el["e"], el["i"]
    n0 = math.sqrt(MU / a ** 3)
    p = a * (1 - e * e)
    if not el["j2"]:
        return n0, 0.0, 0.0
    # The firmware computes the small J2 terms in float; that costs < 1e-10 relative.
    k = 1.5 * J2 * (R_EQ / p) ** 2
    ndot = n0 * (1 + k * math.sqrt(1 - e * e) * (1 - 1.5 * math.sin(i) ** 2))
    return ndot, -k * n0 * math.cos(i), k * n0 * (2 - 2.5 * math.sin(i) ** 2)


def era(t_j2000_us):
    du = t_j2000_us / US_PER_DAY
    turns = (0.7790572732640 + 1.00273781191135448 * du) % 1.0
    # ERA integer-days split keeps double exact enough: 1e4 days -> 1e-12 turn.
    return (turns * 2 * math.pi + math.pi) % (2 * math.pi) - math.pi


def wrap(x):
    return (x + math.pi) % (2 * math.pi) - math.pi


def orbit(el, t_us):
    """Returns dict with r_N, v_N, u, m, era, dcm_ON (3x3), omega_ON_O, t_j2000_us."""
    dt_us = int(t_us) - el["epoch_t_us"]
    dt = dt_us * 1e-6
    ndot, raan_dot, argp_dot = rates(el)
    # Mean anomaly reduced exactly enough in double: n*dt < 1e4 rad -> 1e-12 rad.
    m = wrap(el["m0"] + ndot * dt)
    e = el["e"]
    E = m + e * math.sin(m) if e < 0.8 else math.pi
    for _ in range(50):
        d = (E - e * math.sin(E) - m) / (1 - e * math.cos(E))
        E -= d
        if abs(d) < 1e-15:
            break
    nu = 2 * math.atan2(math.sqrt(1 + e) * math.sin(E / 2), math.sqrt(1 - e) * math.cos(E / 2))
    a = el["a"]
    r = a * (1 - e * math.cos(E))
    p = a * (1 - e * e)
    raan = el["raan"] + raan_dot * dt
    argp = el["argp"] + argp_dot * dt
    u = argp + nu
    i = el["i"]
    cO, sO, ci, si, cu, su = math.cos(raan), math.sin(raan), math.cos(i), math.sin(i), math.cos(u), math.sin(u)
    rhat = np.array([cO * cu - sO * su * ci, sO * cu + cO * su * ci, su * si])
    hhat = np.array([sO * si, -cO * si, ci])
    that = np.cross(hhat, rhat)
    h = math.sqrt(MU * p)
    vr = MU / h * e * math.sin(nu)
    vt = h / r
    dcm_ON = np.vstack([that, rhat, -hhat])
    w_N = (vt / r + argp_dot) * hhat + raan_dot * np.array([0.0, 0.0, 1.0])
    tj = el["epoch_j2000_us"] + dt_us
    return dict(r_N=r * rhat, v_N=vr * rhat + vt * that, u=wrap(u), m=m, era=era(tj),
                dcm_ON=dcm_ON, omega_ON_O=dcm_ON @ w_N, t_j2000_us=tj)


def dcm_EN(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0]])


def sun_eqx(t_j2000_us):
    """The Almanac's sun in mean equator and equinox of date."""
    d = t_j2000_us / US_PER_DAY
    L = math.radians((280.460 + 0.9856474 * d) % 360)
    g = math.radians((357.528 + 0.9856003 * d) % 360)
    lam = L + math.radians(1.915) * math.sin(g) + math.radians(0.020) * math.sin(2 * g)
    eps = math.radians(23.439 - 4e-7 * d)
    return np.array([math.cos(lam), math.cos(eps) * math.sin(lam), math.sin(eps) * math.sin(lam)])


def gmst_minus_era(t_j2000_us):
    """IERS Conventions 2003 eq. 5.32 (all terms) [rad]: the equinox's angle east of the CIO."""
    t = t_j2000_us / US_PER_DAY / 36525.0
    arcsec = 0.014506 + t * (4612.156534 + t * (1.3915817 + t * (-0.00000044 - t * 0.000029956)))
    return math.radians(arcsec / 3600.0)


def sun_N(t_j2000_us):
    """The sun in N (equator of date, x at the CIO the ERA starts from, as the field is):
    the equinox-of-date direction's right ascension less GMST - ERA."""
    return dcm_EN(gmst_minus_era(t_j2000_us)) @ sun_eqx(t_j2000_us)


def arr(name, a):
    a = np.asarray(a, dtype=float)
    a = a.reshape(a.shape[0], -1)
    rows = ",\n    ".join("{" + ", ".join(f"{x:.17g}" for x in r) + "}" for r in a)
    return f"static const double {name}[{a.shape[0]}][{a.shape[1]}] = {{\n    {rows}\n}};\n"


EPOCH_2026 = 9496 * US_PER_DAY + US_PER_DAY // 2  # 2026-01-01 00:00 UTC

CASES = [
    # 550 km circular polar (paper 000), J2 on
    elements(6371e3 + 550e3, 0.0, math.pi / 2, 0.3, 0.0, 0.0, True, EPOCH_2026, 7_200_000_000),
    # ISS-like eccentric, J2 on, on-board clock offset from the epoch
    elements(6378e3 + 420e3, 0.05, math.radians(51.6), 1.0, 2.0, -0.5, True,
             EPOCH_2026 + 123456789, 5_000_000_000),
    # sun-synchronous-like, no J2, e = 0.01
    elements(7078e3, 0.01, math.radians(98.0), -2.0, -1.0, 3.0, False, EPOCH_2026, 3_601_000_000),
]
# sample times relative to each case's on-board epoch [us]; negative = before epoch
DT_US = [0, 600_123_456, 5_000_000_000, 86_400_000_000, 86_400_123_457,
         7 * 86_400_000_000, 7 * 86_400_000_000 + 3_210_987, -3_600_000_000]


def main():
    print("/* Generated by tools/adcs_harness/golden/gen_est_orbit.py (numpy double oracle). Do not edit. */")
    print("#ifndef GOLDEN_EST_ORBIT_H\n#define GOLDEN_EST_ORBIT_H\n#include <stdint.h>")
    print(f"#define GOLDEN_ORB_NCASE {len(CASES)}\n#define GOLDEN_ORB_NT {len(DT_US)}")
    print("static const double golden_orb_el[][6] = {")
    for c in CASES:
        print("    {" + ", ".join(f"{c[k]:.17g}" for k in ("a", "e", "i", "raan", "argp", "m0")) + "},")
    print("};")
    print("static const int golden_orb_j2[] = {" + ", ".join(str(int(c["j2"])) for c in CASES) + "};")
    print("static const int64_t golden_orb_epoch_j2000_us[] = {" +
          ", ".join(f"{c['epoch_j2000_us']}LL" for c in CASES) + "};")
    print("static const uint64_t golden_orb_epoch_t_us[] = {" +
          ", ".join(f"{c['epoch_t_us']}ULL" for c in CASES) + "};")
    print("static const int64_t golden_orb_dt_us[] = {" + ", ".join(f"{d}LL" for d in DT_US) + "};")
    rows = {k: [] for k in ("r", "v", "u", "era", "dcm", "w", "tj")}
    for c in CASES:
        for d in DT_US:
            o = orbit(c, c["epoch_t_us"] + d)
            rows["r"].append(o["r_N"])
            rows["v"].append(o["v_N"])
            rows["u"].append([o["u"], o["m"]])
            rows["era"].append([o["era"]])
            rows["dcm"].append(o["dcm_ON"].reshape(9))
            rows["w"].append(o["omega_ON_O"])
    print(arr("golden_orb_r_N", rows["r"]))
    print(arr("golden_orb_v_N", rows["v"]))
    print(arr("golden_orb_u_m", rows["u"]))
    print(arr("golden_orb_era", rows["era"]))
    print(arr("golden_orb_dcm_ON", rows["dcm"]))
    print(arr("golden_orb_omega_ON_O", rows["w"]))
    # Sun: dates from 2000 to 2035 every ~97 days, plus a few hours' offsets.
    sun_t = [int(k * 97.3 * US_PER_DAY + k * 3_600_000_123) for k in range(-10, 135)]
    print(f"#define GOLDEN_SUN_N {len(sun_t)}")
    print("static const int64_t golden_sun_t_us[] = {" + ", ".join(f"{t}LL" for t in sun_t) + "};")
    print(arr("golden_sun_eqx", [sun_eqx(t) for t in sun_t]))
    print(arr("golden_sun_N", [sun_N(t) for t in sun_t]))
    print(arr("golden_sun_gmst_minus_era", [[gmst_minus_era(t)] for t in sun_t]))
    print("#endif")


if __name__ == "__main__":
    main()
