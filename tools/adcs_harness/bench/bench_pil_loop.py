#!/usr/bin/env python3
"""Closed-loop speed: the same scenario flown by the flight image on QEMU netduinoplus2
(sil_run.py --pil) and by the host build (sil_run.py --single-process), side by side in one
run, as simulated seconds per wall second, plus the target's own instruction count per cycle.
The ratio is what matters (both share the machine and its load at that moment).

  tools/adcs_harness/bench/bench_pil_loop.py [--build DIR] [--duration-s S]"""
import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def fly(build, out, duration, pil):
    cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), "default", "--build", str(build), "--can",
           "--duration-s", str(duration), "--no-plots", "--quiet", "--out", str(out), "--timeout-s", "60"]
    cmd.append("--pil" if pil else "--single-process")
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise RuntimeError(f"{'PIL' if pil else 'SIL'} run failed: {r.stderr.strip()[-400:]}")
    return json.loads((out / "summary.json").read_text())


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--build", default="build")
    ap.add_argument("--duration-s", type=float, default=120.0, help="simulated seconds (default 120)")
    args = ap.parse_args(argv)
    try:
        with tempfile.TemporaryDirectory() as tmp:
            pil = fly(args.build, Path(tmp) / "pil", args.duration_s, True)
            sil = fly(args.build, Path(tmp) / "sil", args.duration_s, False)
    except RuntimeError as e:
        print(f"bench-pil-loop: {e}", file=sys.stderr)
        return 1
    ins = pil["target"]["insns_per_cycle"]
    print(f"\nclosed loop, default scenario, {args.duration_s:.0f} s simulated, measured side by side:")
    print(f"  {'flight image on QEMU netduinoplus2 (PIL)':<44}{pil['real_time_factor']:>10.0f}x real time")
    print(f"  {'host build (SIL, one process)':<44}{sil['real_time_factor']:>10.0f}x real time")
    print(f"  SIL/PIL speed ratio: {sil['real_time_factor'] / pil['real_time_factor']:.0f}; target instructions "
          f"per cycle: mean {ins['mean']:.0f}, p99 {ins['p99']:.0f}, max {ins['max']:.0f}")
    print("  (PIL cost is the emulated USARTs' byte-at-a-time handshake with the host, not the firmware)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
