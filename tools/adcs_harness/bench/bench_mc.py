#!/usr/bin/env python3
"""Monte Carlo campaign benchmark (make bench; issue 17 item 8): runs per minute of the same
adcs_sil1 runs as a plain serial loop and as tools/adcs_harness/campaign/mc.py campaigns on a LocalCluster of 1 and
2 Dask workers, measured side by side in one invocation; the Dask scheduler's task throughput;
and from both the estimate of where a large cluster would saturate the scheduler.

How each figure is measured (same build, same machine, one after the other):
  - The campaign is sim/campaigns/<--campaign>.mc run with --runs and a
    constant `run.duration = <--duration-s> s` added (short runs: the per-run overhead shows).
  - Serial loop: the very generated scenarios of the 1-worker campaign
    (<out>/w1/scenarios/run_*.scn), each run by the same command the campaign runs
    (tools/adcs_harness/campaign/mc.py sil_command: sil_run.py --single-process --no-helpers ... --seed), one after
    the other with subprocess.run; wall time of the loop, run before and after the 2-worker
    campaign, the faster of the two counts (both printed).
  - Campaigns: `tools/adcs_harness/campaign/mc.py --workers N --out <out>/wN` as a subprocess; runs/min as mc.py
    measures it (from the cluster being up to the last result: start-up and report excluded;
    the whole command's wall time is printed too).
  - Per-run overhead = campaign per-run wall (1 worker: 60 / runs per min) / serial per-run
    wall - 1.  Speed-up = runs/min of 2 workers / runs/min of 1 worker.
  - Scheduler throughput: --tasks empty tasks (client.map of an identity, pure=False) on a
    LocalCluster of 2 workers, submitted at once, wall time until all are gathered.
  - Saturation: a cluster of C cores running tasks of b runs of T s each needs C / (b T)
    tasks per second from the scheduler; it saturates when that exceeds the measured
    throughput, so batches of b >= C / (throughput T) avoid it (printed for 100 x 32 cores,
    T = this benchmark's short run and a full default_mc run, --full-run-s).
Nothing here is asserted: the machine is shared; the figures are printed for the reader.
"""
import argparse
import json
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[3]


def campaign_file(src, dst, duration_s):
    """A copy of src with its scenario path absolute and the run length constant (its run
    count is left: tools/adcs_harness/campaign/mc.py --runs sets it, and only warns of the requirements that so few
    runs cannot demonstrate)."""
    out = []
    for ln in src.read_text().splitlines():
        key = ln.split("#", 1)[0].split("=", 1)[0].strip()
        if key == "campaign.scenario":
            rel = ln.split("=", 1)[1].split("#", 1)[0].strip()
            ln = f"campaign.scenario = {(src.parent / rel).resolve()}"
        out.append(ln)
    out.append(f"run.duration = {duration_s:g} s")
    dst.write_text("\n".join(out) + "\n")
    return dst


def run_campaign(py, build, mc, out, workers, runs):
    cmd = [py, str(ROOT / "tools" / "adcs_harness" / "campaign" / "mc.py"), "--build", str(build), "--workers", str(workers),
           "--runs", str(runs),
           "--out", str(out), str(mc)]
    t0 = time.monotonic()
    r = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if r.returncode not in (0, 3):  # 3: a requirement not demonstrated by so few runs
        sys.stderr.write(r.stderr)
        raise SystemExit(f"bench_mc: campaign failed ({r.returncode}): {' '.join(cmd)}")
    m = re.search(r"\((\d+) now, ([0-9.]+) runs/min\)", r.stderr)
    if not m:
        sys.stderr.write(r.stderr)
        raise SystemExit("bench_mc: no runs/min in tools/adcs_harness/campaign/mc.py's output")
    return {"runs": int(m.group(1)), "rpm": float(m.group(2)), "wall": wall}


def serial_loop(py, build, scen_dir, out):
    from adcs_harness.campaign import mc
    scns = sorted(scen_dir.glob("run_*.scn"))
    specs = []
    for s in scns:
        seed = None
        for ln in s.read_text().splitlines():
            if ln.startswith("run.seed"):
                seed = int(ln.split("=", 1)[1].split()[0])
        specs.append(mc.sil_command(py, build, s, seed, out / s.stem))
    t0 = time.monotonic()
    for cmd in specs:
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise SystemExit(f"bench_mc: serial run failed: {' '.join(cmd)}\n{r.stderr}")
    wall = time.monotonic() - t0
    return {"runs": len(specs), "rpm": len(specs) / wall * 60, "wall": wall}


def _identity(x):
    return x


def scheduler_throughput(n_tasks, workers=2):
    """Empty tasks per second through a LocalCluster's scheduler (submit all, gather all)."""
    import logging
    from distributed import Client, LocalCluster
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address=None,
                      silence_logs=logging.ERROR) as cluster, Client(cluster) as client:
        client.gather(client.map(_identity, range(50), pure=False))  # warm-up
        t0 = time.monotonic()
        futs = client.map(_identity, range(n_tasks), pure=False)
        client.gather(futs)
        return n_tasks / (time.monotonic() - t0)


