"""Gain design of law (7) for paper 000's Fig. 2 case (tools/adcs_harness/report/report.py section 3), pure and
testable alone (tests/py/test_report_gains.py):

- design_gains() / damping_ratio(): pole placement on the orbit-averaged constant model of one
  axis (the naive design; the report shows it fails);
- linear_periodic_matrix() / floquet_multiplier(): the periodic small-angle model over one
  orbit and the spectral radius of its monodromy matrix (per-orbit contraction);
- floquet_grid(), stable_candidates(), pick_flown(), floquet_design(): the design used.  A
  sqrt(2)-step grid of (k_S, k_omega); candidates = the lowest multipliers whose four grid
  neighbours are stable too; each is flown with the plant by a caller-given function (the
  capture is nonlinear), and the captured one with the smallest final error is chosen.
"""
from __future__ import annotations

import math

import numpy as np

from adcs_harness.report.report_calc import EARTH_R, paper_dipole_b_O

# The design grid: k_S up to 4e-3 N m (the paper's), k_omega from 5e-3 N m s, steps sqrt(2)
KS_GRID = [1e-6 * 2 ** (k / 2) for k in range(2, 25)]
KW_GRID = [0.005 * 2 ** (k / 2) for k in range(0, 18)]


def design_gains(J: float, p_min: float, zeta: float, s0: float, b_min: float, l_max: float,
                 margin: float = 0.5) -> dict:
    """Pole placement for law (7) on the orbit-averaged small-angle dynamics of one axis,
        J theta'' = -p (k_w theta' + 2 k_S theta)   (S ~ 2 theta, torque = -P (k_S S + k_w w))
    i.e. omega_n^2 = 2 p k_S / J, 2 zeta omega_n = p k_w / J, p = the weakest axis' mean
    projection.  k_S is set so that the attitude term alone needs margin * l_max at the
    initial |S| = s0 in the weakest field b_min (the law stays linear, not bang-bang)."""
    k_s = margin * l_max * b_min / s0
    wn = math.sqrt(2.0 * p_min * k_s / J)
    k_w = 2.0 * zeta * wn * J / p_min
    return {"k_s": k_s, "k_w": k_w, "omega_n": wn, "zeta": zeta, "p_min": p_min,
            "settle_s": 4.0 / (zeta * wn)}


def damping_ratio(J: float, p: float, k_s: float, k_w: float) -> tuple[float, float]:
    """(omega_n, zeta) of the averaged axis for given gains (inverse of design_gains)."""
    wn = math.sqrt(2.0 * p * k_s / J)
    return wn, p * k_w / (2.0 * J * wn)



def linear_periodic_matrix(J: float, w0: float, k_s: float, k_w: float, u: float,
                           inc: float = math.pi / 2) -> np.ndarray:
    """A(u) of the small-angle law (7) dynamics about the orbital frame, isotropic J, x = [theta, w]:
        theta' = w ;  J w' = -P(u) (2 k_S theta + k_w w) + J w x w0_O
    (S ~ 2 theta; the last term is the orbital-frame coupling that law (6) cancels with
    J W A omega0 and law (7) omits; P(u) = I - b b^T of the direct dipole; no gravity
    gradient for isotropic J)."""
    b = paper_dipole_b_O(1.0, EARTH_R, u, inc)
    b = b / np.linalg.norm(b)
    P = np.eye(3) - np.outer(b, b)
    w0v = np.array([0.0, 0.0, -w0])
    # w x w0 = -skew(w0) w
    sk = np.array([[0.0, -w0v[2], w0v[1]], [w0v[2], 0.0, -w0v[0]], [-w0v[1], w0v[0], 0.0]])
    A = np.zeros((6, 6))
    A[:3, 3:] = np.eye(3)
    A[3:, :3] = -2.0 * k_s * P / J
    A[3:, 3:] = -k_w * P / J - sk
    return A


def floquet_multiplier(J: float, w0: float, k_s: float, k_w: float, n: int = 2000,
                       inc: float = math.pi / 2) -> float:
    """Spectral radius of the one-orbit monodromy matrix of linear_periodic_matrix (RK4 with
    n steps per orbit): < 1 = the linearized closed loop converges, and by that factor per
    orbit."""
    T = 2.0 * math.pi / w0
    h = T / n
    Phi = np.eye(6)
    for k in range(n):
        t = k * h
        A1 = linear_periodic_matrix(J, w0, k_s, k_w, w0 * t, inc)
        A2 = linear_periodic_matrix(J, w0, k_s, k_w, w0 * (t + h / 2), inc)
        A4 = linear_periodic_matrix(J, w0, k_s, k_w, w0 * (t + h), inc)
        k1 = A1 @ Phi
        k2 = A2 @ (Phi + h / 2 * k1)
        k3 = A2 @ (Phi + h / 2 * k2)
        k4 = A4 @ (Phi + h * k3)
        Phi = Phi + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return float(np.max(np.abs(np.linalg.eigvals(Phi))))


def floquet_grid(J: float, w0: float, ks_grid, kw_grid, n: int = 600) -> np.ndarray:
    """rho[i, j] = floquet_multiplier for (ks_grid[i], kw_grid[j])."""
    return np.array([[floquet_multiplier(J, w0, ks, kw, n=n) for kw in kw_grid] for ks in ks_grid])


def stable_candidates(rho) -> list:
    """(rho, i, j) of the interior grid points whose four neighbours (i +- 1, j +- 1) all have
    rho < 1, lowest rho first (a stable point in a stable neighbourhood: robust to a gain
    error of sqrt 2)."""
    rho = np.asarray(rho)
    cand = []
    for i in range(1, rho.shape[0] - 1):
        for j in range(1, rho.shape[1] - 1):
            nb = max(rho[i - 1, j], rho[i + 1, j], rho[i, j - 1], rho[i, j + 1])
            if nb < 1.0:
                cand.append((rho[i, j], i, j))
    cand.sort()
    return cand


def pick_flown(flown: list) -> dict:
    """The captured candidate with the smallest final error; if none captured, the one with
    the smallest final error.  flown: dicts with 'captured' and 'final_error_deg'."""
    if not flown:
        raise ValueError("no candidate was flown")
    cap = [c for c in flown if c["captured"]]
    return min(cap or flown, key=lambda c: c["final_error_deg"])


def floquet_design(J: float, w0: float, fly, n_candidates: int, ks_grid=KS_GRID, kw_grid=KW_GRID,
                   n: int = 600) -> dict:
    """The Floquet-guided design.  fly(i, j, k_s, k_w) flies one pair with the plant and
    returns its figures (at least 'captured' and 'final_error_deg').  Returns the grid, rho,
    the flown candidates (their figures plus k_s, k_w, floquet, i, j) and the pick."""
    rho = floquet_grid(J, w0, ks_grid, kw_grid, n)
    cand = stable_candidates(rho)
    if not cand:
        raise ValueError("no stable gain pair with stable neighbours on the Floquet grid")
    flown = []
    for r_, i, j in cand[:n_candidates]:
        st = fly(i, j, ks_grid[i], kw_grid[j])
        flown.append({"k_s": ks_grid[i], "k_w": kw_grid[j], "floquet": float(r_), "i": i, "j": j,
                      **{k: st[k] for k in ("final_error_deg", "max_error_last_quarter_deg",
                                            "captured", "capture_time_s")}})
    return {"ks_grid": list(ks_grid), "kw_grid": list(kw_grid), "rho": rho, "flown": flown,
            "pick": pick_flown(flown)}
