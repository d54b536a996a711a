"""The report's own computations (tools/adcs_harness/report/report.py), kept pure so tests/py/test_report.py can
check them against independent numerics:

- time_optimal_bound(): minimum time of a rest-to-rest eigenaxis slew through a first-order
  wheel motor with a voltage and a rate limit (closed form + a 1-D monotone root solve);
- paper_dipole_b_O(), mean_projection(): the paper's direct dipole in the orbital frame and the
  orbit mean of the projection (I - b b^T) that law (7) applies to the wanted torque
  (the gain design itself is tools/adcs_harness/report/report_gains.py);
- dimensionless_mismatch(): full scale vs model in tau = omega0 t;
- derive_scenario(): a shipped .scn with keys replaced/added (the variants under out/report).
"""
from __future__ import annotations

import math
import re

import numpy as np

EARTH_MU = 3.986004418e14   # [m^3/s^2] as sim/plant/orbit.h
EARTH_R = 6371.0e3          # [m] papers' mean radius (sim/plant: EARTH_R_MEAN_M)


# ---- paper 001: time-optimal bound ------------------------------------------------------

def _bang_bang_angle(t_a: float, w: float, tg: float) -> float:
    """Angle turned by full accel for t_a then full brake to rest (no rate limit)."""
    x = w * (1.0 - math.exp(-t_a / tg))                      # rate at the switch
    phi_a = w * (t_a - tg * (1.0 - math.exp(-t_a / tg)))
    t_b = tg * math.log((x + w) / w)
    phi_b = -w * t_b + tg * x
    return phi_a + phi_b