def saturation_lines(thr, run_s_short, run_s_full, cores=100 * 32):
    lines = [f"\nScheduler saturation estimate for {cores // 32} nodes x 32 cores = {cores} "
             f"cores (measured scheduler throughput {thr:.0f} tasks/s):",
             f"  tasks/s needed = cores / (batch x run time); saturation when it exceeds "
             f"{thr:.0f} tasks/s",
             f"{'run time':>24s} {'batch':>6s} {'tasks/s needed':>15s} {'load':>7s}"]
    for label, t in ((f"{run_s_short:.2f} s (this bench)", run_s_short),
                     (f"{run_s_full:.2f} s (default_mc)", run_s_full)):
        for b in (1, 5, 20):
            need = cores / (b * t)
            lines.append(f"{label:>24s} {b:6d} {need:15.0f} {need / thr:6.0%}"
                         + ("  SATURATED" if need > thr else ""))
        bmin = cores / (thr * t)
        # half the throughput: the scheduler also moves results and heartbeats
        lines.append(f"{'':>24s} -> batch >= {max(1, int(bmin) + 1)} avoids saturation; "
                     f">= {max(1, int(2 * bmin) + 1)} keeps the scheduler under 50 %")
    return lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--campaign", default="default_mc")
    ap.add_argument("--runs", type=int, default=24, help="runs per configuration (default 24)")
    ap.add_argument("--duration-s", type=float, default=300.0,
                    help="simulated length of each run (default 300 s)")
    ap.add_argument("--tasks", type=int, default=2000,
                    help="empty tasks for the scheduler throughput (default 2000)")
    ap.add_argument("--full-run-s", type=float, default=None,
                    help="wall time of one full default_mc run for the estimate (default: "
                         "the median of out/mc/default_mc/timing.parquet, else 5 s)")
    args = ap.parse_args(argv)
    build = Path(args.build).resolve()
    py = str(ROOT / ".venv" / "bin" / "python") if (ROOT / ".venv" / "bin" / "python").exists() \
        else sys.executable
    tmp = build / "bench-mc"
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    src = ROOT / "sim" / "campaigns" / f"{args.campaign}.mc"
    mc = campaign_file(src, tmp / f"bench_{args.campaign}.mc", args.duration_s)
    w1 = run_campaign(py, build, mc, tmp / "w1", 1, args.runs)
    ser_a = serial_loop(py, build, tmp / "w1" / "scenarios", tmp / "serial_a")
    w2 = run_campaign(py, build, mc, tmp / "w2", 2, args.runs)
    # the loop again after the campaigns (the machine is shared): the faster one counts
    ser_b = serial_loop(py, build, tmp / "w1" / "scenarios", tmp / "serial_b")
    ser = min(ser_a, ser_b, key=lambda r: r["wall"])
    thr = scheduler_throughput(args.tasks)
    full = args.full_run_s
    src_full = "--full-run-s"
    if full is None:
        tp = ROOT / "out" / "mc" / "default_mc" / "timing.parquet"
        full, src_full = 5.0, "nominal"
        if tp.exists():
            import pandas as pd
            w = pd.read_parquet(tp)["run_wall_s"].dropna()
            if len(w):
                full, src_full = float(w.median()), f"median of {len(w)} runs in {tp.name}"
    per_ser = ser["wall"] / ser["runs"]
    print(f"\nMonte Carlo benchmark: {args.campaign}, {args.runs} runs of "
          f"{args.duration_s:g} s simulated each (outputs in {tmp})")
    print(f"{'configuration':30s} {'runs':>5s} {'runs/min':>9s} {'s/run':>7s} "
          f"{'overhead':>9s} {'speed-up':>9s} {'cmd wall [s]':>13s}")
    for name, r in (("serial loop (subprocess.run)", ser),
                    ("serial loop, other pass", ser_b if ser is ser_a else ser_a),
                    ("mc.py, 1 Dask worker", w1),
                    ("mc.py, 2 Dask workers", w2)):
        s_run = 60.0 / r["rpm"]
        ovh = "-" if r in (ser_a, ser_b) else f"{100 * (s_run / per_ser - 1):+.1f} %"
        if r is w2:
            ovh = f"{100 * (2 * s_run / per_ser - 1):+.1f} %"  # per worker-run
        spd = f"{w2['rpm'] / w1['rpm']:.2f}x" if r is w2 else "-"
        print(f"{name:30s} {r['runs']:5d} {r['rpm']:9.1f} {s_run:7.3f} {ovh:>9s} {spd:>9s} "
              f"{r['wall']:13.1f}")
    print("overhead: campaign per-run wall (2 workers: x2, per worker) against the serial "
          "loop's; speed-up: 2 workers / 1 worker (targets of issue 17: <= 5 %, >= 1.8x on "
          "2 quiet cores; not asserted)")
    print(f"\nDask scheduler throughput (LocalCluster, 2 workers, {args.tasks} empty tasks): "
          f"{thr:.0f} tasks/s")
    for ln in saturation_lines(thr, per_ser, full):
        print(ln)
    print(f"  (default_mc run time: {src_full}; tools/adcs_harness/campaign/mc.py's batch is "
          "campaign.batch, else min(20, runs / (8 workers)))")
    (tmp / "bench_mc.json").write_text(json.dumps(
        {"serial": ser, "serial_passes": [ser_a, ser_b], "w1": w1, "w2": w2,
         "scheduler_tasks_per_s": thr,
         "full_run_s": full}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
