#!/usr/bin/env python3
"""Firmware cycle cost: instructions per cycle on the target (Cortex-M4F under QEMU with
-icount, counted by the PIL image itself) and on the host (valgrind callgrind, inclusive
cost of adcs_app_cycle), over the same recorded SIL input sequence.  Instruction counts do
not depend on machine load, so the two columns compare side by side in one run."""
import argparse
import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
BUDGET = 50000


def host_insns(pil_host: Path, pil_in: Path, cycles: int) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        cg = Path(tmp) / "callgrind.out"
        subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg}",
                        "--toggle-collect=adcs_app_cycle", str(pil_host), str(pil_in),
                        str(Path(tmp) / "out.bin")], check=True, capture_output=True)
        text = subprocess.run(["callgrind_annotate", str(cg)], check=True, capture_output=True,
                              text=True).stdout
    m = re.search(r"^\s*([\d,]+)\s+\(100\.0%\)\s+PROGRAM TOTALS", text, re.M)
    if not m:
        raise RuntimeError("callgrind_annotate printed no program total")
    return int(m.group(1).replace(",", "")) / cycles


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--build", type=Path, default=ROOT / "build")
    ap.add_argument("--duration-s", type=float, default=600.0, help="SIL run to record [s]")
    args = ap.parse_args()
    work = args.build.resolve() / "pil-bench"
    rc = subprocess.call([sys.executable, str(ROOT / "tools" / "adcs_harness" / "pil" / "pil.py"), "--build",
                          str(args.build), "--work", str(work), "--duration-s",
                          str(args.duration_s)], stdout=subprocess.DEVNULL)
    if rc != 0:
        print("bench-pil: the PIL replay failed (run make pil for details)", file=sys.stderr)
        return 1
    res = json.loads((work / "pil_result.json").read_text())
    tgt = res["target_insns_per_cycle"]
    cycles = res["cycles"]
    host = host_insns(args.build.resolve() / "host" / "pil_host", work / "pil_in.bin", cycles)
    print(f"\nfirmware cycle cost over {cycles} recorded cycles (default scenario, "
          f"{args.duration_s:g} s), instructions per cycle:")
    print(f"  {'build':<34}{'mean':>10}{'p99':>10}{'max':>10}{'budget':>10}{'mean/budget':>13}")
    print(f"  {'Cortex-M4F (QEMU icount, +-40)':<34}{tgt['mean']:>10.0f}{tgt['p99']:>10}"
          f"{tgt['max']:>10}{BUDGET:>10}{tgt['mean'] / BUDGET:>13.2f}")
    print(f"  {'x86-64 host -O3 (callgrind)':<34}{host:>10.0f}{'-':>10}{'-':>10}{'-':>10}"
          f"{'-':>13}")
    print(f"  target/host instruction ratio: {tgt['mean'] / host:.2f}")
    return 0 if tgt["max"] <= BUDGET else 1


if __name__ == "__main__":
    sys.exit(main())