def time_optimal_bound(phi0: float, w_inf: float, tg: float, rate_max: float) -> dict:
    """Minimum time to turn phi0 [rad] rest-to-rest for  T_g phi'' + phi' = w_inf u, |u| <= 1,
    |phi'| <= rate_max.  Pontryagin: u = +1, (coast at rate_max with u = rate_max / w_inf if the
    limit is reached), u = -1 to rest; the switching function has one zero (real eigenvalues).
    w_inf = mu I_M U_max / D (D = |(I e)_s| of the major axis) is the rate the major wheel's
    full voltage would reach.  Returns t_accel, t_coast, t_brake, T and the peak rate."""
    for n, v in (("phi0", phi0), ("w_inf", w_inf), ("tg", tg), ("rate_max", rate_max)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
            raise ValueError(f"{n} must be a finite number > 0, got {v!r}")
    if rate_max < w_inf:
        t_a = -tg * math.log(1.0 - rate_max / w_inf)
        phi_a = w_inf * (t_a - tg * (1.0 - math.exp(-t_a / tg)))
        t_b = tg * math.log((rate_max + w_inf) / w_inf)
        phi_b = -w_inf * t_b + tg * rate_max
        if phi_a + phi_b <= phi0:
            t_c = (phi0 - phi_a - phi_b) / rate_max
            return {"t_accel": t_a, "t_coast": t_c, "t_brake": t_b, "T": t_a + t_c + t_b,
                    "peak_rate": rate_max, "rate_limited": True}
    # no coast: bisection on the switch time (the angle grows monotonically with t_a)
    lo, hi = 0.0, 1.0
    while _bang_bang_angle(hi, w_inf, tg) < phi0:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _bang_bang_angle(mid, w_inf, tg) < phi0:
            lo = mid
        else:
            hi = mid
    t_a = 0.5 * (lo + hi)
    x = w_inf * (1.0 - math.exp(-t_a / tg))
    t_b = tg * math.log((x + w_inf) / w_inf)
    return {"t_accel": t_a, "t_coast": 0.0, "t_brake": t_b, "T": t_a + t_b, "peak_rate": x,
            "rate_limited": False}


# ---- paper 000: field, averaged projection, gain design ---------------------------------

def paper_dipole_b_O(b0: float, r: float, u, inc: float = math.pi / 2):
    """The paper's direct dipole in O (x along track, y radial, z = -normal), as
    sim/plant/geomag.c geomag_paper_dipole_O: b0 (R_E/r)^3 (cos u sin i, -2 sin u sin i, -cos i)."""
    u = np.asarray(u, dtype=float)
    s = b0 * (EARTH_R / r) ** 3
    return np.stack([s * np.cos(u) * math.sin(inc), -2.0 * s * np.sin(u) * math.sin(inc),
                     -s * math.cos(inc) * np.ones_like(u)], axis=-1)


def mean_projection(inc: float = math.pi / 2, n: int = 3600) -> np.ndarray:
    """Orbit mean of P = I - b b^T (b = unit field in O), the part of a wanted torque that
    law (7) can make, averaged over the argument of latitude."""
    u = np.linspace(0.0, 2.0 * math.pi, n, endpoint=False)
    b = paper_dipole_b_O(1.0, EARTH_R, u, inc)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    return np.eye(3) - np.einsum("ki,kj->ij", b, b) / n


# ---- similarity run: dimensionless comparison -------------------------------------------

def wrap_pi(x):
    return (np.asarray(x) + np.pi) % (2.0 * np.pi) - np.pi


def quat_angle_between(qa, qb):
    """Rotation angle [rad] between rows of two arrays of unit quaternions (scalar first)."""
    qa, qb = np.asarray(qa, dtype=float), np.asarray(qb, dtype=float)
    # relative rotation qa^* (x) qb; atan2 of its vector and scalar parts keeps small angles
    # exact (arccos of the dot product loses them below ~1e-4 rad)
    w = np.sum(qa * qb, axis=-1)
    v = (qa[..., :1] * qb[..., 1:] - qb[..., :1] * qa[..., 1:]
         - np.cross(qa[..., 1:], qb[..., 1:]))
    return 2.0 * np.arctan2(np.linalg.norm(v, axis=-1), np.abs(w))


def dimensionless_mismatch(tau_a, ya: dict, tau_b, yb: dict, tau_max: float) -> dict:
    """Compare two runs in tau on tau_a's grid up to tau_max (b interpolated linearly).
    ya/yb: 'alpha','beta','gamma' [rad], 'w' (N x 3, omega/omega0), 'q' (N x 4).
    Angles compared wrapped to (-pi, pi]; the attitude also as the rotation angle between the
    two quaternions (free of Euler singularities).  Returns the maxima and their sum set."""
    tau_a = np.asarray(tau_a)
    m = tau_a <= tau_max + 1e-12
    t = tau_a[m]
    if t.size < 2 or np.asarray(tau_b)[-1] < t[-1] - 1e-9:
        raise ValueError("run b does not cover tau_a's range")
    out = {}
    for k in ("alpha", "beta", "gamma"):
        # interpolate b's angle via its unwrapped form so a wrap inside a step is harmless
        bu = np.interp(t, tau_b, np.unwrap(yb[k]))
        out[f"max_d{k}_rad"] = float(np.max(np.abs(wrap_pi(np.asarray(ya[k])[m] - bu))))
    wb = np.stack([np.interp(t, tau_b, np.asarray(yb["w"])[:, i]) for i in range(3)], axis=1)
    out["max_domega_over_omega0"] = float(np.max(np.abs(np.asarray(ya["w"])[m] - wb)))
    qb = np.stack([np.interp(t, tau_b, np.asarray(yb["q"])[:, i]) for i in range(4)], axis=1)
    qb /= np.linalg.norm(qb, axis=1, keepdims=True)
    out["max_attitude_rad"] = float(np.max(quat_angle_between(np.asarray(ya["q"])[m], qb)))
    out["max_dimensionless_mismatch"] = max(out["max_dalpha_rad"], out["max_dbeta_rad"],
                                            out["max_dgamma_rad"], out["max_domega_over_omega0"],
                                            out["max_attitude_rad"])
    return out


# ---- scenario variants ------------------------------------------------------------------

_KEY = re.compile(r"^\s*([A-Za-z0-9_.]+)\s*=")


def derive_scenario(src_text: str, overrides: dict, drop=(), header: str = "") -> str:
    """src_text with every line whose key is in overrides or drop removed, then the overrides
    appended as `key = value` (value is the text with its unit).  Comments are kept."""
    lines = []
    for ln in src_text.splitlines():
        m = _KEY.match(ln)
        if m and (m.group(1) in overrides or m.group(1) in drop):
            lines.append("# (replaced by tools/adcs_harness/report/report.py) " + ln)
            continue
        lines.append(ln)
    out = ([f"# {h}" for h in header.splitlines()] if header else []) + lines
    out.append("")
    out.append("# --- tools/adcs_harness/report/report.py overrides ---")
    out += [f"{k} = {v}" for k, v in overrides.items()]
    return "\n".join(out) + "\n"


def orbit_radius_for_rate(w0: float) -> float:
    """[m] circular orbit radius with mean motion w0 (inverse of sqrt(mu / a^3))."""
    return (EARTH_MU / (w0 * w0)) ** (1.0 / 3.0)
