"""Independent scipy oracle for firmware/core/slew (paper 001 eigenaxis slew).

The C planner is compiled into a small shared library (the firmware sources plus a flat
shim) and driven through ctypes.  Truth comes from outside the planner:
- geometry of the xi frame from numpy (null space of the constraints (2.10));
- wheel momentum from conservation of angular momentum: H0 fixed in inertial space,
  so in body axes H(t) = Rot(e, -phi) H0 - (I e) phi'  (scipy Rotation);
- a rigid body with three first-order wheel motors, I w' + w x (I w + H) = -H',
  T_g H' + H = mu I_M U, integrated by solve_ivp with the planner's voltages U(t);
- the time-optimal bound of the single-axis equivalent (bang-coast-bang through the
  first-order motor), derived here in closed form.
"""
import ctypes
import subprocess
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[2]

SHIM = r"""
#include "core/slew/slew.h"
static SlewParams P;
static SlewPlan PL;
int shim_plan(const double *in, double *out)
{
    /* Paper 001's example motor and the flown tracking gains, set here: the oracle checks the
     * planner on the paper's model (t1 at the optimum: accel_min_s = 0), whatever the table
     * flies. */
    P.wheel_inertia = 0.15f; P.motor_tau_s = 3.33f; P.u_max_V = 24.0f;
    P.wheel_speed_max = 628.3185f; P.cycle_dt_s = 0.1f; P.accel_min_s = 0.0f;
    P.k_rate = 0.5f; P.k_att = 1.0f; P.rate_mean = 1u; P.att_err_max = 0.2f;
    P.done_att_rad = 0.2f * 0.017453293f; P.done_rate = 3.49e-4f;
    P.speed_gain = (float)in[0]; P.u_margin = (float)in[1]; P.brake = (uint8_t)in[2];
    P.rate_max = (float)in[3]; P.hdot_max = (float)in[4]; P.rotor_coupling = (uint8_t)in[15];
    AdcsStatus st = slew_plan(&P, (float)in[5],
        v3_make((float)in[6], (float)in[7], (float)in[8]),
        v3_make((float)in[9], (float)in[10], (float)in[11]),
        v3_make((float)in[12], (float)in[13], (float)in[14]), &PL);
    double o[] = {PL.t1, PL.t2, PL.T, PL.frac, PL.w_inf, PL.w_c, PL.u_peak_V, PL.phi0,
                  PL.e_B.v[0], PL.e_B.v[1], PL.e_B.v[2],
                  PL.beta_B.v[0], PL.beta_B.v[1], PL.beta_B.v[2],
                  PL.r_xi.m[0][0], PL.r_xi.m[1][0], PL.r_xi.m[2][0],
                  PL.r_xi.m[0][2], PL.r_xi.m[1][2], PL.r_xi.m[2][2],
                  PL.h0_xi.v[0], PL.h0_xi.v[1], PL.h0_xi.v[2],
                  (double)PL.flags, (double)PL.evals, PL.u_lim_V, PL.speed_peak, PL.phi_a,
                  P.speed_gain, P.wheel_inertia, P.motor_tau_s, P.u_max_V};
    for (unsigned k = 0; k < sizeof o / sizeof o[0]; k++) out[k] = o[k];
    return (int)st;
}
void shim_ref(double t, double *out)
{
    SlewRef r;
    slew_reference(&PL, (float)t, &r);
    double o[] = {r.phi, r.phi_dot, r.phi_ddot, r.h_B.v[0], r.h_B.v[1], r.h_B.v[2],
                  r.hdot_B.v[0], r.hdot_B.v[1], r.hdot_B.v[2],
                  r.u_ff_V.v[0], r.u_ff_V.v[1], r.u_ff_V.v[2], (double)r.segment};
    for (unsigned k = 0; k < sizeof o / sizeof o[0]; k++) out[k] = o[k];
}
"""

PHI0 = np.deg2rad(100.0)
E_PAPER = np.array([-0.8, 0.33, 0.47])
H0 = np.array([20.0, 0.0, 0.0])
INERTIA = np.array([50.0, 70.0, 90.0])
MU_DEFAULT = 6000.0 * 2.0 * np.pi / 60.0 / 24.0  # the documented default, rad/s/V


