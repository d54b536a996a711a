#!/usr/bin/env python3
"""SIL benchmark (make bench): real-time factor of the two-process LCM lockstep and of the
single-process memq:// mode on a scenario (default: `default`, full length), the measured LCM
round trip, and the wall time per firmware cycle, printed as one table.

How each figure is measured (all side by side on this machine, same build):
  - RTF = simulated time / wall time of the plant's run loop (run_stats.json).
  - LCM round trip = wall time inside the lockstep exchange per cycle (publish sample ->
    answer decoded) with the TEST-ONLY stand-in firmware, whose cycle costs ~0.1 us: what is
    left is LCM transport + encode/decode + the two process wake-ups.
  - Firmware cycle = wall time inside the firmware's cycle in the real single-process run
    (timed on every 8th cycle and scaled).
  - The single-process run is made twice; the faster one is checked against its target.  It
    uses the second core for two helper processes (orbit/field knots ahead, file writer);
    the --no-helpers row is the same run on one core.
  - Plant = plant integration wall time per firmware cycle (10 steps at 100 Hz).
The two-process run is measured without lcm-logger (it would compete for the 2 cores);
`sil_run.py` runs with it by default.
"""
import argparse
import json
import subprocess
import sys
import shutil
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def run(build, scenario, out, extra, duration=None):
    cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), "--build", build, "--out", str(out),
           "--no-plots", "--no-live-log", "--quiet", *extra, scenario]
    if duration:
        cmd[2:2] = ["--duration-s", str(duration)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.stderr.write(r.stderr)
        raise SystemExit(f"bench_sil: run failed: {' '.join(cmd)}")
    return json.loads((out / "run_stats.json").read_text())


def per_cycle_us(st, key):
    return 1e6 * st[key] / max(1, st["cycles"])


def physics_us(st):
    """Plant integration + the plant's sensor models + the firmware's cycle, per cycle."""
    return sum(per_cycle_us(st, k) for k in ("wall_plant_s", "wall_sensors_s", "wall_fw_s"))


def direct_line(direct, memq):
    """Issue 17 item 7: what a run costs beyond its physics.  The transport's share is the
    exchange time (publish .. answer decoded, which holds the firmware's cycle) less the
    firmware's cycle, from the same sampled cycles of the same run, so machine load scales
    both alike; the wall time per cycle is printed beside it."""
    lines = []
    for name, st in (("direct (no bus)", direct), ("memq, same options", memq)):
        phys = physics_us(st)
        tr = per_cycle_us(st, "wall_exchange_s") - per_cycle_us(st, "wall_fw_s")
        wall = 1e6 * st["wall_time_s"] / max(1, st["cycles"])
        lines.append(f"  {name:20s} physics {phys:5.2f} us/cycle (plant "
                     f"{per_cycle_us(st, 'wall_plant_s'):.2f}, sensor models "
                     f"{per_cycle_us(st, 'wall_sensors_s'):.2f}, firmware "
                     f"{per_cycle_us(st, 'wall_fw_s'):.2f}), transport {tr:5.2f} us/cycle = "
                     f"{100 * tr / phys:4.1f} % of it; wall {wall:.2f} us/cycle = "
                     f"{wall / phys:.2f} x physics ({st['real_time_factor']:.0f}x real time)")
    tr_d = per_cycle_us(direct, "wall_exchange_s") - per_cycle_us(direct, "wall_fw_s")
    verdict = "met" if tr_d <= 0.10 * physics_us(direct) else "NOT met"
    return ("\nper-run cost beyond plant + firmware (target for the campaigns' direct transport:"
            f" <= 10 %: {verdict}):\n" + "\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build")
    ap.add_argument("--scenario", default="default")
    ap.add_argument("--duration-s", type=float, help="shorten the runs (default: full scenario)")
    ap.add_argument("--standin", action="store_true",
                    help="only the test stand-ins exist yet: measure the harness alone")
    ap.add_argument("--no-can", action="store_true", help="skip the --can (TCU over CAN) rows")
    args = ap.parse_args()
    tmp = Path(args.build).resolve() / "bench-sil"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    scn = args.scenario
    rows = []
    # Stand-in runs: transport cost alone.  Their scenario file is not interpreted.
    stand_scn = str(ROOT / "sim" / "scenarios" / f"{scn}.scn")
    if not Path(stand_scn).exists():
        stand_scn = str(ROOT / "tests" / "e2e" / "standin.scn")
    sd = args.duration_s or 3000.0
    s2 = run(args.build, stand_scn, tmp / "standin2", ["--standin"], sd)
    s1 = run(args.build, stand_scn, tmp / "standin1", ["--standin", "--single-process"], sd)
    rtt_runs = [per_cycle_us(s2, "wall_exchange_s")]
    memq_us = per_cycle_us(s1, "wall_exchange_s")
    rows.append(("stand-ins, 2 processes (udpm)", s2, None))
    rows.append(("stand-ins, 1 process (memq)", s1, None))
    r2 = r1 = None
    if not args.standin:
        r2 = run(args.build, scn, tmp / "real2", [], args.duration_s)
        # Single process twice (it is short and the machine is shared): the faster one counts,
        # both are printed.
        r1a = run(args.build, scn, tmp / "real1", ["--single-process"], args.duration_s)
        r1b = run(args.build, scn, tmp / "real1b", ["--single-process"], args.duration_s)
        r1 = min(r1a, r1b, key=lambda st: st["wall_time_s"])
        rows.append((f"{scn}, 2 processes (udpm)", r2, 1000.0))
        rows.append((f"{scn}, 1 process (memq)", r1a, 20000.0))
        rows.append((f"{scn}, 1 process (memq), again", r1b, 20000.0))
        r1n = run(args.build, scn, tmp / "real1n", ["--single-process", "--no-helpers"],
                  args.duration_s)
        rows.append((f"{scn}, 1 process, --no-helpers", r1n, None))
        # The campaigns' transport (tools/adcs_harness/campaign/mc.py): no bus, no helpers, no sim log.  Twice, as
        # the memq run; the memq --no-helpers run above is its like-for-like comparison.
        campaign = ["--single-process", "--direct", "--no-helpers", "--no-sim-log"]
        r1d = min((run(args.build, scn, tmp / f"direct{i}", campaign, args.duration_s)
                   for i in (1, 2)), key=lambda st: st["wall_time_s"])
        rows.append((f"{scn}, 1 process, direct", r1d, None))
        if not args.no_can:
            c2 = run(args.build, scn, tmp / "can2", ["--can"], args.duration_s)
            c1 = run(args.build, scn, tmp / "can1", ["--can", "--single-process"], args.duration_s)
            rows.append((f"{scn} --can, 2 processes", c2, None))
            rows.append((f"{scn} --can, 1 process", c1, None))

    # Round trip measured again after the real runs (the machine is shared): the lower one.
    s2b = run(args.build, stand_scn, tmp / "standin2b", ["--standin"], sd)
    rtt_runs.append(per_cycle_us(s2b, "wall_exchange_s"))
    rtt_us = min(rtt_runs)
    s1b = run(args.build, stand_scn, tmp / "standin1b", ["--standin", "--single-process"], sd)
    memq_us = min(memq_us, per_cycle_us(s1b, "wall_exchange_s"))
    print(f"\nSIL benchmark ({'stand-ins only' if args.standin else scn}; outputs in {tmp})")
    print(f"{'run':34s} {'sim [s]':>9s} {'wall [s]':>9s} {'RTF':>9s} {'target':>8s} "
          f"{'exch us/cyc':>11s} {'plant us/cyc':>12s}")
    for name, st, target in rows:
        print(f"{name:34s} {st['sim_time_s']:9.0f} {st['wall_time_s']:9.3f} "
              f"{st['real_time_factor']:8.0f}x {(f'{target:.0f}x' if target else '-'):>8s} "
              f"{per_cycle_us(st, 'wall_exchange_s'):11.2f} {per_cycle_us(st, 'wall_plant_s'):12.2f}")
    bound = 0.1 / (rtt_us * 1e-6)
    print(f"\nLCM round trip (udpm, 2 processes, stand-in firmware): {rtt_us:.1f} us per cycle"
          f" (lower of {rtt_runs[0]:.1f} before and {rtt_runs[1]:.1f} after the real runs)"
          f"\n   -> round-trip bound 0.1 s / RTT = {bound:.0f}x real time")
    print(f"memq:// exchange (1 process, stand-in firmware):       {memq_us:.2f} us per cycle"
          " (lower of two runs)")
    if r1 is not None:
        print(direct_line(r1d, r1n))
        fw_us = per_cycle_us(r1, "wall_fw_s")
        print(f"firmware cycle (real app, timed in the 1-process run): {fw_us:.2f} us per cycle")
        print(f"plant (10 steps at 100 Hz):                           "
              f"{per_cycle_us(r1, 'wall_plant_s'):.2f} us per cycle")
        print(f"two-process lockstep: {r2['real_time_factor']:.0f}x = "
              f"{100 * r2['real_time_factor'] / bound:.0f} % of the round-trip bound; "
              f"targets: 2-process >= 1000x: {'met' if r2['real_time_factor'] >= 1000 else 'NOT met'}, "
              f"1-process >= 20000x: {'met' if r1['real_time_factor'] >= 20000 else 'NOT met'} "
              f"({r1['real_time_factor']:.0f}x, the faster of the two runs)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
