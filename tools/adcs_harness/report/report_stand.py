"""make report's section 8: paper 000's ground-stand experiment (tools/adcs_harness/report/report.py --only stand).

Runs (every one the SIL's single-process runner on a variant of sim/scenarios/stand.scn):
  stand_paper       stand.scn as shipped: law (7) with the paper's model gains (Table 3)
  stand_designed    the gains of stand_designed.scn (its fw.* lines)
  stand_similar     the firmware's designed full-scale gains (its defaults) carried to the
                    model by K_kS, K_komega: what the similarity alone would give
  tilt_{exact,paper}      stand_designed's law on a suspension axis off body y with products
                    of inertia, the exact model and eq. (11): the same run, two models
  free_{exact,paper}      the same body with the coils off (SAFE): eq. (11)'s energy change
  full_scale        paper000_fig2's full-scale spacecraft for 2 h with the designed gains,
                    controller only (truth attitude): what the stand is similar to
The linear reduction of the stand (one axis n = body y, law (7), the one coil along x):
    (n^T J n) phi'' = -f (2 k_S sin phi + k_omega phi'),   f = (B . z_ref)^2 / |B|^2
gives omega_n = (2 f k_S / J_n)^(1/2) and zeta = f k_omega / (2 J_n omega_n).
"""
from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np

from adcs_harness.run import stand_run
from adcs_harness.report.report_run import ROOT, ReportError

STAND_SCN = ROOT / "sim" / "scenarios"
TILT = {"stand.axis": "0.059652050298988 0.994200838316466 0.089478075448482 -",
        "body.inertia": "0.62 0.59 0.55 kg*m^2",
        "body.products_of_inertia": "0.02 0.01 0 kg*m^2"}
TILT_J = (0.62, 0.59, 0.55, 0.02, 0.01)   # J_x, J_y, J_z, J_xy, J_xz of TILT


def _scn_lines(name):
    """The key = value lines of a shipped scenario, without its includes."""
    out = {}
    for ln in (STAND_SCN / f"{name}.scn").read_text().splitlines():
        m = re.match(r"\s*([\w.]+)\s*=\s*([^#]+)", ln)
        if m and m.group(1) != "include":
            out[m.group(1)] = m.group(2).strip()
    return out


def _si(text):
    """A gain's value text (its unit N*m or N*m*s is SI already) -> float."""
    return float(text.split()[0])


def linear(stand, k_s, k_w):
    b = np.array(stand["field_lab_T"])
    h = math.radians(stand["heading_deg"])
    x = np.array([math.cos(h), math.sin(h), 0.0])
    z = np.cross(x, [0.0, 0.0, -1.0])
    f = float((z @ b) ** 2 / (b @ b))
    j = stand["inertia_axis_kgm2"]
    wn = math.sqrt(2.0 * f * k_s / j)
    return {"f": f, "omega_n_rad_s": wn, "zeta": f * k_w / (2.0 * j * wn) if wn > 0 else None}


def _stand(R, name, base, overrides, *opts):
    import time
    scn = R.scenario(name, base, overrides)
    o = R.out / "runs" / name
    t0 = time.monotonic()
    r = R.sil(scn, o, *opts)
    R.wall_s += time.monotonic() - t0
    R.n_runs += 1
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["?"])[-1]
        raise ReportError(f"run {name} failed (exit {r.returncode}): {last}")
    import json
    s = json.loads((o / "summary.json").read_text())
    return {"summary": s, "series": stand_run.series(o / "sil.csv", s["stand"])}


