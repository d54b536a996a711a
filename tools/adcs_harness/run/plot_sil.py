#!/usr/bin/env python3
"""Plots of a SIL run from its sil.csv (written by the plant, see tools/adcs_harness/run/sil_run.py):

  attitude_vs_u.png   alpha, beta, gamma and body rates against the argument of latitude u
                      (paper 000, Fig. 2)
  wheels.png          wheel momenta and voltages against time (paper 001, Fig. 3)
  modes.png           firmware mode timeline, attitude error and rate
  actuators.png       commanded coil dipoles, PWM duties, measured coil currents
"""
import argparse
import sys
from pathlib import Path

import numpy as np

AX = "xyz"


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot_all(csv, out, name, modes, stand=False):
    """modes: the mode names in AdcsMode order (tools/adcs_harness/run/adcs_io.py).  stand: a ground-stand
    run, which has neither an orbit (no argument of latitude) nor wheels: those two plots are
    not drawn (tools/adcs_harness/run/stand_run.py draws stand.png)."""
    plt = _plt()
    out = Path(out)
    t = csv["t_s"]
    names = ["modes.png", "actuators.png"]
    if not stand:
        _orbit_plots(plt, csv, out, name, t)
        names[:0] = ["attitude_vs_u.png", "wheels.png"]
    _mode_plots(plt, csv, out, name, t, modes)
    return [out / n for n in names]


def _orbit_plots(plt, csv, out, name, t):
    u_deg = np.degrees(np.unwrap(csv["u_rad"]))

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for key, lab in (("alpha_rad", "α"), ("beta_rad", "β"), ("gamma_rad", "γ")):
        a1.plot(u_deg, np.degrees(csv[key]), label=lab, lw=0.8)
    a1.set_ylabel("angle [deg]")
    a1.legend(loc="upper right")
    a1.grid(alpha=0.3)
    a1.set_title(f"{name}: attitude relative to the orbital frame (cf. paper 000 Fig. 2)")
    for i, c in enumerate(AX):
        a2.plot(u_deg, np.degrees(csv[f"omega_BO_{c}_rad_s"]), label=f"ω{c}", lw=0.8)
    a2.set_ylabel("body rate rel. orbital [deg/s]")
    a2.set_xlabel("argument of latitude u [deg]")
    a2.legend(loc="upper right")
    a2.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "attitude_vs_u.png", dpi=110)
    plt.close(fig)

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 7), sharex=True)
    for c in AX:
        a1.plot(t, csv[f"h_wheel_{c}_Nms"], label=f"H{c}", lw=0.8)
        a2.plot(t, csv[f"wheel_voltage_{c}_V"], label=f"U{c}", lw=0.8)
    a1.set_ylabel("wheel momentum [N m s]")
    a2.set_ylabel("wheel voltage [V]")
    a2.set_xlabel("t [s]")
    a1.set_title(f"{name}: reaction wheels (cf. paper 001 Fig. 3)")
    for a in (a1, a2):
        a.legend(loc="upper right")
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "wheels.png", dpi=110)
    plt.close(fig)


def _mode_plots(plt, csv, out, name, t, modes):
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    a1.step(t, csv["fw_mode"], where="post")
    a1.set_yticks(range(len(modes)))
    a1.set_yticklabels(modes)
    a1.set_title(f"{name}: firmware mode")
    a1.grid(alpha=0.3)
    a2.semilogy(t, np.maximum(csv["att_err_deg"], 1e-4), label="attitude error [deg]", lw=0.8)
    a2.semilogy(t, np.maximum(csv["rate_BO_deg_s"], 1e-6), label="|ω_rel| [deg/s]", lw=0.8)
    a2.set_xlabel("t [s]")
    a2.legend(loc="upper right")
    a2.grid(alpha=0.3, which="both")
    fig.tight_layout()
    fig.savefig(out / "modes.png", dpi=110)
    plt.close(fig)

    fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(9, 9), sharex=True)
    for c in AX:
        a1.plot(t, csv[f"fw_dipole_{c}_Am2"], lw=0.8, label=f"m{c}")
        a2.plot(t, csv[f"fw_pwm_{c}"], lw=0.8, label=f"PWM {c}")
        a3.plot(t, csv[f"coil_current_on_{c}_A"], lw=0.8, label=f"I{c}")
    a1.set_ylabel("commanded dipole [A m²]")
    a2.set_ylabel("PWM duty [-]")
    a3.set_ylabel("coil current, on-time mean [A]")
    a3.set_xlabel("t [s]")
    a1.set_title(f"{name}: magnetorquers (means over each CSV row's cycles)")
    for a in (a1, a2, a3):
        a.legend(loc="upper right", ncol=3, fontsize=8)
        a.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(out / "actuators.png", dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir", help="a SIL output directory (holds sil.csv)")
    ap.add_argument("--name", help="title (default: the directory name)")
    ap.add_argument("--build", type=Path, default=Path(__file__).resolve().parents[3] / "build",
                    help="build directory (for the mode names of firmware/hal/adcs_io.h)")
    args = ap.parse_args()
    from adcs_harness.run import adcs_io
    from adcs_harness.run.sil_run import load_csv
    try:
        io = adcs_io.load(args.build)
    except adcs_io.IoContractError as e:
        print(f"plot_sil: {e}", file=sys.stderr)
        return 2
    d = Path(args.outdir)
    if not (d / "sil.csv").is_file():
        print(f"plot_sil: {d / 'sil.csv'} not found", file=sys.stderr)
        return 2
    csv = load_csv(d / "sil.csv")
    if csv is None:
        print(f"plot_sil: {d / 'sil.csv'} has no rows", file=sys.stderr)
        return 2
    for p in plot_all(csv, d, args.name or d.name, io.mode_names):
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())
