#!/usr/bin/env python3
"""A long single-process SIL run and its attitude error orbit by orbit (issue 16 item 6).

  tools/adcs_harness/run/longrun.py [SCENARIO] [--duration-s S] [--out DIR] [--csv-every N]

Runs SCENARIO (default: default_7d, the default spacecraft for 7 days) through
tools/adcs_harness/run/sil_run.py --single-process --direct (no message bus: the same bytes as memq) without
the sim log, then splits sil.csv into orbits by the
argument of latitude (one orbit = one turn of u from the first row) and writes to DIR
(default out/longrun-<scenario>/):
  longrun.json          wall time, peak RSS of the run, per orbit the worst and the mean
                        attitude error, the worst after acquisition (one orbit after the
                        first STABILIZE/POINT), the bound check (the last tenth of those
                        orbits no worse than 1.5 x the first tenth's worst + 1 deg)
  error_per_orbit.png   the worst attitude error of each orbit
Exit status 0, 1 with a one-line message (a failed run, no rows), 2 for a bad option.
"""
import argparse
import json
import math
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


class LongRunError(Exception):
    pass


def per_orbit(csv_path):
    """The whole orbits of the run (tools/adcs_harness/run/per_orbit_error.py: orbit 0 is the first, by the
    unwrapped argument of latitude); the last, partial one only if it is the only one."""
    from adcs_harness.run import per_orbit_error
    rows = per_orbit_error.per_orbit_stats(csv_path)
    whole = [o for o in rows if o["whole"]]
    return whole or rows[:1]


def run(args):
    import numpy as np
    out = Path(args.out) if args.out else ROOT / "out" / f"longrun-{Path(args.scenario).stem}"
    cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), args.scenario, "--build",
           str(args.build), "--single-process", "--direct", "--no-sim-log", "--no-plots", "--quiet",
           "--csv-every", str(args.csv_every), "--out", str(out)]
    if args.duration_s is not None:
        cmd += ["--duration-s", str(args.duration_s)]
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT)
    wall = time.monotonic() - t0
    # the largest descendant's peak RSS: the runner or adcs_sil1 (kB on Linux)
    rss_mb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    if r.returncode != 0:
        last = (r.stderr.strip().splitlines() or ["?"])[-1]
        raise LongRunError(f"the run failed (exit {r.returncode}): {last}")
    from adcs_harness.run import sil_run
    cols = sil_run.load_csv(out / "sil.csv")
    if cols is None or len(cols["t_s"]) < 2:
        raise LongRunError(f"{out / 'sil.csv'} has no rows")
    summary = json.loads((out / "summary.json").read_text())
    orbits = per_orbit(out / "sil.csv")
    det = summary.get("detumble_time_s")
    # acquired: one orbit after the first entry into a pointing mode (law (7) captures the
    # orbital frame within about an orbit); the bound is judged on the orbits after that
    t_acq = next((m["t_s"] for m in summary.get("mode_transitions") or []
                  if m["to"] in ("STABILIZE", "POINT")), None)
    period = summary.get("orbit_period_s") or 0.0
    settled = [o for o in orbits if t_acq is not None and o["t_start_s"] >= t_acq + period]
    res = {
        "scenario": args.scenario, "sim_time_s": summary.get("sim_time_s"),
        "days": (summary.get("sim_time_s") or 0.0) / 86400.0,
        "wall_s": round(wall, 1), "real_time_factor": summary.get("real_time_factor"),
        "peak_rss_mb": round(rss_mb, 1), "detumble_time_s": det, "acquired_s": t_acq,
        "orbits": len(orbits),
        "worst_after_acquisition_deg": max((o["max_deg"] for o in settled), default=None),
        "worst_orbit": max(settled, key=lambda o: o["max_deg"])["orbit"] if settled else None,
        "final_attitude_error_deg": summary.get("final_attitude_error_deg"),
        "per_orbit": orbits,
    }
    if settled:
        # bounded: the last tenth of the orbits no worse than the worst of the first tenth
        # after acquisition, times a margin -- growth orbit over orbit shows as a failure
        n = max(1, len(settled) // 10)
        early = max(o["max_deg"] for o in settled[:n])
        late = max(o["max_deg"] for o in settled[-n:])
        res["bounded"] = {"first_tenth_worst_deg": early, "last_tenth_worst_deg": late,
                          "ok": late <= 1.5 * early + 1.0}
    (out / "longrun.json").write_text(json.dumps(res, indent=2) + "\n")
    if not args.no_plots:
        plot(orbits, t_acq + period if t_acq is not None else None,
             out / "error_per_orbit.png", args.scenario, res["days"])
    return res, out


def plot(orbits, acq, path, name, days):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(9, 4))
    n = [o["orbit"] for o in orbits]
    ax.plot(n, [o["max_deg"] for o in orbits], "o-", ms=3, lw=0.8, label="worst in the orbit")
    ax.plot(n, [o["mean_deg"] for o in orbits], "s-", ms=2, lw=0.8, label="mean in the orbit")
    if acq is not None:
        first = next((o["orbit"] for o in orbits if o["t_start_s"] >= acq), None)
        if first is not None:
            ax.axvline(first - 0.5, color="gray", ls=":", label="acquired")
    ax.set_xlim(left=-0.5)
    ax.set_xlabel("orbit (0 = the first)")
    ax.set_ylabel("attitude error [deg]")
    ax.set_yscale("log")
    ax.grid(alpha=0.3)
    ax.legend()
    ax.set_title(f"{name}: attitude error per orbit over {days:.1f} days")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def fmt(x):
    return "-" if x is None else f"{x:.2f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("scenario", nargs="?", default="default_7d",
                    help="scenario name or .scn path (default: default_7d)")
    ap.add_argument("--duration-s", type=float, help="override the scenario's run length")
    ap.add_argument("--out", help="output directory (default out/longrun-<scenario>)")
    ap.add_argument("--csv-every", type=int, default=100,
                    help="CSV row every N cycles (default 100 = 10 s: 60,480 rows a week)")
    ap.add_argument("--build", default=str(ROOT / "build"), help="build directory")
    ap.add_argument("--no-plots", action="store_true", help="skip the PNG")
    args = ap.parse_args(argv)
    if args.csv_every < 1:
        ap.error("--csv-every must be >= 1")
    try:
        res, out = run(args)
    except (LongRunError, OSError, ValueError, KeyError) as e:
        print(f"[longrun] error: {e}", file=sys.stderr)
        return 1
    b = res.get("bounded") or {}
    print(f"[longrun] {res['scenario']}: {res['days']:.2f} days in {res['wall_s']:.0f} s "
          f"({res['real_time_factor'] or 0:.0f}x real time), peak RSS {res['peak_rss_mb']:.0f} MB; "
          f"{res['orbits']} orbits, worst after acquisition "
          f"{fmt(res['worst_after_acquisition_deg'])} deg "
          f"(orbit {res['worst_orbit']}); bounded: {b.get('ok')}; {out / 'longrun.json'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
