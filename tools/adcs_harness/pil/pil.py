#!/usr/bin/env python3
"""Processor-in-the-loop: replay a sensor sequence recorded from a SIL run through the
cross-compiled firmware under QEMU (mps2-an386, Cortex-M4F) and through the host build, and
compare the two.

Steps: (1) run a SIL scenario (single-process) or take an existing log; (2) extract the
firmware's sensor inputs (channel ADCS_SENSORS, one per sequence number) into fixed
little-endian records (firmware/pil/pil_record.h); (3) run build/host/pil_host and the PIL
ELF under qemu-system-arm -icount shift=0 (1 ns per instruction, so the target counts its
own instructions per cycle); (4) compare: mode decisions, enables and validity must be
identical; duties, voltages and dipoles within --tol (float results differ only where
glibc's and newlib's libm differ in the last bits).

Exit status 0 when the two agree, 1 when they do not, 2 on a usage or run error.
"""
import argparse
import json
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]
from adcs_harness.run import adcs_io  # noqa: E402  (the record layouts, from firmware/hal/adcs_io.h via the build)

# The commands compared within --tol; every integer field of the output record is compared
# exactly (decisions, enables, counters: derived from the contract, so a new one is too).
COMMAND_FIELDS = ("pwm_duty", "wheel_voltage", "dipole_B", "coil_on_time_s")


def exact_fields(io):
    return [n for n in io.cycle_output.int_names if n != "insns"]


def command_fields(io):
    return [e for f in COMMAND_FIELDS for e in io.cycle_output.elements(f)]


def fail(msg, code=2):
    print(f"pil: {msg}", file=sys.stderr)
    sys.exit(code)


def extract(log_path: Path, out_path: Path, build: Path, max_cycles: int, io) -> int:
    sys.path.insert(0, str(build / "gen" / "lcm" / "py"))
    try:
        import lcm
        from adcs import sensor_sample_t
    except ImportError as e:
        fail(f"cannot import the generated LCM types from {build}/gen/lcm/py: {e}")
    seen, n = set(), 0
    with open(out_path, "wb") as f:
        for ev in lcm.EventLog(str(log_path), "r"):
            if ev.channel != "ADCS_SENSORS":
                continue
            s = sensor_sample_t.decode(ev.data)
            if s.flags & sensor_sample_t.FLAG_END or s.seq in seen:
                continue  # end marker, or a re-publish of a sample already taken
            seen.add(s.seq)
            f.write(io.sensor_input.pack(sample_values(s, io.sensor_input)))
            n += 1
            if max_cycles and n >= max_cycles:
                break
    return n


def sample_values(s, rec):
    """An LCM sensor_sample_t as the record's flattened values, field by field by name
    (integers as the unsigned C fields hold them)."""
    vals = {}
    for f in rec.fields:
        v = getattr(s, f["name"])
        elems = [v] if f["n"] == 1 else list(v)
        if not f["float"]:
            elems = [int(x) & ((1 << (8 * f["esize"])) - 1) for x in elems]
        vals.update(zip(rec.elements(f["name"]), elems))
    return vals


def read_out(path: Path, io):
    try:
        return io.cycle_output.unpack_all(path.read_bytes())
    except ValueError as e:
        fail(f"{path}: {e}")


def compare(host, target, tol, exact, commands):
    if len(host) != len(target):
        return {"ok": False, "why": f"{len(host)} host records vs {len(target)} target records"}
    mismatch_exact, max_diff, worst = 0, 0.0, None
    for h, t in zip(host, target):
        if any(h[k] != t[k] for k in exact):
            mismatch_exact += 1
            if worst is None:
                worst = {k: (h[k], t[k]) for k in exact if h[k] != t[k]} | {"seq": h["seq"]}
        for k in commands:
            d = abs(h[k] - t[k])
            if d > max_diff:
                max_diff = d
    modes = sorted({h["mode"] for h in host})
    ok = mismatch_exact == 0 and max_diff <= tol
    return {"ok": ok, "cycles": len(host), "exact_mismatches": mismatch_exact,
            "first_exact_mismatch": worst, "max_command_diff": max_diff, "tolerance": tol,
            "modes_seen": modes}