def run_stand(R, f, fw_default_gains) -> dict:
    """f: the similarity factors (report_run.similarity_factors); fw_default_gains: the
    firmware's designed full-scale (k_S, k_omega)."""
    designed = {k: v for k, v in _scn_lines("stand_designed").items() if k.startswith("fw.")}
    paper = {k: _scn_lines("stand")[k] for k in ("fw.magctrl.k_s", "fw.magctrl.k_w")}
    ks_f, kw_f = fw_default_gains
    similar = {"fw.magctrl.k_s": f"{f.to_model('k_S', ks_f):.9g} N*m",
               "fw.magctrl.k_w": f"{f.to_model('k_omega', kw_f):.9g} N*m*s"}
    runs = {"paper": _stand(R, "stand_paper", "stand", {}),
            "designed": _stand(R, "stand_designed", "stand", designed),
            "similar": _stand(R, "stand_similar", "stand", similar)}
    for m in ("exact", "paper"):
        runs[f"tilt_{m}"] = _stand(R, f"stand_tilt_{m}", "stand",
                                   {**designed, **TILT, "stand.model": m})
        runs[f"free_{m}"] = _stand(R, f"stand_free_{m}", "stand",
                                   {**TILT, "stand.model": m, "run.duration": "600 s",
                                    "fw.mode.tt_mode": "-1 -"})
    gains = {"paper": paper, "designed": designed, "similar": similar}
    res = {"gains": {}, "runs": {}}
    for k, g in gains.items():
        ks, kw = _si(g["fw.magctrl.k_s"]), _si(g["fw.magctrl.k_w"])
        s = runs[k]["summary"]
        res["gains"][k] = {"k_s": ks, "k_w": kw, **linear(s["stand"], ks, kw)}
        res["runs"][k] = {q: s.get(q) for q in (
            "stand_settling_time_s", "stand_max_abs_phi_last_quarter_deg",
            "stand_phi_rms_last_quarter_deg", "stand_phi_final_deg", "stand_peak_dipole_Am2",
            "stand_energy_initial_J", "stand_energy_final_J", "stand_tau_end")}
        ser = runs[k]["series"]
        res["runs"][k]["max_abs_phi_deg"] = float(np.degrees(np.abs(ser["phi"]).max()))
        res["runs"][k]["peak_torque_Nm"] = float(np.nanmax(np.abs(ser["torque_law"])))
        res["runs"][k]["max_abs_phidot_deg_s"] = float(np.degrees(np.abs(ser["phidot"]).max()))
    res["models"] = _models(runs)
    res["similarity"] = _similarity(R, f, fw_default_gains, runs)
    return {"res": res, "runs": runs}


def _models(runs):
    """(a) exact vs eq. (11) on the same closed-loop run; the torque-free energy; (b) the
    quadrature (12) (M_bar = 0) against the simulated paper-model turn."""
    from scipy.integrate import quad
    te, tp = runs["tilt_exact"]["series"], runs["tilt_paper"]["series"]
    n = min(len(te["t"]), len(tp["t"]))
    out = {"closed_loop_max_dphi_deg": float(np.degrees(np.abs(te["phi"][:n] - tp["phi"][:n]).max())),
           "closed_loop_final_deg": {"exact": runs["tilt_exact"]["summary"]["stand_phi_final_deg"],
                                     "paper": runs["tilt_paper"]["summary"]["stand_phi_final_deg"]}}
    fe, fp = runs["free_exact"]["series"], runs["free_paper"]["series"]
    st = runs["free_paper"]["summary"]["stand"]
    a1, a2 = st["a1"], st["a2"]
    out.update(a1=a1, a2=a2,
               free_energy_ratio={"exact": float(fe["energy"][-1] / fe["energy"][0]),
                                  "paper": float(fp["energy"][-1] / fp["energy"][0])},
               free_turn_deg=float(np.degrees(fp["phi"][-1] - fp["phi"][0])))
    out["free_energy_ratio_eq11"] = float(np.exp(-2 * a2 * (fp["phi"][-1] - fp["phi"][0]) / a1))
    # eq. (11) takes the torque about body y; about the tilted n the vertical field also acts
    # on the x coil, through n_z: (m x B) . n = m (-B_z n_y + B_y n_x...) -> the ratio of the
    # vertical field's part to the horizontal one's at the reference
    n = np.array(st["axis"])
    b = np.array(st["field_lab_T"])
    out["vertical_share"] = float(abs(n[2] * b[2]) / (abs(n[1]) * math.hypot(b[0], b[1])))
    # (12) in the paper's form: tau(phi) = int dphi / [C2 exp(-2 a2 phi / a1) + M_bar / a2]^1/2
    # with M_bar = 0 and C2 from phi'(phi0) (phi' = dphi/dtau), then t = tau / omega0
    w0 = st["omega0_rad_s"]
    phi0, d0 = st["phi0_rad"], st["phidot0_rad_s"] / w0
    c2 = d0 ** 2 * math.exp(2 * a2 * phi0 / a1)
    pick = np.linspace(0, len(fp["t"]) - 1, 25).astype(int)
    t_q = np.array([quad(lambda p: 1.0 / math.sqrt(c2 * math.exp(-2 * a2 * p / a1)), phi0,
                         fp["phi"][k])[0] / w0 for k in pick])
    out["quadrature_max_dt_s"] = float(np.abs(t_q - fp["t"][pick]).max())
    out["quadrature_points"] = len(pick)
    out["_quadrature"] = (fp["t"][pick], t_q, fp["phi"][pick])
    return out