@pytest.fixture(scope="module")
def lib(tmp_path_factory):
    d = tmp_path_factory.mktemp("slew")
    (d / "shim.c").write_text(SHIM)
    so = d / "shim.so"
    cmd = ["gcc", "-std=c99", "-O2", "-fPIC", "-shared", f"-I{ROOT / 'firmware'}",
           str(d / "shim.c"), str(ROOT / "firmware/core/slew/slew.c"),
           str(ROOT / "firmware/core/math/adcs_math.c"), "-lm", "-o", str(so)]
    subprocess.run(cmd, check=True)
    L = ctypes.CDLL(str(so))
    L.shim_plan.argtypes = [ctypes.POINTER(ctypes.c_double), ctypes.POINTER(ctypes.c_double)]
    L.shim_ref.argtypes = [ctypes.c_double, ctypes.POINTER(ctypes.c_double)]
    return L


class Plan:
    def __init__(self, lib, mu=MU_DEFAULT, margin=0.05, brake=0, rate=0.08, hdot_max=0.0,
                 phi0=PHI0, e=E_PAPER, h0=H0, inertia=INERTIA, coupling=1):
        self.lib = lib
        self.coupling = coupling
        a = (ctypes.c_double * 16)(mu, margin, brake, rate, hdot_max, phi0, *e, *h0, *inertia,
                                   coupling)
        o = (ctypes.c_double * 40)()
        self.status = lib.shim_plan(a, o)
        o = np.array(o[:32])
        self.t1, self.t2, self.T, self.frac, self.w_inf, self.w_c, self.u_peak = o[:7]
        self.phi0 = o[7]
        self.e, self.beta, self.gamma, self.mu = o[8:11], o[11:14], o[14:17], o[17:20]
        self.h0_xi = o[20:23]
        self.flags, self.evals, self.u_lim, self.speed_peak = int(o[23]), o[24], o[25], o[26]
        self.mu_gain, self.i_m, self.tg, self.u_max = o[28:32]
        self.h0 = np.asarray(h0, float)
        self.inertia = np.asarray(inertia, float)
        self._buf = (ctypes.c_double * 16)()

    def ref(self, t):
        self.lib.shim_ref(float(t), self._buf)
        o = np.array(self._buf[:13])
        return {"phi": o[0], "phid": o[1], "phidd": o[2], "h": o[3:6], "hdot": o[6:9],
                "u": o[9:12], "seg": int(o[12])}

    def segments(self, t_end):
        b = [0.0, self.t1, self.t2, self.T, t_end]
        return [(b[k], b[k + 1]) for k in range(4) if b[k + 1] > b[k]]


def plant_rhs(plan, t_eval_of, physical=True):
    """Rigid body + three first-order wheel motors, voltages from the C plan.
    h = I_M Omega (rotor speed relative to the body), I = inertia with the wheels locked.
    physical: the motor torque tau = (mu I_M U - h)/T_g drives the rotor's ABSOLUTE rate,
    I_M (Omega' + w'_s) = tau, so (I - I_M) w' = -w x (I w + h) - tau and h' = tau - I_M w'.
    Otherwise (2.3) literally: h' = tau, I w' = -w x (I w + h) - h'."""
    inertia, mu_im, tg, i_m = plan.inertia, plan.mu_gain * plan.i_m, plan.tg, plan.i_m

    def f(t, x):
        c = x[:9].reshape(3, 3)
        w, h = x[9:12], x[12:15]
        u = plan.ref(t_eval_of(t))["u"]
        tau = (mu_im * u - h) / tg
        if physical:
            wdot = (-np.cross(w, inertia * w + h) - tau) / (inertia - i_m)
            hdot = tau - i_m * wdot
        else:
            hdot = tau
            wdot = (-np.cross(w, inertia * w + h) - hdot) / inertia
        cdot = -np.cross(w[:, None], c, axis=0)  # dC_BN/dt = -[w x] C_BN
        return np.concatenate([cdot.ravel(), wdot, hdot])
    return f