def main():
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", type=Path, default=ROOT / "build")
    ap.add_argument("--work", type=Path, default=None, help="work directory (default BUILD/pil)")
    ap.add_argument("--scenario", default="default", help="SIL scenario to record from")
    ap.add_argument("--duration-s", type=float, default=5730.0, help="SIL run length [s]")
    ap.add_argument("--log", type=Path, help="use this SIL log instead of running the SIL")
    ap.add_argument("--max-cycles", type=int, default=0, help="replay at most N cycles")
    ap.add_argument("--tol", type=float, default=1e-3,
                    help="max |host - target| for duties [-], voltages [V], dipoles [A m^2]")
    ap.add_argument("--qemu-timeout-s", type=float, default=600.0)
    args = ap.parse_args()

    build = args.build.resolve()
    try:
        io = adcs_io.load(build)
    except adcs_io.IoContractError as e:
        fail(str(e))
    work = (args.work or build / "pil").resolve()
    work.mkdir(parents=True, exist_ok=True)
    pil_elf = build / "arm-m4f" / "adcs_pil_mps2.elf"
    pil_host = build / "host" / "pil_host"
    for p in (pil_elf, pil_host):
        if not p.exists():
            fail(f"missing {p}: build it first (make pil)")
    if shutil.which("qemu-system-arm") is None:
        fail("qemu-system-arm not found (Debian package qemu-system-arm)")

    log = args.log
    if log is None:
        sil_out = work / "sil"
        cmd = [sys.executable, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), args.scenario,
               "--build", str(build), "--out", str(sil_out), "--single-process",
               "--duration-s", str(args.duration_s), "--no-plots", "--quiet"]
        if subprocess.call(cmd) != 0:
            fail(f"SIL run failed: {' '.join(cmd)}")
        log = sil_out / "sil_sim.lcmlog"
    if not log.exists():
        fail(f"no SIL log at {log}")
    n = extract(log, work / "pil_in.bin", build, args.max_cycles, io)
    if n == 0:
        fail(f"no sensor samples in {log}")

    rc = subprocess.call([str(pil_host), str(work / "pil_in.bin"), str(work / "host_out.bin")])
    if rc != 0:
        fail(f"host PIL runner failed with status {rc}")
    (work / "pil_out.bin").unlink(missing_ok=True)
    qemu = ["qemu-system-arm", "-M", "mps2-an386", "-nographic", "-monitor", "none",
            "-semihosting-config", "enable=on,target=native", "-icount", "shift=0",
            "-kernel", str(pil_elf)]
    try:
        rc = subprocess.run(qemu, cwd=work, timeout=args.qemu_timeout_s,
                            stdin=subprocess.DEVNULL).returncode
    except subprocess.TimeoutExpired:
        fail(f"QEMU did not finish within {args.qemu_timeout_s} s")
    if rc != 0:
        fail(f"target PIL run failed with status {rc}")
    shutil.move(work / "pil_out.bin", work / "target_out.bin")

    host, target = read_out(work / "host_out.bin", io), read_out(work / "target_out.bin", io)
    res = compare(host, target, args.tol, exact_fields(io), command_fields(io))
    insns = sorted(t["insns"] for t in target)
    if insns:
        res["target_insns_per_cycle"] = {
            "mean": sum(insns) / len(insns), "p99": insns[int(0.99 * (len(insns) - 1))],
            "max": insns[-1], "resolution": 40, "budget": 50000}
    res["input_cycles"] = n
    (work / "pil_result.json").write_text(json.dumps(res, indent=2) + "\n")
    print(f"pil: {res.get('cycles', 0)} cycles replayed; modes {res.get('modes_seen')}; "
          f"exact-field mismatches {res.get('exact_mismatches')}; max command diff "
          f"{res.get('max_command_diff', float('nan')):.3g} (tol {args.tol:g})")
    if insns:
        ti = res["target_insns_per_cycle"]
        print(f"pil: target instructions per cycle: mean {ti['mean']:.0f}, p99 {ti['p99']}, "
              f"max {ti['max']} (budget 50000, resolution 40)")
    print(f"pil: {'PASS' if res['ok'] else 'FAIL'}  ({work / 'pil_result.json'})")
    return 0 if res["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
