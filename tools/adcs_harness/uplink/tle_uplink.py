#!/usr/bin/env python3
"""TLE -> the firmware's on-board orbit parameters (firmware/app/adcs_params.h, orbit.*), as
scenario lines (`fw.orbit.sma_m = ... m`) and/or as the ground parameter-set command of a host
run (`adcs_sil1 --command-params T:orbit.sma_m=...,...`: validated by the firmware, all or
nothing, a refusal counted in param_rejects).

Which elements: the firmware propagates mean elements with first-order secular J2
(firmware/core/estimation/est_orbit.c: n0 = sqrt(mu / a^3), Omega' = -k n0 cos i,
omega' = k n0 (2 - 2.5 sin^2 i), M' = n0 (1 + k sqrt(1 - e^2) (1 - 1.5 sin^2 i)),
k = 1.5 J2 (R_eq / p)^2).  SGP4's secular part has the same first-order terms with n0 = the
Brouwer mean motion recovered from the TLE's Kozai one ("un-Kozai'd", Vallado et al. 2006,
initl) and the TLE's e, i, Omega, omega, M: so those are handed over, with a from the Brouwer
n through the firmware's mu (the firmware's n0 is then SGP4's), and with SGP4's J3
long-period terms of the epoch added to e, omega and M (long_period_j3).  Osculating elements
would put the J2 short-period terms (~10 km in a) into the mean motion: kilometres of
along-track drift per orbit.  Not carried over: drag (B*) and the short-period terms.

Measured (tle_sso's TLE, 550 km, i = 97.6 deg; the on-board model against SGP4 itself, in N):
the J3 long-period term is the frozen-orbit eccentricity, -J3/J2 R/(2p) sin i = 1.07e-3 along
omega = 90 deg, nearly as large as the TLE's e = 0.0012; without it the model was 16.0 km
off at the epoch (14.8 along-track = 2 a de, 6.1 radial), 13.1 / 4.6 / 20.4 km after
1 / 3 / 7 days.  With it: 6.1 km at the epoch (radial only: SGP4's radius carries the
short-period J2 terms, a constant +4.5 km over the Kepler radius of the mean motion and
+-1.7 km at 2u, which the on-board model cannot hold without a wrong mean motion), 6.5 / 7.1 /
11.4 km after 1 / 3 / 7 days.  Neither the epoch (+-0.5 s moves 3.8 km along-track, and the
firmware's epoch is the elements' to the microsecond) nor the frame (cross-track 0.00 km at
the epoch: node and inclination agree) contributes.  Against tle_sso's truth (Cowell from
SGP4's state at the epoch, its own force model) add SGP4's own departure from it: 0.3 / 11 /
75 km after 1 / 3 / 7 days, along-track (see README).
The node is rotated from TEME into the firmware's (and plant's) N: Omega_N = Omega_TEME -
(GMST82 - ERA) at the epoch (sim/plant/sgp4.h).

The epoch: the firmware keeps whole days and whole seconds of the day (adcs_app.c truncates
orbit.epoch_jd_frac * 86400), so the elements are moved (secular rates above) to the nearest
whole UTC second, and the fraction handed is the middle of that second so that float rounding
cannot truncate it into the one before.
"""
from __future__ import annotations

import argparse
import math
import re
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
PARAMS_H = ROOT / "firmware" / "app" / "adcs_params.h"

# WGS-72, the constants TLEs are fitted with (SGP4's)
MU72_KM3_S2 = 398600.8
RE72_KM = 6378.135
J2_72 = 0.001082616
J3_72 = -0.00000253881
# The firmware's own (est_orbit.h): WGS-84 / EGM-96
MU_FW = 3.986004418e14
R_EQ_FW = 6378.137e3
J2_FW = 1.08262668e-3


class TleError(ValueError):
    pass


def checksum(line: str) -> int:
    return sum(int(c) if c.isdigit() else (c == "-") for c in line[:68]) % 10


def _num(s: str, what: str, line: int) -> float:
    s = s.strip()
    if not re.fullmatch(r"[+-]?(\d+\.?\d*|\.\d+)", s):
        raise TleError(f"TLE line {line}: bad field ({what}: {s!r})")
    return float(s)


def _exp(s: str, what: str) -> float:
    m = re.fullmatch(r"([ +-])(\d{5})([+-]\d)", s)
    if not m:
        raise TleError(f"TLE line 1: bad field ({what}: {s!r})")
    return (-1.0 if m.group(1) == "-" else 1.0) * float("0." + m.group(2)) * 10.0 ** int(m.group(3))