def simulate(plan, t_extra=5.0, u_override=None, rtol=1e-9, physical=True):
    """Integrate segment by segment (U is discontinuous at the switch times)."""
    x = np.concatenate([np.eye(3).ravel(), np.zeros(3), plan.h0])
    wmax_off_axis = 0.0
    for (a, b) in plan.segments(plan.T + t_extra):
        eps = 1e-5 * max(1.0, b)

        def t_in(t, a=a, b=b, eps=eps):
            return min(max(t, a + eps), b - eps) if b - a > 4 * eps else 0.5 * (a + b)
        rhs = plant_rhs(plan, t_in, physical)
        if u_override is not None:
            rhs = u_override(rhs, a, b)
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=rtol, atol=rtol * 0.1,
                        dense_output=False, t_eval=np.linspace(a, b, 50))
        assert sol.success
        w = sol.y[9:12]
        along = plan.e @ w
        off = np.linalg.norm(w - np.outer(plan.e, along), axis=0)
        wmax_off_axis = max(wmax_off_axis, off.max())
        x = sol.y[:, -1]
    return x, wmax_off_axis


def final_error_deg(plan, x):
    c = x[:9].reshape(3, 3)
    c_target = Rotation.from_rotvec(plan.e * plan.phi0).as_matrix().T  # passive dcm_BN
    err = Rotation.from_matrix(c @ c_target.T).magnitude()
    return np.rad2deg(err)


def time_optimal_bound(phi0, d_major, mu_im_u, tg, rate_max):
    """Single-axis equivalent, bang-coast-bang through T_g H' + H = mu I_M U with |U| <= U_ms
    on the major wheel (D = |(I e)_s|): accelerate at +U_ms, coast at the rate limit, brake at
    -U_ms.  w_inf = mu I_M U_ms / D; x = w_c / w_inf."""
    w_inf = mu_im_u / d_major
    x = rate_max / w_inf
    if x < 1.0:
        ang = tg * w_inf * (-np.log1p(-x) - x + x - np.log1p(x))
        if ang <= phi0:
            return tg * (-np.log1p(-x) + np.log1p(x)) + (phi0 - ang) / rate_max
    x = np.sqrt(1.0 - np.exp(-phi0 / (tg * w_inf)))
    return tg * (-np.log1p(-x) + np.log1p(x))


def test_geometry_matches_numpy_and_paper(lib):
    p = Plan(lib)
    assert p.status == 0
    e = E_PAPER / np.linalg.norm(E_PAPER)
    np.testing.assert_allclose(p.e, e, atol=1e-6)
    beta = INERTIA * e / np.linalg.norm(INERTIA * e)
    np.testing.assert_allclose(p.beta, beta, atol=1e-6)
    # (2.10): gamma _|_ e, unit, in the plane of e and H0: null space of [e; e x e_H0].
    n = np.cross(e, H0 / np.linalg.norm(H0))
    gamma = np.linalg.svd(np.vstack([e, n]))[2][-1]
    gamma *= np.sign(gamma @ H0)
    np.testing.assert_allclose(p.gamma, gamma, atol=2e-6)
    np.testing.assert_allclose(p.mu, np.cross(gamma, e), atol=2e-6)
    R = np.column_stack([p.gamma, p.e, p.mu])
    np.testing.assert_allclose(R.T @ R, np.eye(3), atol=3e-6)
    np.testing.assert_allclose(p.h0_xi, R.T @ H0, atol=1e-4)
    # The paper's values, within its two-digit rounding.
    np.testing.assert_allclose(p.beta, [-0.64, 0.37, 0.68], atol=0.006)
    np.testing.assert_allclose(p.gamma, [0.58, 0.47, 0.66], atol=0.006)
    np.testing.assert_allclose(p.mu, [0.0, -0.80, 0.57], atol=0.02)  # -0.818: see below
    np.testing.assert_allclose(p.h0_xi, [11.6, -16.0, 0.0], atol=0.3)


