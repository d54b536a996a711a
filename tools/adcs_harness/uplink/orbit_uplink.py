#!/usr/bin/env python3
"""Orbit determination of the firmware's uplink elements from a scenario's truth orbit: the
ground step an operator runs before handing the on-board propagator its orbit.* parameters.

The truth (tools/orbit_dump on the scenario: the plant's own orbit, Cowell or closed form) is
sampled every --dt-s over --span-orbits from the scenario's epoch, and the firmware's own
model (firmware/core/estimation/est_orbit.c, re-implemented here in double precision) is
least-squares fitted (scipy.optimize.least_squares, residuals = position differences [m]) to
those positions.  The model: mean elements, n0 = sqrt(mu / a^3), k = 1.5 J2 (R_eq / p)^2,
Omega' = -k n0 cos i, omega' = k n0 (2 - 2.5 sin^2 i), M' = n0 (1 + k sqrt(1 - e^2)
(1 - 1.5 sin^2 i)), Kepler's equation, no short-period terms.  The fit parameters are
non-singular for the near-circular orbits flown (a, e cos w, e sin w, i, Omega, w + M0).

Why 3 orbits by default: the truth's J2 short-period terms (period T/2, ~5 km in position,
the fit's RMS residual) average out over whole orbits, and a longer span pins the mean motion
better; the error days on is then along-track drag, which the on-board model cannot carry.
Measured on `default` (Cowell with drag), 7 days on: span 0.5 orbit 7152 km, 1: 1207 km,
2: 314 km, 3: 199 km, 5: 144 km, 10: 116 km.  3 orbits is the best of 1-3 (~5 h of tracking);
beyond, each doubling gains less than a day of drag costs.

The epoch: the scenario's t = 0, rounded to a whole UTC second and handed as the middle of that
second (tools/adcs_harness/uplink/tle_uplink.py: the firmware truncates orbit.epoch_jd_frac * 86400); the on-board
clock at the epoch is --epoch-t-s (0: the SIL's clock starts with the plant).  The fitted
elements are functions of the on-board time, so the rounding only ties the clock to UTC
(< 0.5 s: Earth rotation angle, sun), not the position.
"""
from __future__ import annotations

import argparse
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[3]
from adcs_harness.uplink.tle_uplink import J2_FW, MU_FW, R_EQ_FW, fmt, param_rows, range_error  # noqa: E402

ORBIT_DUMP = ROOT / "build" / "host" / "tools" / "orbit_dump"
SPAN_ORBITS = 3.0
DT_S = 30.0


class UplinkError(RuntimeError):
    pass


def fw_propagate(el: dict, t_s: np.ndarray) -> np.ndarray:
    """Positions [m] in N (N x 3) of the firmware's model for elements el (a_m, e, i, raan,
    argp, m0 in radians, j2 bool) at on-board times t_s - epoch (s)."""
    a, e, i = el["a_m"], el["e"], el["i"]
    n0 = math.sqrt(MU_FW / a ** 3)
    p = a * (1.0 - e * e)
    od = wd = 0.0
    n = n0
    if el.get("j2", True):
        k = 1.5 * J2_FW * (R_EQ_FW / p) ** 2
        si2 = math.sin(i) ** 2
        od = -k * n0 * math.cos(i)
        wd = k * n0 * (2.0 - 2.5 * si2)
        n = n0 * (1.0 + k * math.sqrt(1.0 - e * e) * (1.0 - 1.5 * si2))
    t = np.asarray(t_s, dtype=float)
    m = el["m0"] + n * t
    ea = m.copy()
    for _ in range(30):  # Newton on E - e sin E = M; e << 1 here
        ea = ea - (ea - e * np.sin(ea) - m) / (1.0 - e * np.cos(ea))
    r = a * (1.0 - e * np.cos(ea))
    nu = np.arctan2(math.sqrt(1.0 - e * e) * np.sin(ea), np.cos(ea) - e)
    u = el["argp"] + wd * t + nu
    om = el["raan"] + od * t
    cu, su, co, so = np.cos(u), np.sin(u), np.cos(om), np.sin(om)
    ci, si = math.cos(i), math.sin(i)
    return np.column_stack([r * (co * cu - so * su * ci), r * (so * cu + co * su * ci),
                            r * su * si])


