"""A ground-stand run (paper 000's test stand: run_stats.json has a "stand" object, written by
the plant from the scenario's stand.* keys): its figures for summary.json and its plot.

A stand has no orbit, so none of the orbital figures applies (detumble time, orbits, the
attitude error against an orbital frame, the argument of latitude).  What does:
  stand_phi_final_deg        the turn from the reference heading at the end (the CSV's truth)
  stand_settling_time_s      the first time after which |phi| stays within STAND_BAND_DEG to
                             the end (None: never settled)
  stand_max_abs_phi_last_quarter_deg   the largest |phi| over the last quarter of the run
                             (a limit cycle shows here, a settled run is within the band)
  stand_phi_rms_last_quarter_deg       its rms (the standing error and jitter)
  stand_peak_dipole_Am2      the largest |dipole| the firmware commanded (law (7), body x)
  stand_energy_*_J           kinetic energy of the turn, 1/2 (n^T J n) phi'^2: initial, final,
                             largest, and the work the coil did on the turn (final - initial)
  stand_tau_end              tau = omega0 t at the end (the similarity's dimensionless time,
                             omega0 = the model's scaled orbital rate, stand.omega0)
phi is the truth's turn about the suspension axis n from the reference attitude: q_BO of the
CSV is (cos phi/2, n sin phi/2) on a stand (sim/plant/plant.c, stand_truth).
"""
import math
from pathlib import Path

import numpy as np

STAND_BAND_DEG = 2.0  # the jitter of gyro quantization x k_omega is ~0.5 deg on the stand
_COLS = ("t_s", "q_BO_w", "q_BO_x", "q_BO_y", "q_BO_z", "omega_BO_x_rad_s", "omega_BO_y_rad_s",
         "omega_BO_z_rad_s", "energy_J", "fw_dipole_x_Am2", "coil_current_on_x_A",
         "b_x_T", "b_y_T", "b_z_T")


class Series:
    """The stand's time series, fed sil.csv's chunks (sil_csv.chunks; sil_run.read_run_csv
    feeds it in the same pass as the run's other figures), its few columns kept -> result():
    t [s], phi [rad] (unwrapped), phidot [rad/s], energy [J], b (the truth field, body axes
    [T]), m_cmd (the firmware's dipole, the law's period mean) and m_on (coil gain x the
    TCU's on-time current) [A m^2], torque_law (n . (m_cmd x b) [N m]), torque_net
    (n^T J n dphi'/dt between rows [N m])."""

    def __init__(self, stand):
        self.stand = stand
        self.parts = {k: [] for k in _COLS}

    def feed(self, c):
        for k in _COLS:
            self.parts[k].append(c[k])

    def result(self):
        if not self.parts["t_s"]:
            return None
        stand = self.stand
        d = {k: np.concatenate(v) for k, v in self.parts.items()}
        n = np.asarray(stand["axis"], dtype=float)
        qv = np.stack([d["q_BO_x"], d["q_BO_y"], d["q_BO_z"]], axis=1)
        phi = np.unwrap(2.0 * np.arctan2(qv @ n, d["q_BO_w"]))
        w = np.stack([d[f"omega_BO_{c}_rad_s"] for c in "xyz"], axis=1)
        b = np.stack([d[f"b_{c}_T"] for c in "xyz"], axis=1)
        m_cmd = d["fw_dipole_x_Am2"]
        # n . (m x b) with m = (m_x, 0, 0): m_x n . (e_x x b), e_x x b = (0, -b_z, b_y)
        ex_b = np.stack([np.zeros_like(m_cmd), -b[:, 2], b[:, 1]], axis=1)
        t = d["t_s"]
        phidot = w @ n
        j_n = float(stand["inertia_axis_kgm2"])
        net = np.full_like(t, np.nan)
        if len(t) > 1:
            net[1:] = j_n * np.diff(phidot) / np.diff(t)
        return {"t": t, "phi": phi, "phidot": phidot, "energy": d["energy_J"], "b": b,
                "m_cmd": m_cmd,
                "m_on": float(stand.get("coil_gain_Am2_per_A") or 0.0) * d["coil_current_on_x_A"],
                "torque_law": m_cmd * (ex_b @ n), "torque_net": net}