def test_paper_rounding_inconsistencies_documented():
    """Where the paper's printed numbers come from (physics wins in the firmware):
    - mu_2 = -0.80 and H0_xi2 = -16 follow from the UNnormalized axis (-0.8, 0.33, 0.47)
      (|v| = 0.985); the unit axis gives -0.818 and -16.25.
    - the paper's R^-1 is neither R^T nor the inverse of its own rounded R (both agree
      within 0.03, the printed matrix is up to 0.07 off): a misprint; R^-1 = R^T is used."""
    v = E_PAPER
    gamma_p = np.array([0.58, 0.47, 0.66])
    assert H0 @ v == pytest.approx(-16.0, abs=1e-12)
    assert np.cross(gamma_p, v)[1] == pytest.approx(-0.80, abs=0.01)
    e = v / np.linalg.norm(v)
    assert H0 @ e == pytest.approx(-16.25, abs=0.01)
    R_paper = np.array([[0.58, -0.8, 0], [0.47, 0.33, -0.8], [0.66, 0.47, 0.57]])
    Rinv_paper = np.array([[0.59, 0.53, 0.63], [-0.83, 0.27, 0.54], [0, -0.83, 0.59]])
    np.testing.assert_allclose(np.linalg.inv(R_paper), R_paper.T, atol=0.035)
    assert np.abs(Rinv_paper - R_paper.T).max() > 0.05
    assert np.abs(Rinv_paper - np.linalg.inv(R_paper)).max() > 0.05


def test_groups_II_III_closed_form_is_the_physical_solution():
    """(2.12) solves H' = -w x H (H0 fixed inertially); (2.11) as printed does not."""
    a, phid = 11.66, 0.08
    phi = np.linspace(0.0, PHI0, 50)
    h1, h3 = a * np.cos(phi), a * np.sin(phi)           # H_xi1 = H0_xi1 + H_III, H_xi3 = H_II
    dh1, dh3 = -a * np.sin(phi) * phid, a * np.cos(phi) * phid  # (2.13)
    w = np.array([0.0, phid, 0.0])
    phys = -np.cross(np.broadcast_to(w, (50, 3)), np.column_stack([h1, -16.25 + 0 * phi, h3]))
    np.testing.assert_allclose(dh1, phys[:, 0], atol=1e-12)
    np.testing.assert_allclose(dh3, phys[:, 2], atol=1e-12)
    printed_dh3 = -phid * (a - (h1 - a))  # -(dH_II/dt) = w (H0_xi1 - H_III) as printed
    assert np.abs(printed_dh3 - dh3).max() > 0.5


@pytest.mark.parametrize("brake", [0, 1])
def test_reference_is_momentum_conservation(lib, brake):
    p = Plan(lib, brake=brake)
    mu_im = p.mu_gain * p.i_m
    ts = np.linspace(0.0, p.T + 1.0, 700)
    for t in ts:
        r = p.ref(t)
        h_true = Rotation.from_rotvec(-p.e * r["phi"]).apply(p.h0) - p.inertia * p.e * r["phid"]
        np.testing.assert_allclose(r["h"], h_true, atol=2e-4)
        # exact inverse of (2.3) on every segment, coast included (+ the rotor's I_M w')
        tau = r["hdot"] + p.i_m * p.e * r["phidd"]
        np.testing.assert_allclose(r["u"], (p.tg * tau + r["h"]) / mu_im, atol=2e-4)
    # H' is the derivative of H (central differences inside segments)
    # (dt = 10 ms: the reference is float, t has a 2e-6 s ulp at 20 s)
    for t in np.linspace(0.01, p.T - 0.01, 300):
        if any(abs(t - b) < 2e-2 for b in (p.t1, p.t2)):
            continue
        dt = 1e-2
        dh = (p.ref(t + dt)["h"] - p.ref(t - dt)["h"]) / (2 * dt)
        np.testing.assert_allclose(p.ref(t)["hdot"], dh, atol=2e-3, rtol=2e-3)
    # phi'(t) integrates to phi(t)
    ts = np.linspace(0.0, p.T, 20001)
    phid = np.array([p.ref(t)["phid"] for t in ts])
    phi_int = np.concatenate([[0.0], np.cumsum(0.5 * (phid[1:] + phid[:-1]) * np.diff(ts))])
    phi_c = np.array([p.ref(t)["phi"] for t in ts])
    assert np.abs(phi_int - phi_c).max() < 1e-4
    assert p.ref(p.T + 1.0)["phi"] == pytest.approx(PHI0, abs=1e-6)