def _el_from_x(x: np.ndarray, j2: bool = True) -> dict:
    a, ex, ey, i, raan, lam = x
    e = math.hypot(ex, ey)
    if e < 1e-10:  # circular to rounding (a two-body truth): the perigee is undefined
        e = 0.0
    argp = math.atan2(ey, ex) if e > 0.0 else 0.0
    return {"a_m": a, "e": e, "i": i, "raan": raan, "argp": argp, "m0": lam - argp, "j2": j2}


def _x_from_rv(r: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Osculating (a, e cos w, e sin w, i, Omega, w + M) of a state: the fit's start."""
    h = np.cross(r, v)
    i = math.acos(h[2] / np.linalg.norm(h))
    node = np.cross([0.0, 0.0, 1.0], h)
    raan = math.atan2(node[1], node[0])
    rn = np.linalg.norm(r)
    a = 1.0 / (2.0 / rn - v @ v / MU_FW)
    evec = np.cross(v, h) / MU_FW - r / rn
    nhat = node / np.linalg.norm(node)
    what = np.cross(h / np.linalg.norm(h), nhat)
    ex, ey = evec @ nhat, evec @ what
    u = math.atan2(r @ what, r @ nhat)  # argument of latitude ~ w + M for e << 1
    return np.array([a, ex, ey, i, raan, u])


def truth_samples(scenario: Path, tend_s: float, dt_s: float, dump: Path = ORBIT_DUMP):
    """(epoch_jd, t [s], r [m], v [m/s]) of the scenario's truth orbit from orbit_dump."""
    if not dump.exists():
        raise UplinkError(f"{dump.relative_to(ROOT)} is not built (make {dump.relative_to(ROOT)})")
    res = subprocess.run([str(dump), f"scenario={scenario}", f"tend={tend_s!r}",
                          f"dt={dt_s!r}"], capture_output=True, text=True)
    if res.returncode != 0:
        raise UplinkError(res.stderr.strip().splitlines()[-1] if res.stderr.strip()
                          else f"orbit_dump failed ({res.returncode})")
    lines = res.stdout.splitlines()
    if not lines or not lines[0].startswith("# epoch_jd "):
        raise UplinkError("orbit_dump printed no epoch line")
    epoch_jd = float(lines[0].split()[2])
    d = np.loadtxt(lines[1:], ndmin=2)
    return epoch_jd, d[:, 0], d[:, 1:4], d[:, 4:7]


def fit(t_s: np.ndarray, r_N: np.ndarray, v0: np.ndarray, j2: bool = True) -> tuple[dict, float]:
    """Least-squares firmware elements (epoch t = 0) and the RMS position residual [m]."""
    from scipy.optimize import least_squares

    def res(x):
        return (fw_propagate(_el_from_x(x, j2), t_s) - r_N).ravel()

    x0 = _x_from_rv(r_N[0], v0)
    # scales: 1 m of a ~ 1 m of position per 1/a of an angle or of e
    scale = np.array([1.0] + [1.0 / x0[0]] * 5)
    sol = least_squares(res, x0, x_scale=scale, xtol=1e-14, ftol=1e-14, gtol=1e-14,
                        max_nfev=200)
    rms = float(np.sqrt(np.mean(sol.fun.reshape(-1, 3) ** 2) * 3.0))
    return _el_from_x(sol.x, j2), rms


def uplink(scenario: Path, span_orbits: float = SPAN_ORBITS, dt_s: float = DT_S,
           epoch_t_s: float = 0.0, j2: bool = True) -> tuple[dict, dict, float]:
    """(orbit.* parameters name -> value, the fitted elements in radians, RMS residual [m])."""
    _, _, r0, v0 = truth_samples(scenario, 0.0, 1.0)
    a0 = 1.0 / (2.0 / np.linalg.norm(r0[0]) - v0[0] @ v0[0] / MU_FW)
    period = 2.0 * math.pi * math.sqrt(a0 ** 3 / MU_FW)
    epoch_jd, t, r, v = truth_samples(scenario, span_orbits * period, dt_s)
    el, rms = fit(t, r, v[0], j2)
    day = math.floor(epoch_jd)
    sec = round((epoch_jd - day) * 86400.0)
    if sec >= 86400:
        day, sec = day + 1, sec - 86400
    def wrap(x):  # (-180, 180] deg: no 360 for an angle a rounding below 0
        d = math.degrees(x) % 360.0
        d = d - 360.0 if d > 180.0 else d
        return 0.0 if abs(d) < 1e-9 else d
    params = {"sma_m": el["a_m"], "ecc": el["e"], "inc_deg": math.degrees(el["i"]),
              "raan_deg": wrap(el["raan"]), "argp_deg": wrap(el["argp"]),
              "ma0_deg": wrap(el["m0"]), "j2": int(j2), "epoch_jd_day": int(day),
              "epoch_jd_frac": (sec + 0.5) / 86400.0, "epoch_t_s": epoch_t_s}
    return params, el, rms


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description="Fit the firmware's on-board orbit model (mean elements, secular J2) to a "
                    "scenario's truth orbit and print its orbit.* uplink parameters.",
        epilog="Example: tools/adcs_harness/uplink/orbit_uplink.py sim/scenarios/default.scn prints the "
               "fw.orbit.* lines of default.scn.")
    ap.add_argument("scenario", type=Path, help="scenario file (.scn)")
    ap.add_argument("--span-orbits", type=float, default=SPAN_ORBITS, metavar="N",
                    help=f"fit span in orbits from the epoch (default {SPAN_ORBITS:g})")
    ap.add_argument("--dt-s", type=float, default=DT_S, metavar="S",
                    help=f"truth sample spacing [s] (default {DT_S:g})")
    ap.add_argument("--epoch-t-s", type=float, default=0.0, metavar="S",
                    help="on-board clock [s] at the epoch (whole seconds; default 0)")
    ap.add_argument("--format", choices=("scn", "sil"), default="scn",
                    help="scn: fw.orbit.* scenario lines (default); sil: the adcs_sil1 "
                         "--command-params argument")
    ap.add_argument("--at-s", type=float, default=0.0, metavar="T",
                    help="run time [s] of the ground command (--format sil; default 0)")
    ap.add_argument("--no-j2", action="store_true",
                    help="fit the model without its J2 rates (orbit.j2 = 0): for a two-body "
                         "(Kepler) truth, whose elements it then recovers")
    ap.add_argument("--residual", action="store_true",
                    help="also print the fit's RMS position residual [m] (to stderr)")
    args = ap.parse_args(argv)
    if not (math.isfinite(args.span_orbits) and 0.25 <= args.span_orbits <= 50.0):
        ap.error("--span-orbits wants a number in [0.25, 50]")
    if not (math.isfinite(args.dt_s) and 1.0 <= args.dt_s <= 600.0):
        ap.error("--dt-s wants a number in [1, 600]")
    for name, v in (("--epoch-t-s", args.epoch_t_s), ("--at-s", args.at_s)):
        if not (math.isfinite(v) and v >= 0.0):
            ap.error(f"{name} wants a finite number >= 0")
    try:
        if not args.scenario.is_file():
            raise UplinkError(f"{args.scenario}: no such scenario file")
        params, _, rms = uplink(args.scenario, args.span_orbits, args.dt_s,
                                float(math.floor(args.epoch_t_s)), not args.no_j2)
        rows = param_rows()
    except (UplinkError, OSError, ValueError) as e:
        print(f"orbit_uplink: {e}", file=sys.stderr)
        return 1
    bad = range_error(params, rows)
    if bad:
        print(f"orbit_uplink: {bad}", file=sys.stderr)
        return 1
    if args.residual:
        print(f"orbit_uplink: fit RMS position residual {rms:.1f} m over "
              f"{args.span_orbits:g} orbits", file=sys.stderr)
    if args.format == "scn":
        for k, v in params.items():
            print(f"fw.orbit.{k:<14s}= {fmt(v)} {rows[k][0]}")
    else:
        print(f"--command-params {args.at_s:g}:" + ",".join(f"orbit.{k}={fmt(v)}"
                                                            for k, v in params.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
