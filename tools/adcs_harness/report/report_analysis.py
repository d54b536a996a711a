"""Analysis of the report's runs (tools/adcs_harness/report/report.py): pure functions of the SIL's CSV columns
(sim/sil/README.md) and the firmware's figures, no running, plotting or prose."""
from __future__ import annotations

import math

import numpy as np

from adcs_harness.report import report_calc as rc
from adcs_harness.report.report_gains import damping_ratio, floquet_multiplier

CAPTURE_DEG = 5.0          # captured: attitude error below this over the last quarter orbit
SIM_TOL = 0.02             # similarity tolerance, rad and omega/omega0 (see REPORT.md)


def vec(d: dict, name: str) -> np.ndarray:
    """N x 3 of the CSV columns name.format('x'|'y'|'z')."""
    return np.stack([d[name.format(c)] for c in "xyz"], axis=1)


def quat(d: dict) -> np.ndarray:
    """N x 4 true q_BO, scalar first."""
    return np.stack([d[f"q_BO_{c}"] for c in "wxyz"], axis=1)


def dcm_from_q(q):
    """dcm_BO (passive, v_B = dcm v_O) of a scalar-first q_BO, as firmware/core/math."""
    w, x, y, z = q
    return np.array([
        [w * w + x * x - y * y - z * z, 2 * (x * y + w * z), 2 * (x * z - w * y)],
        [2 * (x * y - w * z), w * w - x * x + y * y - z * z, 2 * (y * z + w * x)],
        [2 * (x * z + w * y), 2 * (y * z - w * x), w * w - x * x - y * y + z * z]])


def s_vector(dcm_BO):
    a = dcm_BO.T  # the papers' A = dcm_OB
    return np.array([a[2, 1] - a[1, 2], a[0, 2] - a[2, 0], a[1, 0] - a[0, 1]])


def orbit_stats(d, period):
    """Capture figures of a 2-orbit run: final error, worst error in the last quarter orbit,
    captured (that worst < CAPTURE_DEG), first time after which the error stays below."""
    t = d["t_s"]
    err = d["att_err_deg"]
    last = t >= t[-1] - period / 4
    above = np.nonzero(err >= CAPTURE_DEG)[0]
    t_cap = None if err[-1] >= CAPTURE_DEG else float(t[above[-1] + 1] if above.size else t[0])
    return {"final_error_deg": float(err[-1]), "max_error_last_quarter_deg": float(err[last].max()),
            "captured": bool(err[last].max() < CAPTURE_DEG), "capture_time_s": t_cap,
            "max_error_deg": float(err.max())}


def saturated_fraction(info: dict) -> float:
    """Share of the STABILIZE cycles with law (7)'s dipole at the coil limit (fw_stats.json)."""
    return info["saturated_cycles"] / max(1, info["stabilize_cycles"])


def paper_gains_why(d, J, L, w0, a, b0, k_s=0.004, k_w=0.01) -> dict:
    """The numbers at t = 0 of the paper-gains run that say why it cannot capture, and the
    models' figures for those gains (saturation, damping, Floquet, physics floor)."""
    q0 = quat(d)[0]
    S0 = s_vector(dcm_from_q(q0))
    b_B0 = vec(d, "b_{}_T")[0]
    w_rel0 = vec(d, "omega_BO_{}_rad_s")[0]
    # law (7): L = [k_S S x B + k_w w x B] / |B|^2
    m_law0 = (np.cross(k_s * S0, b_B0) + np.cross(k_w * w_rel0, b_B0)) / (b_B0 @ b_B0)
    b_min = b0 * (rc.EARTH_R / a) ** 3
    p_diag = np.diag(rc.mean_projection())
    # stopping the initial rate with the whole dipole: the excursion no gain can avoid
    decel = L * b_min * float(p_diag[:2].mean()) / J
    w_abs0 = float(np.linalg.norm(w_rel0))
    return {"S0": S0.tolist(), "attitude_term_Nm": float(np.linalg.norm(k_s * S0)),
            "rate_term_Nm": float(np.linalg.norm(k_w * w_rel0)),
            "dipole_wanted_Am2": float(np.max(np.abs(m_law0))),
            "max_magnetic_torque_Nm": [L * b_min, L * (2 * b_min)],
            "orbital_coupling_torque_Nm": float(J * w0 * w_abs0),
            "gravity_gradient_Nm": 0.0, "gyroscopic_Nm": 0.0,
            "mean_projection_diag": p_diag.tolist(),
            "zeta_paper": [damping_ratio(J, p, k_s, k_w)[1] for p in p_diag],
            "omega_n_paper": [damping_ratio(J, p, k_s, k_w)[0] for p in p_diag],
            "floquet_paper": floquet_multiplier(J, w0, k_s, k_w, n=800),
            "min_stop_time_s": w_abs0 / decel, "min_excursion_deg": math.degrees(w_abs0 ** 2 / (2 * decel))}


