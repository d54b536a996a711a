"""One batch of Monte Carlo runs, executed on a Dask worker (tools/adcs_harness/campaign/mc.py).

tools/adcs_harness/campaign/mc.py ships this module to the workers by value (cloudpickle), so a worker needs no
PYTHONPATH: only the same Python packages, and the repository and its build at the same
path (each run is `python tools/adcs_harness/run/sil_run.py <generated.scn> --single-process ...`).
"""
import ctypes
import json
import math
import os
import shutil
import signal
import socket
import subprocess
import time
from pathlib import Path

from adcs_harness.campaign import mc_campaign

# Wall-clock figures: they vary run to run, so they stay out of runs.parquet (timing.parquet).
TIMING_KEYS = ("wall_time_s", "real_time_factor", "wall_time_total_s", "run_wall_s")


def _die_with_parent():
    """The run ends when its worker does (killed worker, cluster closed on Ctrl-C): no
    orphaned SIL keeps running (Linux prctl PR_SET_PDEATHSIG)."""
    try:
        ctypes.CDLL("libc.so.6", use_errno=True).prctl(1, signal.SIGTERM)
    except OSError:
        pass


def flatten(summary):
    """summary.json -> its scalar figures (lists such as mode_transitions are left out;
    n_mode_transitions counts them)."""
    return {k: v for k, v in summary.items()
            if v is None or isinstance(v, (bool, int, float, str))}


def run_one(spec, requirements):
    """spec: index, seed, scenario, out (run directory), cmd, timeout_s.  -> result row."""
    out = Path(spec["out"])
    out.parent.mkdir(parents=True, exist_ok=True)
    # A directory of this attempt's own: a retry elsewhere (its worker was killed) never
    # meets the outputs or the lock of the attempt that died.
    work = out.parent / f".{out.name}.{socket.gethostname()}-{os.getpid()}-{time.time_ns()}"
    cmd = list(spec["cmd"])
    cmd[cmd.index("--out") + 1] = str(work)
    t0 = time.monotonic()
    row = {"index": spec["index"], "seed": spec["seed"], **spec["inputs"]}
    # setpriv (util-linux) sets the parent-death signal in the child itself, so Popen can
    # use vfork: a preexec_fn forces a full fork of the large worker process (~10-20 ms a run)
    setpriv = shutil.which("setpriv")
    if setpriv:
        p = subprocess.Popen([setpriv, "--pdeathsig", "TERM", "--", *cmd],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    else:
        p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                             preexec_fn=_die_with_parent)
    try:
        _, err = p.communicate(timeout=spec["timeout_s"])
        rc, err_tail = p.returncode, (err.strip().splitlines() or [""])[-1]
    except subprocess.TimeoutExpired:
        # SIGTERM first: sil_run.py then stops its adcs_sil1 (a SIGKILL would orphan it)
        p.terminate()
        try:
            p.communicate(timeout=30)
        except subprocess.TimeoutExpired:
            p.kill()
            p.communicate()
        rc, err_tail = None, f"no result within {spec['timeout_s']:g} s (campaign.timeout)"
    row["run_wall_s"] = round(time.monotonic() - t0, 3)
    summary = {}
    sp = work / "summary.json"
    if sp.exists():
        try:
            summary = json.loads(sp.read_text())
        except ValueError:
            summary = {}
    figs = flatten(summary)
    sil_status = figs.pop("status", None)
    error = figs.pop("error", None)
    # the run's own index, seed and inputs win over the summary's (its seed is the same)
    row.update({k: v for k, v in figs.items() if k not in row and k != "scenario"})
    row["sil_status"] = sil_status
    passed = {}
    for name, expr in requirements:
        passed[f"req.{name}"] = bool(expr.evaluate(summary)) if sil_status == "ok" else False
    row.update(passed)
    if rc is None:
        status, error = "timeout", err_tail
    elif rc in (130, 143) or sil_status == "interrupted":
        status = "interrupted"  # not a result: the run is done again on resume
    elif rc != 0 or sil_status != "ok":
        status = "failed"
        error = error or err_tail or f"sil_run.py exited {rc}"
    elif summary.get("non_finite"):
        status, error = "nan", "non-finite figures: " + ", ".join(summary["non_finite"])
    elif not all(passed.values()):
        status = "requirement_missed"
        error = "missed: " + ", ".join(k[4:] for k, v in passed.items() if not v)
    else:
        status = "ok"
    row["status"] = status
    row["error"] = error if status != "ok" else None
    row["exit_code"] = rc
    if status == "ok":
        shutil.rmtree(work, ignore_errors=True)
    elif status != "interrupted" and work.exists():  # kept: the outputs of a run that failed
        shutil.rmtree(out, ignore_errors=True)
        work.rename(out)
    else:
        shutil.rmtree(work, ignore_errors=True)
    for k, v in list(row.items()):
        if isinstance(v, float) and not math.isfinite(v):
            row[k] = None
    return row


def run_batch(specs, requirements, names):
    """requirements: (name, expression text) pairs, parsed here against the summary figure
    names: plain data travels to any scheduler, objects of this code's classes would not
    (distributed unpickles them on the scheduler, which has no tools/ on its path)."""
    reqs = [(n, mc_campaign.Expr(text, names)) for n, text in requirements]
    return [run_one(s, reqs) for s in specs]
