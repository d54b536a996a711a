"""The report's figures (tools/adcs_harness/report/report.py), from the data the experiments returned
(report_run.run_*); each function writes one or more PNGs into out."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from adcs_harness.report import report_analysis as ra


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def blockmax(x, y, n=40):
    """Every n-th x and the maximum of y over each block of n (a log plot of a noisy curve)."""
    k = len(y) // n
    return x[:k * n:n], np.maximum(y[:k * n].reshape(k, n).max(axis=1), 1e-12)


def similarity(sim: dict, out: Path):
    plt = _plt()
    tg, _, _, df, dm, cf, cm = sim["curves"]["designed"]
    d_ = sim["pairs"]["designed"]
    tau_f, tau_m = ra.tau_of(df), ra.tau_of(dm)
    fig, ax = plt.subplots(figsize=(10, 5.5))
    ax2 = ax.twinx()
    mf, mk = tau_f <= 4 * math.pi, tau_m <= 4 * math.pi
    for i, k in enumerate(("alpha", "beta", "gamma")):
        ax.plot(np.degrees(tau_f[mf]), df[f"{k}_rad"][mf], f"C{i}", lw=1.6, label=f"{k} full scale")
        ax.plot(np.degrees(tau_m[mk])[::25], dm[f"{k}_rad"][mk][::25], f"C{i}", ls="none",
                marker="o", ms=3, label=f"{k} model")
    for i, a_ in enumerate("xyz"):
        ax2.plot(np.degrees(tau_f[mf]), df[f"omega_BO_{a_}_rad_s"][mf] / cf["w0"], f"C{3 + i}",
                 lw=1.0, ls="--", label=f"w{a_}/w0 full")
        ax2.plot(np.degrees(tau_m[mk])[::25], dm[f"omega_BO_{a_}_rad_s"][mk][::25] / cm["w0"],
                 f"C{3 + i}", ls="none", marker="x", ms=3, label=f"w{a_}/w0 model")
    ax.set_xlabel("tau = omega0 t [deg]  (= argument of latitude u)")
    ax.set_ylabel("alpha, beta, gamma [rad]  (left scale)")
    ax2.set_ylabel("omega_rel / omega0  (right scale)")
    ax.set_title(f"Similarity, designed gains: full scale (lines) vs model (markers), max "
                 f"mismatch {d_['max_dimensionless_mismatch']:.2g}")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=7, ncol=4, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "similarity_overlay.png", dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(9, 4))
    for i, (gname, (tg, g_sim, g_ctl, *_)) in enumerate(sim["curves"].items()):
        ax.semilogy(*blockmax(np.degrees(tg), g_sim), f"C{i}", label=f"{gname} gains: full vs model")
        ax.semilogy(*blockmax(np.degrees(tg), g_ctl), f"C{i}", ls=":",
                    label=f"{gname} gains: full vs full with alpha0 + 1e-6 rad")
    ax.axhline(ra.SIM_TOL, color="k", lw=0.8, ls="--", label="tolerance")
    ax.set_xlabel("tau [deg]")
    ax.set_ylabel("attitude mismatch [rad]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out / "similarity_mismatch.png", dpi=110)
    plt.close(fig)


def paper000(p0: dict, out: Path):
    plt = _plt()
    chosen = p0["chosen"]
    for tag, title in (("paper_gains", "paper gains k_S = 0.004, k_w = 0.01"),
                       ("designed", f"designed k_S = {chosen['k_s']:.3g}, k_w = {chosen['k_w']:.3g}")):
        d = p0["runs"][tag]
        u = np.degrees(np.unwrap(d["u_rad"]))
        fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6.5), sharex=True)
        for k in ("alpha", "beta", "gamma"):
            a1.plot(u, d[f"{k}_rad"], label=k)
        a1.set_ylabel("[rad]")
        a1.legend()
        a1.grid(alpha=0.3)
        a1.set_title(f"Paper 000 Fig. 2 case, {title}")
        for ax_ in "xyz":
            a2.plot(u, d[f"omega_BO_{ax_}_rad_s"], label=f"omega_{ax_} (rel. O)")
        a2.set_ylabel("[1/s]")
        a2.set_xlabel("argument of latitude u [deg]")
        a2.legend()
        a2.grid(alpha=0.3)
        fig.tight_layout()
        fig.savefig(out / f"paper000_{tag}.png", dpi=110)
        plt.close(fig)

    fig, ax = plt.subplots(figsize=(7, 5))
    im = ax.pcolormesh(p0["kw_grid"], p0["ks_grid"], np.log10(p0["rho"]), shading="nearest",
                       cmap="RdYlGn_r", vmin=-1, vmax=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.plot([0.01], [0.004], "kx", ms=10, label="paper")
    ax.plot([p0["pp"]["k_w"]], [p0["pp"]["k_s"]], "b^", ms=8, label="pole placement (averaged)")
    ax.plot([p0["kw_d"]], [p0["ks_d"]], "wo", mec="k", ms=8, label="designed")
    ax.set_xlabel("k_omega [N m s]")
    ax.set_ylabel("k_S [N m]")
    ax.set_title("log10 Floquet multiplier per orbit (< 0: converges)")
    fig.colorbar(im)
    ax.legend(fontsize=8, loc="lower left")
    fig.tight_layout()
    fig.savefig(out / "paper000_floquet.png", dpi=110)
    plt.close(fig)


def paper001(p1: dict, out: Path):
    plt = _plt()
    head, ctl, sil, sil_ok = p1["head"], p1["ctl"], p1["sil"], p1["sil_ok"]
    t, H, U = p1["sil_series"] if sil_ok else p1["ctl_series"]
    fig, axs = plt.subplots(3, 1, figsize=(9, 8), sharex=True)
    ts = t - head["t_slew_start_s"]
    st = head["slew_time_s"] or 60.0
    m = (ts >= -2) & (ts <= st + 15)
    axs[0].plot(ts[m], head["phidot"][m], label="phi' = omega_BN . e")
    other = ctl if sil_ok else sil
    if other is not None:
        tt0 = (p1["ctl_series"][0] if sil_ok else p1["sil_series"][0]) - other["t_slew_start_s"]
        mo = (tt0 >= -2) & (tt0 <= st + 15)
        axs[0].plot(tt0[mo], other["phidot"][mo], "k:", lw=1,
                    label="phi', " + ("controller only (truth attitude)" if sil_ok else "SIL (MEKF)"))
    axs[0].axhline(0.08, color="k", ls="--", lw=0.6, label="rate limit 0.08 1/s")
    axs[0].set_ylabel("phi' [1/s]")
    for i, c in enumerate("xyz"):
        axs[1].plot(ts[m], H[m, i], label=f"H_{c}")
        axs[2].plot(ts[m], U[m, i], label=f"U_{c}")
    axs[1].set_ylabel("H_s [N m s]")
    axs[2].set_ylabel("U_s [V]")
    for lim in (24, -24):
        axs[2].axhline(lim, color="k", ls="--", lw=0.6)
    axs[2].set_xlabel("t since SLEW entry [s]")
    for ax in axs:
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        ax.axvline(st, color="r", lw=0.8, ls="--")
    axs[0].set_title("Paper 001 Fig. 3: 100 deg slew, H0 = (20, 0, 0) N m s, firmware SLEW mode\n"
                     f"({'SIL' if sil_ok else 'SIL runner, controller only, truth attitude'}; red: slew done)")
    fig.tight_layout()
    fig.savefig(out / "paper001_fig3.png", dpi=110)
    plt.close(fig)