def dimless(d, w0):
    """A run in the similarity's dimensionless form: angles, omega_rel / omega0, q_BO."""
    return {"alpha": d["alpha_rad"], "beta": d["beta_rad"], "gamma": d["gamma_rad"],
            "w": vec(d, "omega_BO_{}_rad_s") / w0, "q": quat(d)}


def tau_of(d):
    """tau = omega0 t of a run: its unwrapped argument of latitude."""
    return np.unwrap(d["u_rad"])


def growth(da, db, n_tau=4 * math.pi):
    """Attitude mismatch (angle between q_BO) against tau, runs on the same tau grid."""
    n = min(len(da["t_s"]), len(db["t_s"]))
    qa, qb = quat(da)[:n], quat(db)[:n]
    tau = np.unwrap(da["u_rad"][:n])
    m = tau <= n_tau
    return tau[m], rc.quat_angle_between(qa, qb)[m]


def mismatch(da, w0a, db, w0b, tau_max=4 * math.pi):
    return rc.dimensionless_mismatch(tau_of(da), dimless(da, w0a), tau_of(db), dimless(db, w0b),
                                     tau_max=tau_max)


def slew_metrics(t, mode, q, w_bn, H, U, e_B, qt):
    """Slew time (SLEW entry to slew-done -> POINT), peak |U| in SLEW, attitude error to the
    target at slew done and at the end, phi' = omega_BN . e.  ValueError if never in SLEW."""
    mode = np.asarray(mode).astype(int)
    in_slew = mode == 3
    if not in_slew.any():
        raise ValueError("the firmware never entered SLEW")
    i0 = int(np.argmax(in_slew))
    pt = np.nonzero((mode == 4) & (np.arange(len(t)) > i0))[0]
    TO = dcm_from_q(qt)

    def err_deg(i):
        BT = dcm_from_q(q[i]) @ TO.T
        return math.degrees(math.acos(max(-1.0, min(1.0, (np.trace(BT) - 1) / 2))))

    return {"t_slew_start_s": float(t[i0]),
            "slew_time_s": float(t[pt[0]] - t[i0]) if pt.size else None,
            "peak_voltage_V": float(np.abs(U[in_slew]).max()),
            "peak_voltage_run_V": float(np.abs(U).max()),
            "final_error_deg": err_deg(pt[0]) if pt.size else None,
            "error_at_end_of_run_deg": err_deg(len(t) - 1),
            "wheel_speed_peak_rad_s": float(np.abs(H).max() / 0.15),
            "peak_phidot_rad_s": float(np.abs((w_bn @ e_B)[in_slew]).max()),
            "phidot": w_bn @ e_B}


def slew_run_metrics(d, e_B, qt, voltage="wheel_voltage_{}_V"):
    """slew_metrics of a SIL CSV plus |H| and the body rate at SLEW entry, and the series
    (t, H, U) for the figure.  voltage: the truth's applied voltage or the firmware's."""
    H = vec(d, "h_wheel_{}_Nms")
    W = vec(d, "omega_BN_{}_rad_s")
    U = vec(d, voltage)
    m = slew_metrics(d["t_s"], d["fw_mode"], quat(d), W, H, U, e_B, qt)
    i0 = int(np.argmax(d["fw_mode"] == 3))
    m["h_at_entry_Nms"] = float(np.linalg.norm(H[i0]))
    m["rate_at_entry_rad_s"] = float(np.linalg.norm(W[i0]))
    return m, (d["t_s"], H, U)