def series(csv_path, stand):
    """Series of a run's sil.csv read on its own (None: no rows)."""
    from adcs_harness.run import sil_csv
    header, n_rows, _ = sil_csv.scan(csv_path)
    if header is None or n_rows == 0:
        return None
    ser = Series(stand)
    for c in sil_csv.chunks(csv_path, header, n_rows):
        ser.feed(c)
    return ser.result()


def _wrap_deg(rad):
    return math.degrees(math.remainder(rad, 2.0 * math.pi))


def figures(ser, stand, band_deg=STAND_BAND_DEG):
    """The summary's stand figures from series() (None: no rows)."""
    if ser is None or not len(ser["t"]):
        return {"stand_phi_final_deg": None, "stand_settling_time_s": None}
    t, phi = ser["t"], ser["phi"]
    err = np.abs(np.degrees(np.remainder(phi + math.pi, 2 * math.pi) - math.pi))
    out = np.nonzero(err > band_deg)[0]
    if not len(out):
        settle = float(t[0])
    elif out[-1] + 1 < len(t):
        settle = float(t[out[-1] + 1])
    else:
        settle = None
    last = t >= t[0] + 0.75 * (t[-1] - t[0])
    e = ser["energy"]
    return {
        "stand_model": stand.get("model"),
        "stand_phi0_deg": math.degrees(float(stand.get("phi0_rad", phi[0]))),
        "stand_phi_final_deg": _wrap_deg(float(phi[-1])),
        "stand_phidot_final_deg_s": math.degrees(float(ser["phidot"][-1])),
        "stand_band_deg": band_deg,
        "stand_settling_time_s": settle,
        "stand_max_abs_phi_last_quarter_deg": float(err[last].max()),
        "stand_phi_rms_last_quarter_deg": float(np.sqrt(np.mean(err[last] ** 2))),
        "stand_peak_dipole_Am2": float(np.nanmax(np.abs(ser["m_cmd"]))),
        "stand_energy_initial_J": float(e[0]),
        "stand_energy_final_J": float(e[-1]),
        "stand_energy_max_J": float(np.nanmax(e)),
        "stand_coil_work_J": float(e[-1] - e[0]),
        "stand_omega0_rad_s": float(stand["omega0_rad_s"]),
        "stand_tau_end": float(stand["omega0_rad_s"]) * float(t[-1]),
    }


def plot(ser, stand, out, name, band_deg=STAND_BAND_DEG):
    """stand.png: phi, phi', the commanded and actual dipole and the torque about n against
    time, with tau = omega0 t on the top axis."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    w0 = float(stand["omega0_rad_s"])
    t = ser["t"]
    fig, ax = plt.subplots(4, 1, figsize=(9, 10), sharex=True)
    ax[0].plot(t, np.degrees(ser["phi"]), lw=0.9, label="φ")
    for s in (-1, 1):
        ax[0].axhline(s * band_deg, color="grey", lw=0.6, ls="--")
    ax[0].set_ylabel("φ [deg]")
    ax[0].set_title(f"{name}: the turn about the suspension axis n from the reference heading "
                    f"({stand.get('model')} model; band ±{band_deg:g}°)")
    ax[1].plot(t, np.degrees(ser["phidot"]), lw=0.9)
    ax[1].set_ylabel("φ' [deg/s]")
    ax[2].plot(t, ser["m_cmd"], lw=0.8, label="commanded (law (7), period mean)")
    ax[2].plot(t, ser["m_on"], lw=0.8, alpha=0.8, label="actual: coil gain × on-time current")
    ax[2].set_ylabel("dipole x [A m²]")
    ax[2].legend(loc="upper right", fontsize=8)
    ax[3].plot(t, ser["torque_law"], lw=0.8, label="law: n·(m_cmd × B)")
    ax[3].plot(t, ser["torque_net"], lw=0.6, alpha=0.7, label="net: (nᵀJn) Δφ'/Δt")
    ax[3].set_ylabel("torque about n [N m]")
    ax[3].set_xlabel("t [s]")
    ax[3].legend(loc="upper right", fontsize=8)
    for a in ax:
        a.grid(alpha=0.3)
    top = ax[0].secondary_xaxis("top", functions=(lambda x: w0 * x, lambda x: x / w0))
    top.set_xlabel(f"τ = ω0 t (ω0 = {w0:.3g} rad/s, the similarity's time)")
    fig.tight_layout()
    fig.savefig(Path(out) / "stand.png", dpi=110)
    plt.close(fig)
    return "stand.png"