@pytest.mark.parametrize("brake", [0, 1])
def test_open_loop_slew_reaches_target_within_voltage(lib, brake):
    p = Plan(lib, brake=brake)
    assert p.status == 0
    x, off_axis = simulate(p)
    err = final_error_deg(p, x)
    w_end = np.linalg.norm(x[9:12])
    # every voltage on a dense grid (the plan's own check only samples)
    ts = np.linspace(0.0, p.T + 1.0, 20001)
    u_peak = max(np.abs(p.ref(t)["u"]).max() for t in ts)
    print(f"brake={brake}: T={p.T:.3f} s f={p.frac:.3f} final error {err:.2e} deg, "
          f"|w_end| {w_end:.2e} rad/s, off-axis rate {off_axis:.2e} rad/s, peak |U| {u_peak:.3f} V")
    assert err < 0.02
    assert w_end < 1e-4
    assert off_axis < 2e-4          # eigenaxis: the rate stays along e
    assert u_peak <= 24.0
    assert u_peak <= p.u_lim + 0.02
    # the body is at rest and the wheels hold the rotated H0
    h_end = Rotation.from_rotvec(-p.e * PHI0).apply(H0)
    np.testing.assert_allclose(x[12:15], h_end, atol=2e-3)


def test_zero_coast_voltage_of_the_paper_fails(lib):
    """The paper's 'coast voltage can be taken as zero' lets the wheels spin down through
    (2.3) and dumps their momentum into the body: the slew misses by degrees."""
    p = Plan(lib)

    def zero_on_coast(rhs, a, b):
        if abs(a - p.t1) > 1e-9 or abs(b - p.t2) > 1e-9:
            return rhs
        mu_im = p.mu_gain * p.i_m

        def f(t, x):
            d = rhs(t, x)
            # replace the motor term with U^I = 0 (keep groups II/III exact)
            u = p.ref(t)["u"]
            u_grp1 = -(p.inertia * p.e) * p.w_c / mu_im
            tau = (mu_im * (u - u_grp1) - x[12:15]) / p.tg
            w = x[9:12]
            d[9:12] = (-np.cross(w, p.inertia * w + x[12:15]) - tau) / (p.inertia - p.i_m)
            d[12:15] = tau - p.i_m * d[9:12]
            return d
        return f
    x, _ = simulate(p, u_override=zero_on_coast, rtol=1e-5)
    err = final_error_deg(p, x)
    print(f"paper's zero coast voltage: final error {err:.1f} deg")
    assert err > 5.0


def test_replan_keeps_voltage_and_reports_reduction(lib):
    # With no feedback margin and a weaker motor the acceleration fraction must drop.
    p = Plan(lib, mu=8.73, margin=0.0)
    assert p.status == 0
    assert p.flags & 2  # SLEW_PLAN_REDUCED_ACC
    assert 0.05 < p.frac < 1.0
    ts = np.linspace(0.0, p.T, 20001)
    assert max(np.abs(p.ref(t)["u"]).max() for t in ts) <= 24.0
    # Without H0 the full fraction is feasible at the same limits.
    q = Plan(lib, mu=8.73, margin=0.0, h0=(0.0, 0.0, 0.0))
    assert q.frac == pytest.approx(1.0) and not q.flags & 2
    # H0 beyond what 24 V can hold is reported, not planned.
    r = Plan(lib, mu=8.73, margin=0.0, h0=(40.0, 0.0, 0.0))
    assert r.status == -3 and r.T == 0.0