def _similarity(R, f, gains, runs):
    """(c) what the stand reproduces of the full scale, and what it cannot, from runs."""
    ks, kw = gains
    scn = R.scenario("stand_full_scale", "paper000_fig2",
                     {"run.duration": "7200 s", "fw.magctrl.k_s": f"{ks:.9g} N*m",
                      "fw.magctrl.k_w": f"{kw:.9g} N*m*s", "fw.mode.auto": "0 -"})
    d, _ = R.run("stand_full_scale", scn, mode=2)
    b = np.stack([d[f"b_{c}_T"] for c in "xyz"], axis=1)
    m = np.stack([d[f"fw_dipole_{c}_Am2"] for c in "xyz"], axis=1)
    torque = np.cross(m, b)
    bd = runs["designed"]["series"]
    s = runs["designed"]["summary"]
    stand = s["stand"]
    # the field's direction travel in body axes over each run (sum of the angles between
    # successive rows): in orbit the field turns; on the stand only with the turn itself
    def travel(bb):
        u = bb / np.linalg.norm(bb, axis=1)[:, None]
        return float(np.degrees(np.arccos(np.clip((u[1:] * u[:-1]).sum(axis=1), -1, 1)).sum()))
    b_st = bd["b"]
    t_full = float(d["t_s"][-1])
    w0_full = f.to_full("omega0", stand["omega0_rad_s"])
    rms = lambda x: float(np.sqrt(np.mean(x ** 2)))  # noqa: E731
    return {
        "tau_stand_end": s["stand_tau_end"], "tau_full_end": w0_full * t_full,
        "t_stand_s": float(bd["t"][-1]), "t_full_s": t_full,
        "rate_stand_rad_s": stand["phidot0_rad_s"], "rate_full_rad_s": 0.0017,
        "torque_stand_peak_Nm": float(np.nanmax(np.abs(bd["torque_law"]))),
        "torque_full_peak_Nm": float(np.abs(torque).max()),
        "torque_table3_model_Nm": 2.0e-4 / f.K_M,
        "field_horizontal_T": stand["field_horizontal_T"],
        "field_travel_stand_deg": travel(b_st), "field_travel_full_deg": travel(b),
        "full_torque_share_y": rms(torque[:, 1]) / rms(np.linalg.norm(torque, axis=1)),
        "full_final_error_deg": float(d["att_err_deg"][-1]),
        "gains_model": {"k_s": f.to_model("k_S", 0.004), "k_w": f.to_model("k_omega", 0.01)},
    }


def plot(st: dict, out: Path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    runs = st["runs"]
    fig, ax = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for k, lab in (("paper", "paper's gains (Table 3)"), ("designed", "designed for the stand"),
                   ("similar", "designed full-scale gains / K (similarity)")):
        s = runs[k]["series"]
        ax[0].plot(s["t"], np.degrees(s["phi"]), lw=0.9, label=lab)
        ax[1].plot(s["t"], s["torque_law"], lw=0.6, label=lab)
    ax[0].set_ylabel("φ [deg]")
    ax[0].legend(fontsize=8)
    ax[0].set_title("stand: law (7) about the suspension axis, three gain sets")
    ax[1].set_ylabel("torque about n [N m]")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "stand_gains.png", dpi=100)
    plt.close(fig)

    fig, ax = plt.subplots(1, 3, figsize=(13, 3.8))
    for m in ("exact", "paper"):
        s = runs[f"tilt_{m}"]["series"]
        ax[0].plot(s["t"], np.degrees(s["phi"]), lw=0.9, label=f"{m}")
        s = runs[f"free_{m}"]["series"]
        ax[1].plot(s["t"], s["energy"] / s["energy"][0], lw=0.9, label=m)
    ax[0].set_title("closed loop, tilted axis")
    ax[0].set_ylabel("φ [deg]")
    ax[1].set_title("coils off: kinetic energy / initial")
    t_sim, t_q, phi = st["res"]["models"]["_quadrature"]
    ax[2].plot(t_sim, np.degrees(phi), "o", ms=3, label="simulated (eq. 11)")
    ax[2].plot(t_q, np.degrees(phi), lw=0.9, label="quadrature (12)")
    ax[2].set_title("coils off: φ(t)")
    for a in ax:
        a.set_xlabel("t [s]")
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "stand_models.png", dpi=100)
    plt.close(fig)


