"""tools/adcs_harness/report/report_gains.py (the report's gain design of law (7)) against truth it did not
produce:
- pole placement: the roots of the averaged axis' characteristic polynomial (numpy.roots)
  have the designed damping ratio and natural frequency;
- the Floquet multiplier: against scipy's solve_ivp of the same periodic system, against the
  matrix exponential (scipy.linalg.expm) where the system is constant (equatorial orbit: the
  field stays along the orbit normal), and the undamped case (marginal, |rho| = 1);
- candidate selection and the pick: hand-built grids and flight results with known answers;
- the design's chosen pair contracts per orbit by the solve_ivp monodromy too.
"""
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from adcs_harness.report import report_calc as rc
from adcs_harness.report import report_gains as rg

W0 = math.sqrt(rc.EARTH_MU / (rc.EARTH_R + 550e3) ** 3)
J = 20.0


def monodromy_ivp(J, w0, ks, kw, inc=math.pi / 2):
    T = 2 * math.pi / w0

    def f(t, y):
        return (rg.linear_periodic_matrix(J, w0, ks, kw, w0 * t, inc) @ y.reshape(6, 6)).ravel()

    sol = solve_ivp(f, (0, T), np.eye(6).ravel(), rtol=1e-10, atol=1e-12, method="DOP853")
    return sol.y[:, -1].reshape(6, 6)


# ---- pole placement ----------------------------------------------------------------------

@pytest.mark.parametrize("p,zeta,s0,b_min,l_max", [(1 / 3, 0.7, 0.35, 2.4e-5, 7.0),
                                                    (2 / 3, 0.3, 0.1, 5e-5, 1.66)])
def test_design_gains_poles_have_the_designed_damping(p, zeta, s0, b_min, l_max):
    d = rg.design_gains(J, p, zeta, s0, b_min, l_max)
    # J theta'' + p k_w theta' + 2 p k_S theta = 0
    s = np.roots([J, p * d["k_w"], 2 * p * d["k_s"]])
    assert np.all(s.real < 0)
    assert abs(s[0]) == pytest.approx(d["omega_n"], rel=1e-9)
    assert -s[0].real / abs(s[0]) == pytest.approx(zeta, rel=1e-9)
    # the attitude term alone needs half the dipole at the initial error in the weakest field
    assert d["k_s"] * s0 / b_min == pytest.approx(0.5 * l_max)
    wn, z = rg.damping_ratio(J, p, d["k_s"], d["k_w"])
    assert wn == pytest.approx(d["omega_n"]) and z == pytest.approx(zeta)


# ---- Floquet multiplier ------------------------------------------------------------------

def test_floquet_against_solve_ivp():
    ks, kw = 1.6e-5, 0.113
    rho = rg.floquet_multiplier(J, W0, ks, kw, n=1500)
    rho_ref = np.max(np.abs(np.linalg.eigvals(monodromy_ivp(J, W0, ks, kw))))
    assert rho == pytest.approx(rho_ref, rel=1e-4)
    assert rho < 1.0


def test_floquet_constant_system_against_matrix_exponential():
    # equatorial orbit: b along the normal at every u, so A is constant and the monodromy
    # matrix is expm(A T); the axis along b gets no torque (a double integrator: rho = 1)
    ks, kw = 4e-5, 0.2
    A = rg.linear_periodic_matrix(J, W0, ks, kw, 0.0, inc=0.0)
    assert np.allclose(A, rg.linear_periodic_matrix(J, W0, ks, kw, 1.234, inc=0.0))
    T = 2 * math.pi / W0
    rho_ref = np.max(np.abs(np.linalg.eigvals(expm(A * T))))
    assert rg.floquet_multiplier(J, W0, ks, kw, n=1500, inc=0.0) == pytest.approx(rho_ref, rel=1e-6)
    assert rho_ref == pytest.approx(1.0, abs=1e-6)


def test_floquet_undamped_is_marginal_and_paper_gains_unstable():
    assert rg.floquet_multiplier(J, W0, 0.0, 0.0, n=800) == pytest.approx(1.0, abs=1e-6)
    assert rg.floquet_multiplier(J, W0, 0.004, 0.01, n=800) > 10.0


# ---- candidates and the pick -------------------------------------------------------------

def test_stable_candidates_need_four_stable_neighbours():
    rho = np.full((5, 6), 2.0)
    rho[1:4, 1:4] = 0.5          # a stable 3 x 3 island: only its centre has 4 stable neighbours
    rho[2, 2] = 0.3
    rho[1, 4] = 0.1              # stable but next to the unstable edge: never a candidate
    rho[3, 2] = 0.05             # its lower neighbour (4, 2) is unstable: not a candidate either
    assert rg.stable_candidates(rho) == [(0.3, 2, 2)]
    rho[2, 4] = 0.9              # now (2, 3)'s right neighbour is stable; (2, 3) has rho 0.5
    assert rg.stable_candidates(rho) == [(0.3, 2, 2), (0.5, 2, 3)]
    assert rg.stable_candidates(np.full((4, 4), 1.0)) == []   # rho = 1 is not stable


def test_pick_prefers_captured_then_smallest_final_error():
    flown = [{"captured": False, "final_error_deg": 0.1, "i": 0},
             {"captured": True, "final_error_deg": 3.0, "i": 1},
             {"captured": True, "final_error_deg": 2.0, "i": 2}]
    assert rg.pick_flown(flown)["i"] == 2
    assert rg.pick_flown([dict(c, captured=False) for c in flown])["i"] == 0
    with pytest.raises(ValueError):
        rg.pick_flown([])


def test_floquet_design_flies_the_lowest_candidates_and_contracts():
    ks_grid = [2e-6, 4e-6, 8e-6, 1.6e-5, 3.2e-5]
    kw_grid = [0.03, 0.06, 0.12, 0.24, 0.48]
    calls = []

    def fly(i, j, ks, kw):
        calls.append((i, j))
        # a fake plant: captures everything, the error grows with k_S (so the pick is known)
        return {"final_error_deg": ks * 1e5, "max_error_last_quarter_deg": 1.0,
                "captured": True, "capture_time_s": 100.0}

    d = rg.floquet_design(J, W0, fly, 3, ks_grid, kw_grid, n=400)
    cand = rg.stable_candidates(d["rho"])
    assert calls == [(i, j) for _, i, j in cand[:3]] and len(calls) == min(3, len(cand)) > 0
    assert [(c["i"], c["j"]) for c in d["flown"]] == calls
    assert d["pick"]["k_s"] == min(ks_grid[i] for i, _ in calls)
    # the chosen pair converges by the independent integrator too
    M = monodromy_ivp(J, W0, d["pick"]["k_s"], d["pick"]["k_w"])
    assert np.max(np.abs(np.linalg.eigvals(M))) < 1.0
    with pytest.raises(ValueError):
        rg.floquet_design(J, W0, fly, 3, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], n=50)
