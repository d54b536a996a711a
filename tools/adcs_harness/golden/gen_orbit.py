#!/usr/bin/env python3
"""Golden orbit truth for tests/unit/sim/test_orbit.c, independent of sim/plant/orbit.c.

Writes a C header to stdout:
- two-body: for several element sets, the state at t=0 from a separate element->state
  conversion (scipy's Kepler root finder and Rotation), propagated by
  scipy.integrate.solve_ivp (DOP853) of r'' = -mu r/|r|^3; positions and velocities at
  sample times over two periods;
- J2: the mean node rate measured from successive ascending-node crossings of a numerically
  integrated orbit with the J2 acceleration (14 revolutions), for comparison with the
  analytic secular rate the C model applies;
- time: Julian dates and decimal years of random UTC datetimes (Python's datetime), and
  GMST from the Meeus (12.4) polynomial, independent of ERA.
"""
import argparse
import datetime as dt

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.spatial.transform import Rotation

MU = 3.986004418e14
RE_EQ = 6378.137e3
J2 = 1.08262668e-3


def arr(name, a):
    a = np.asarray(a, dtype=float).reshape(len(a), -1)
    rows = ",\n    ".join("{" + ", ".join(f"{x:.17g}" for x in r) + "}" for r in a)
    return f"static const double {name}[{a.shape[0]}][{a.shape[1]}] = {{\n    {rows}\n}};\n"


def elements_to_state(a, e, i, raan, argp, m0):
    ecc = brentq(lambda E: E - e * np.sin(E) - m0, m0 - 1.0, m0 + 1.0, xtol=1e-15)
    p = a * (1 - e * e)
    nu = 2 * np.arctan2(np.sqrt(1 + e) * np.sin(ecc / 2), np.sqrt(1 - e) * np.cos(ecc / 2))
    r = p / (1 + e * np.cos(nu))
    r_pf = np.array([r * np.cos(nu), r * np.sin(nu), 0.0])
    v_pf = np.sqrt(MU / p) * np.array([-np.sin(nu), e + np.cos(nu), 0.0])
    rot = Rotation.from_euler("ZXZ", [raan, i, argp])  # perifocal -> inertial (active)
    return rot.apply(r_pf), rot.apply(v_pf)


def two_body(t, y):
    r = y[:3]
    return np.concatenate([y[3:], -MU * r / np.linalg.norm(r) ** 3])


def j2_body(t, y):
    r = y[:3]
    x, yy, z = r
    rn = np.linalg.norm(r)
    k = 1.5 * J2 * MU * RE_EQ ** 2 / rn ** 5
    f = 5 * z * z / rn ** 2
    a = -MU * r / rn ** 3 + k * np.array([x * (f - 1), yy * (f - 1), z * (f - 3)])
    return np.concatenate([y[3:], a])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=24, help="samples per two-body case")
    args = ap.parse_args()
    rng = np.random.default_rng(550)

    cases = [  # a [m], e, i, raan, argp, m0
        (6921e3, 0.0, np.pi / 2, 0.0, 0.0, 0.0),
        (6921e3, 0.0, np.radians(51.6), 1.1, 0.4, 2.0),
        (7200e3, 0.05, np.radians(98.0), 3.0, 1.0, -0.5),
        (12000e3, 0.3, np.radians(63.4), 5.5, 4.7, 3.0),
        (26560e3, 0.7, np.radians(63.4), 0.3, 4.71, 0.1),
        (42164e3, 0.001, np.radians(0.05), 0.0, 0.0, 1.0),
    ]
    tb_el, tb = [], []
    for c, el in enumerate(cases):
        r0, v0 = elements_to_state(*el)
        period = 2 * np.pi * np.sqrt(el[0] ** 3 / MU)
        ts = np.sort(rng.uniform(0.0, 2.0 * period, args.samples))
        sol = solve_ivp(two_body, (0.0, ts[-1]), np.concatenate([r0, v0]), method="DOP853",
                        t_eval=ts, rtol=1e-13, atol=1e-9)
        tb_el.append(el)
        for k, t in enumerate(ts):
            tb.append([c, t, *sol.y[:3, k], *sol.y[3:, k]])

    # J2 node rate from ascending-node crossings.
    j2_cases = [(6378.137e3 + 700e3, 0.001, np.radians(98.19)),
                (6921e3, 0.0, np.radians(51.6)),
                (7500e3, 0.1, np.radians(30.0))]
    j2 = []
    for a, e, i in j2_cases:
        r0, v0 = elements_to_state(a, e, i, 0.3, 0.0, 0.0)
        period = 2 * np.pi * np.sqrt(a ** 3 / MU)

        def node(t, y):
            return y[2]
        node.direction = 1.0
        sol = solve_ivp(j2_body, (0.0, 14.2 * period), np.concatenate([r0, v0]),
                        method="DOP853", rtol=1e-11, atol=1e-6, events=node, dense_output=True)
        tn = sol.t_events[0]
        yn = sol.y_events[0]
        # RAAN at a crossing: longitude of the position vector (it lies on the node line).
        om = np.unwrap(np.arctan2(yn[:, 1], yn[:, 0]))
        rate = (om[-1] - om[1]) / (tn[-1] - tn[1])
        j2.append([a, e, i, rate])

    # Time: random UTC datetimes 2000..2040.
    tm = []
    t0 = dt.datetime(2000, 1, 1, tzinfo=dt.timezone.utc)
    for s in rng.uniform(0.0, 40 * 365.25 * 86400.0, 40):
        d = t0 + dt.timedelta(seconds=float(s))
        jd = d.timestamp() / 86400.0 + 2440587.5
        y0 = dt.datetime(d.year, 1, 1, tzinfo=dt.timezone.utc)
        y1 = dt.datetime(d.year + 1, 1, 1, tzinfo=dt.timezone.utc)
        dec = d.year + (d - y0).total_seconds() / (y1 - y0).total_seconds()
        tt = (jd - 2451545.0) / 36525.0
        gmst = (280.46061837 + 360.98564736629 * (jd - 2451545.0) + 0.000387933 * tt * tt
                - tt ** 3 / 38710000.0) % 360.0
        tm.append([jd, dec, gmst, d.year, d.month, d.day,
                   d.hour + d.minute / 60 + (d.second + d.microsecond * 1e-6) / 3600])

    print("/* Generated by tools/adcs_harness/golden/gen_orbit.py (scipy solve_ivp oracle). Do not edit. */")
    print("#ifndef GOLDEN_ORBIT_H\n#define GOLDEN_ORBIT_H")
    print("/* a [m], e, i, raan, argp, m0 [rad] */")
    print(f"#define GOLDEN_ORBIT_NCASE {len(tb_el)}")
    print(arr("golden_orbit_el", tb_el))
    print("/* case, t [s], r_N [m], v_N [m/s] */")
    print(f"#define GOLDEN_ORBIT_NTB {len(tb)}")
    print(arr("golden_orbit_tb", tb))
    print("/* a [m], e, i [rad], numerically measured mean node rate [rad/s] (raan0 = 0.3) */")
    print(f"#define GOLDEN_ORBIT_NJ2 {len(j2)}")
    print(arr("golden_orbit_j2", j2))
    print("/* JD (UTC), decimal year, GMST (Meeus 12.4) [deg], year, month, day, hour */")
    print(f"#define GOLDEN_ORBIT_NTIME {len(tm)}")
    print(arr("golden_orbit_time", tm))
    print("#endif")


if __name__ == "__main__":
    main()