def parse_tle(l1: str, l2: str) -> dict:
    """The fields of a TLE (angles in degrees, n in rev/day); TleError with the reason."""
    lines = [l1.rstrip(" \r\n\t"), l2.rstrip(" \r\n\t")]
    for k, ln in enumerate(lines, 1):
        if len(ln) != 69:
            raise TleError(f"TLE line {k}: bad length ({len(ln)} columns, a TLE line has 69)")
        if not ln.startswith(f"{k} "):
            raise TleError(f"TLE line {k}: bad line number")
        if not ln[68].isdigit() or checksum(ln) != int(ln[68]):
            raise TleError(f"TLE line {k}: bad checksum (column 69)")
    a, b = lines
    if a[2:7].strip() != b[2:7].strip() or not a[2:7].strip().isdigit():
        raise TleError("TLE: the two lines are of different satellites (or a bad number)")
    yy = a[18:20]
    if not yy.isdigit():
        raise TleError(f"TLE line 1: bad field (epoch year: {yy!r})")
    t = {"epoch_year": 2000 + int(yy) if int(yy) < 57 else 1900 + int(yy),
         "epoch_day": _num(a[20:32], "epoch day", 1),
         "bstar": _exp(a[53:61], "bstar"),
         "inc_deg": _num(b[8:16], "inclination", 2),
         "raan_deg": _num(b[17:25], "RAAN", 2),
         "argp_deg": _num(b[34:42], "argument of perigee", 2),
         "ma_deg": _num(b[43:51], "mean anomaly", 2),
         "n_rev_day": _num(b[52:63], "mean motion", 2)}
    if not b[26:33].isdigit():
        raise TleError(f"TLE line 2: bad field (eccentricity: {b[26:33]!r})")
    t["ecc"] = float("0." + b[26:33])
    if not (0.0 <= t["inc_deg"] <= 180.0 and t["n_rev_day"] > 0.0 and 1.0 <= t["epoch_day"] < 367):
        raise TleError("TLE: element out of range")
    t["epoch_jd"] = _jd(t["epoch_year"], 1, 1) + t["epoch_day"] - 1.0
    return t


def _jd(year: int, month: int, day: int) -> float:
    """Julian date of a Gregorian date at 0h."""
    a = (14 - month) // 12
    y, m = year + 4800 - a, month + 12 * a - 3
    jdn = day + (153 * m + 2) // 5 + 365 * y + y // 4 - y // 100 + y // 400 - 32045
    return jdn - 0.5


def brouwer_mean_motion(n_rev_day: float, ecc: float, inc_deg: float) -> float:
    """SGP4's un-Kozai'd mean motion [rad/s] from the TLE's (Kozai) one."""
    xke = 60.0 / math.sqrt(RE72_KM ** 3 / MU72_KM3_S2)
    n_k = n_rev_day * 2.0 * math.pi / 1440.0  # rad/min
    c2 = math.cos(math.radians(inc_deg)) ** 2
    b = math.sqrt(1.0 - ecc * ecc)
    d1 = 0.75 * J2_72 * (3.0 * c2 - 1.0) / (b * (1.0 - ecc * ecc))
    ak = (xke / n_k) ** (2.0 / 3.0)
    de = d1 / ak ** 2
    adel = ak * (1.0 - de * de - de * (1.0 / 3.0 + 134.0 * de * de / 81.0))
    de = d1 / adel ** 2
    return n_k / (1.0 + de) / 60.0


def gmst82(jd: float) -> float:
    t = (jd - 2451545.0) / 36525.0
    sec = -6.2e-6 * t ** 3 + 0.093104 * t ** 2 + (876600.0 * 3600.0 + 8640184.812866) * t \
        + 67310.54841
    return math.fmod(math.radians(sec / 240.0), 2.0 * math.pi) % (2.0 * math.pi)


def era(jd: float) -> float:
    du = jd - 2451545.0
    return 2.0 * math.pi * math.fmod(0.7790572732640 + 1.00273781191135448 * du, 1.0) % (2 * math.pi)


def teme_n_angle(jd: float) -> float:
    """GMST82 - ERA in (-pi, pi]: N = R3(angle) TEME."""
    d = math.fmod(gmst82(jd) - era(jd), 2.0 * math.pi)
    return d - 2 * math.pi if d > math.pi else (d + 2 * math.pi if d <= -math.pi else d)