def md(st: dict) -> list:
    r = st["res"]
    g, ru, mo, si = r["gains"], r["runs"], r["models"], r["similarity"]

    def f3(x):
        return "n/a" if x is None else f"{x:.3g}"

    md = ["## 8. The ground stand experiment (paper 000; sim/scenarios/stand*.scn)", "",
          "The model spacecraft (J = 0.59 kg m², one 1.66 A m² coil along body x) hangs on the "
          "suspension: one degree of freedom, the turn φ about the vertical axis n = body y, in "
          "the constant Moscow field (51 µT, inclination from IGRF, declination 7°). The firmware "
          "knows it is on a stand from its parameters (`frame.lab = 1`: the lab frame is its "
          "reference, ω0 = 0 in the law; the suspension's 16-bit angle encoder is its attitude; "
          "`coil.axes = 1`), flies law (7) from its first cycle (a time-tagged STABILIZE at "
          "t = 0, no autonomous transitions) and has its gyro calibrated at rest (bias + the "
          "Earth's rotation). The reference heading puts body x across the horizontal field, "
          "where the one coil has its full authority about n: f = (B_h/|B|)² = "
          f"{g['paper']['f']:.3f} of law (7)'s gains act about n.", "",
          "### (d) The paper's model gains on the stand against designed ones", "",
          "| gains | k_S [N m] | k_ω [N m s] | ω_n [rad/s] | ζ (linear) | settled within 2° at "
          "[s] | max \\|φ\\| last quarter [deg] | rms last quarter [deg] | peak torque [N m] |",
          "|---|---|---|---|---|---|---|---|---|"]
    names = {"paper": "paper (Table 3)", "designed": "designed for the stand",
             "similar": "designed full scale / K (similarity)"}
    for k in ("paper", "designed", "similar"):
        md.append(f"| {names[k]} | {f3(g[k]['k_s'])} | {f3(g[k]['k_w'])} | "
                  f"{f3(g[k]['omega_n_rad_s'])} | {f3(g[k]['zeta'])} | "
                  f"{f3(ru[k]['stand_settling_time_s']) if ru[k]['stand_settling_time_s'] is not None else 'never'} | "
                  f"{f3(ru[k]['stand_max_abs_phi_last_quarter_deg'])} | "
                  f"{f3(ru[k]['stand_phi_rms_last_quarter_deg'])} | {f3(ru[k]['peak_torque_Nm'])} |")
    w_peak = math.radians(r["runs"]["paper"]["max_abs_phidot_deg_s"])
    md += ["", f"With the paper's gains the law saturates and switches within "
               f"k_ω φ'/(2 k_S) ≈ {math.degrees(g['paper']['k_w'] * w_peak / (2 * g['paper']['k_s'])):.2f}° "
               "of φ = 0, inside the lag of the 1 s magnetic period: the damping ratio of the "
               f"linear law, {g['paper']['zeta']:.3g}, is lost and the turn flies a limit cycle of "
               f"±{ru['paper']['stand_max_abs_phi_last_quarter_deg']:.0f}° (tests/py/test_stand.py "
               "checks its first swing against a scipy oracle). The stand design keeps the paper's "
               "k_S (its stiffness is right here) and raises k_ω for ζ ≈ 0.55 (and a 5 s gyro "
               "low-pass: k_ω times the gyro's noise reaches the coil through the vertical field). "
               "The full-scale design carried over by the similarity factors is slow on the "
               f"stand (ω_n = {g['similar']['omega_n_rad_s']:.2g} rad/s: a period of "
               f"{2 * math.pi / g['similar']['omega_n_rad_s'] / 3600:.1f} h against the 0.67 h run): "
               f"the share of law (7) that acts about one vertical axis, f = {g['similar']['f']:.3f}, "
               "is a seventh of the 2/3 a torque normal to the orbit's turning field keeps on "
               "average, and the similarity scales |B|, not that share.", "",
               "![stand gains](stand_gains.png)", "",
               "### (a) The exact equation against eq. (11), (b) the quadrature (12)", "",
               f"On a suspension axis 5.9° off body y with products of inertia (a1 = "
               f"{mo['a1']:.4f}, a2 = {mo['a2']:.4f}), the same closed-loop run under the exact "
               f"model and under eq. (11) as printed differs by up to "
               f"{mo['closed_loop_max_dphi_deg']:.3g}° (final φ {mo['closed_loop_final_deg']['exact']:.3g}° "
               f"against {mo['closed_loop_final_deg']['paper']:.3g}°): eq. (11) takes the torque "
               f"about body y, but about the tilted n the vertical field acts on the x coil too, "
               f"through n_z: {100 * mo['vertical_share']:.0f} % of the horizontal field's torque "
               "at the reference, which the paper's reduction drops. With the coils off, the exact "
               f"model keeps the kinetic energy of the turn (ratio final/initial "
               f"{mo['free_energy_ratio']['exact']:.10f}); eq. (11) changes it with no torque: "
               f"{mo['free_energy_ratio']['paper']:.6f} over a {mo['free_turn_deg']:.0f}° turn, its "
               f"closed form exp(−2 a2 Δφ/a1) = {mo['free_energy_ratio_eq11']:.6f}: the a2 φ'² term "
               "is a gyroscopic torque the suspension reacts and eq. (11) keeps. The quadrature "
               f"(12) (scipy quad, M̄ = 0) matches the simulated eq.-(11) turn at "
               f"{mo['quadrature_points']} points to {mo['quadrature_max_dt_s']:.2g} s.", "",
               "![stand models](stand_models.png)", "",
               "### (c) What the stand reproduces of the full scale, and what it cannot", "",
               "| Table 3 row | full scale (run) | stand (run) | paper |", "|---|---|---|---|",
               f"| time | {si['t_full_s'] / 3600:.2f} h, τ = ω0 t = {si['tau_full_end']:.2f} | "
               f"{si['t_stand_s'] / 3600:.2f} h, τ = {si['tau_stand_end']:.2f} | 2 h → 0.67 h |",
               f"| rate | {si['rate_full_rad_s']} 1/s per axis | {si['rate_stand_rad_s']} 1/s "
               f"({math.degrees(si['rate_stand_rad_s']):.2f} °/s) | 0.3 → 0.9 °/s |",
               f"| torque | peak {si['torque_full_peak_Nm']:.2g} N m | peak {si['torque_stand_peak_Nm']:.2g} N m "
               f"about n | 2.0e-4 → 5.3e-5 N m |",
               f"| gains | k_S 0.004, k_ω 0.01 | {si['gains_model']['k_s']:.3g}, "
               f"{si['gains_model']['k_w']:.3g} | 0.001, 8.7e-4 |", "",
               "The stand reproduces the time scale (the same τ over its 0.67 h as the full scale "
               "over 2 h) and the rates (×3). Table 3's rate row prints the model's own "
               f"{math.degrees(si['rate_stand_rad_s']):.2f} °/s as the full scale's 0.3 °/s. It cannot "
               "reproduce:",
               f"- **the torque**: about a vertical axis only the horizontal field acts "
               f"({si['field_horizontal_T'] * 1e6:.1f} µT of 51): the stand's peak "
               f"{si['torque_stand_peak_Nm']:.2g} N m is "
               f"{100 * si['torque_stand_peak_Nm'] / si['torque_table3_model_Nm']:.0f} % of Table 3's "
               "similar 5.3e-5 N m;",
               f"- **the rotating field**: in body axes the field's direction travels "
               f"{si['field_travel_full_deg']:.0f}° over the full-scale 2 h and "
               f"{si['field_travel_stand_deg']:.0f}° on the stand (only the turn itself moves it), "
               "so the periodic dynamics that decide law (7)'s capture in orbit (section 3) are "
               "absent;",
               f"- **three axes**: the stand's law acts about n alone; in the full-scale run the "
               f"torque about the corresponding axis (y) carries "
               f"{100 * si['full_torque_share_y']:.0f} % of the rms control torque (final error "
               f"{si['full_final_error_deg']:.2g}° in three axes).", ""]
    return md