def test_slew_time_against_time_optimal_bound(lib):
    d = np.abs(INERTIA * E_PAPER / np.linalg.norm(E_PAPER)).max()
    for brake in (0, 1):
        p = Plan(lib, brake=brake)
        bound = time_optimal_bound(PHI0, d, p.mu_gain * p.i_m * p.u_max, p.tg, 0.08)
        print(f"brake={brake}: slew T = {p.T:.3f} s, time-optimal bound = {bound:.3f} s, "
              f"ratio {p.T / bound:.4f}")
        assert p.T >= bound - 1e-3          # a bound is a bound
        assert p.T <= 1.01 * bound          # the example is rate-limited: within 1 %
    # With H0 = 0, no margin and bang-bang braking the plan IS the bound; the paper's
    # mirrored braking is measurably slower when acceleration matters (weak motor).
    for mu in (MU_DEFAULT, 2.0):
        q = Plan(lib, mu=mu, margin=0.0, brake=1, h0=(0.0, 0.0, 0.0))
        bound = time_optimal_bound(PHI0, d, q.mu_gain * q.i_m * q.u_max, q.tg, 0.08)
        assert q.T == pytest.approx(bound, rel=2e-4)
    m = Plan(lib, mu=2.0, margin=0.0, brake=0, h0=(0.0, 0.0, 0.0))
    bound = time_optimal_bound(PHI0, d, m.mu_gain * m.i_m * m.u_max, m.tg, 0.08)
    print(f"weak motor mu=2: mirrored T = {m.T:.3f} s vs bound {bound:.3f} s")
    assert m.T > 1.005 * bound  # 23.74 s against 23.47 s


def test_default_speed_gain_within_wheel_limit(lib):
    p = Plan(lib)
    omega_max = 6000.0 * 2.0 * np.pi / 60.0
    assert p.mu_gain * p.u_max <= omega_max * (1 + 1e-6)
    assert np.abs(H0).max() / p.i_m < omega_max  # 133 rad/s, 1273 rpm
    assert p.speed_peak < omega_max


def test_rotor_coupling_choice(lib):
    """(2.3) taken literally ignores that the motor also carries the rotor along with the
    body (I_M w').  The literal plan is exact on a literal plant, but on the physical
    gyrostat (the project's plant) it misses; the default plan (rotor_coupling = 1) does not."""
    lit = Plan(lib, coupling=0)
    x, _ = simulate(lit, physical=False)
    err_lit_on_lit = final_error_deg(lit, x)
    x, _ = simulate(lit, physical=True)
    err_lit_on_phys = final_error_deg(lit, x)
    phys = Plan(lib, coupling=1)
    x, _ = simulate(phys, physical=True)
    err_phys = final_error_deg(phys, x)
    print(f"literal (2.3) plan: {err_lit_on_lit:.2e} deg on a literal plant, "
          f"{err_lit_on_phys:.3f} deg on the gyrostat; coupled plan {err_phys:.2e} deg")
    assert err_lit_on_lit < 1e-3 and err_phys < 1e-3
    # small (accel and brake nearly cancel) but 100x the coupled plan's error
    assert err_lit_on_phys > 0.005 and err_lit_on_phys > 100 * err_phys


def test_printed_gamma_formula_does_not_give_the_papers_gamma():
    """(2.10)'s closed form as printed (C = -(a3 v2 v3 - a2 v3^2 + a1 v2 v3 - v1^2 a2) /
    (a3 v2^2 - a2 v3 v2 + a3 v1^2 - a1 v1), gamma3 = [1 + C^2 + ((C v2 + v3)/v1)^2]^-1/2,
    gamma2 = C gamma3) does not reproduce the paper's own gamma = (0.58, 0.47, 0.66); the
    constraints (2.10) themselves do (for e_H0 = x: C = gamma2/gamma3 = v2/v3).  The planner
    solves (2.10) directly (rejection of H0 from e) and never divides by v1."""
    a1, a2, a3 = 1.0, 0.0, 0.0
    v1, v2, v3 = E_PAPER
    C = -(a3 * v2 * v3 - a2 * v3 ** 2 + a1 * v2 * v3 - v1 ** 2 * a2) / (
        a3 * v2 ** 2 - a2 * v3 * v2 + a3 * v1 ** 2 - a1 * v1)
    g3 = (1 + C ** 2 + ((C * v2 + v3) / v1) ** 2) ** -0.5
    g_printed = np.array([(-C * g3 * v2 - g3 * v3) / v1, C * g3, g3])
    assert np.abs(np.abs(g_printed) - [0.58, 0.47, 0.66]).max() > 0.2
    C_ok = v2 / v3
    g3 = (1 + C_ok ** 2 + ((C_ok * v2 + v3) / v1) ** 2) ** -0.5
    g_ok = np.array([(-C_ok * g3 * v2 - g3 * v3) / v1, C_ok * g3, g3])
    np.testing.assert_allclose(g_ok, [0.58, 0.47, 0.66], atol=0.006)