def fw_rates(a: float, e: float, i: float) -> tuple[float, float, float]:
    """The firmware's secular rates [rad/s] (est_orbit.c), for moving the epoch."""
    n0 = math.sqrt(MU_FW / a ** 3)
    p = a * (1.0 - e * e)
    k = 1.5 * J2_FW * (R_EQ_FW / p) ** 2
    si2 = math.sin(i) ** 2
    return (-k * n0 * math.cos(i), k * n0 * (2.0 - 2.5 * si2),
            n0 * (1.0 + k * math.sqrt(1.0 - e * e) * (1.0 - 1.5 * si2)))


def long_period_j3(n: float, e: float, i: float, argp: float, ma: float) -> tuple[float, float, float]:
    """(e, argp, M) with SGP4's J3 long-period terms added at the epoch (Vallado et al. 2006,
    sgp4: axnl = e cos w, aynl = e sin w + aycof / (a (1 - e^2)), L += xlcof axnl / (a (1 - e^2)),
    a in WGS-72 earth radii from the Brouwer n [rad/s]).  For a LEO the aycof term is the
    frozen-orbit eccentricity, -J3/J2 R/(2p) sin i ~ 1e-3: 7 km of radius, 15 km along-track
    if left out.  It varies with the perigee (weeks to months), a constant over the days the
    on-board model is flown."""
    xke = 60.0 / math.sqrt(RE72_KM ** 3 / MU72_KM3_S2)
    a_er = (xke / (n * 60.0)) ** (2.0 / 3.0)
    j3oj2 = J3_72 / J2_72
    si, ci = math.sin(i), math.cos(i)
    aycof = -0.5 * j3oj2 * si
    den = 1.0 + ci if abs(1.0 + ci) > 1.5e-12 else 1.5e-12
    xlcof = -0.25 * j3oj2 * si * (3.0 + 5.0 * ci) / den
    temp = 1.0 / (a_er * (1.0 - e * e))
    axnl = e * math.cos(argp)
    aynl = e * math.sin(argp) + temp * aycof
    lam = ma + argp + temp * xlcof * axnl
    e2 = math.hypot(axnl, aynl)
    w2 = math.atan2(aynl, axnl)
    return e2, w2, lam - w2


def uplink_elements(tle: dict, epoch_jd: float | None = None, epoch_t_s: float = 0.0) -> dict:
    """The orbit.* parameters (name without 'orbit.' -> value) for the firmware."""
    n = brouwer_mean_motion(tle["n_rev_day"], tle["ecc"], tle["inc_deg"])
    a = (MU_FW / n ** 2) ** (1.0 / 3.0)
    i = math.radians(tle["inc_deg"])
    e, argp0, ma0 = long_period_j3(n, tle["ecc"], i, math.radians(tle["argp_deg"]),
                                   math.radians(tle["ma_deg"]))
    jd0 = tle["epoch_jd"]
    want = jd0 if epoch_jd is None else epoch_jd
    day = math.floor(want)
    sec = round((want - day) * 86400.0)
    if sec >= 86400:
        day, sec = day + 1, sec - 86400
    # whole days apart from the seconds: the fraction keeps its resolution
    dt = (day - math.floor(jd0)) * 86400.0 + sec - (jd0 - math.floor(jd0)) * 86400.0
    od, wd, md = fw_rates(a, e, i)
    raan = math.radians(tle["raan_deg"]) - teme_n_angle(jd0) + od * dt
    argp = argp0 + wd * dt
    ma = ma0 + md * dt
    wrap = lambda x: math.degrees(x) % 360.0  # noqa: E731
    return {"sma_m": a, "ecc": e, "inc_deg": tle["inc_deg"], "raan_deg": wrap(raan),
            "argp_deg": wrap(argp), "ma0_deg": wrap(ma), "j2": 1,
            "epoch_jd_day": int(day), "epoch_jd_frac": (sec + 0.5) / 86400.0,
            "epoch_t_s": epoch_t_s}


def param_rows() -> dict:
    """name -> (units, min, max) of the orbit.* rows of the firmware's parameter table."""
    rows = {}
    pat = re.compile(r'X\(\s*\w+,\s*"orbit\.(\w+)",\s*"([^"]*)",\s*\w+,\s*([^,]+),\s*([^,]+),')
    for m in pat.finditer(PARAMS_H.read_text()):
        rows[m.group(1)] = (m.group(2), float(m.group(3).rstrip("f")), float(m.group(4).rstrip("f")))
    return rows


def fmt(v) -> str:
    return str(v) if isinstance(v, int) else f"{v:.9g}"


def range_error(params: dict, rows: dict) -> str | None:
    """The first uplink value the firmware's table has no row for or refuses by its range,
    as a message; None when all are in (tle_uplink and orbit_uplink both check)."""
    missing = sorted(set(params) - set(rows))
    if missing:
        return f"{PARAMS_H.name} has no orbit.{missing[0]} row"
    for k, v in params.items():
        units, lo, hi = rows[k]
        if not lo <= v <= hi:
            return (f"orbit.{k} = {fmt(v)} {units} is outside the firmware's range "
                    f"[{lo:g}, {hi:g}]")
    return None


def read_lines(args: list[str]) -> tuple[str, str]:
    if len(args) == 2:
        return args[0], args[1]
    path = Path(args[0])
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as e:
        raise TleError(f"{path}: cannot read: {getattr(e, 'strerror', None) or e}") from None
    lines = [ln for ln in text.splitlines() if ln.strip()]
    if len(lines) not in (2, 3):
        raise TleError(f"{path}: expected a TLE (two lines, or a name line and two lines), "
                       f"got {len(lines)} lines")
    return lines[-2], lines[-1]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(
        description="TLE -> the firmware's orbit.* uplink parameters (SGP4's Brouwer mean "
                    "elements for the on-board J2-secular propagator).",
        epilog="Example: tools/adcs_harness/uplink/tle_uplink.py sat.tle --format sil --at-s 10 prints "
               "--command-params 10:orbit.sma_m=...,... for adcs_sil1.")
    ap.add_argument("tle", nargs="+", metavar="TLE_FILE_or_LINES",
                    help="a file with the TLE (2 lines, or a name line and 2), or the two lines")
    ap.add_argument("--epoch-jd", type=float, default=None, metavar="JD",
                    help="hand the elements over at this Julian date (UTC) instead of the "
                         "TLE's epoch (moved with the firmware's secular rates)")
    ap.add_argument("--epoch-t-s", type=float, default=0.0, metavar="S",
                    help="on-board clock [s] at the element epoch (whole seconds; default 0)")
    ap.add_argument("--format", choices=("scn", "sil", "both"), default="scn",
                    help="scn: fw.orbit.* scenario lines; sil: the adcs_sil1 --command-params "
                         "argument; both (default: scn)")
    ap.add_argument("--at-s", type=float, default=0.0, metavar="T",
                    help="run time [s] of the ground command (--format sil; default 0)")
    args = ap.parse_args(argv)
    if len(args.tle) > 2:
        ap.error("give a TLE file or the two lines")
    for name, v in (("--epoch-t-s", args.epoch_t_s), ("--at-s", args.at_s)):
        if not (math.isfinite(v) and v >= 0.0):
            ap.error(f"{name} wants a finite number >= 0")
    if args.epoch_jd is not None and not (math.isfinite(args.epoch_jd) and
                                          2400000.5 <= args.epoch_jd <= 2600000.5):
        ap.error("--epoch-jd wants a Julian date in [2400000.5, 2600000.5]")
    try:
        tle = parse_tle(*read_lines(args.tle))
        if 2.0 * math.pi / brouwer_mean_motion(tle["n_rev_day"], tle["ecc"], tle["inc_deg"]) \
                >= 225.0 * 60.0:
            raise TleError("TLE: period >= 225 min (deep space): not a low-Earth orbit")
        el = uplink_elements(tle, args.epoch_jd, float(math.floor(args.epoch_t_s)))
        rows = param_rows()
    except (TleError, OSError) as e:
        print(f"tle_uplink: {e}", file=sys.stderr)
        return 1
    bad = range_error(el, rows)
    if bad:
        print(f"tle_uplink: {bad}", file=sys.stderr)
        return 1
    if args.format in ("scn", "both"):
        for k, v in el.items():
            print(f"fw.orbit.{k:<14s}= {fmt(v)} {rows[k][0]}")
    if args.format in ("sil", "both"):
        print(f"--command-params {args.at_s:g}:" + ",".join(f"orbit.{k}={fmt(v)}"
                                                            for k, v in el.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
