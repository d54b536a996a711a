"""Run a Monte Carlo campaign (sim/campaigns/*.mc) of single-process SIL runs on Dask.

Each run is `tools/adcs_harness/run/sil_run.py <generated.scn> --single-process --direct` (no message bus;
the same bytes as the memq run that a run's printed reproduce command makes) on a scenario
generated from the campaign: `include = <base scenario>`, the run's noise seed and its drawn dispersions
(tools/adcs_harness/campaign/mc_campaign.py documents the file format and how seeds derive from the master seed and
the run index).  Runs go to dask.distributed in batches: by default an embedded LocalCluster
(worker processes on 127.0.0.1, one per core, dashboard off); --scheduler tcp://HOST:PORT
uses an existing cluster, whose workers need the same Python packages (.venv) and the
repository, its build and the --out directory at the same paths (one machine, or a shared
file system); this tool's Python code is shipped to them.

Outputs in --out (default out/mc/<campaign>/):
  runs.parquet    one row per finished run: index, seed, every dispersed input (vectors as
                  key[i]; direction() also as key.magnitude), fault.<s>.<n>.active, every scalar summary.json figure, req.<name>
                  (passed), status (ok, failed, timeout, nan, requirement_missed), error;
                  independent of worker count and finishing order (wall-clock figures are in
                  timing.parquet).  Always whole: written to a temporary name and renamed
  parts/          results of finished batches not yet merged (JSON, each renamed into place)
  scenarios/      run_NNNNNN.scn, the generated scenario of each run
  runs/           run_NNNNNN/ outputs (sil.csv ...) of the runs that did not pass
  worst/          run_NNNNNN/ every output (sil.csv, sim log, plots) of the --worst K runs of
                  smallest margin of the first requirement, re-run after the campaign by
                  their reproduce command (--out changed)
  state.json      campaign fingerprint and "status": complete | interrupted
  report.md, *.png  tools/adcs_harness/campaign/mc_report.py
Ctrl-C (or SIGTERM) keeps every finished run; running the same command again on the same
--out resumes and runs only what is missing.  A failed run is a result row, not an error.

Exit status:
  0    campaign complete, every requirement demonstrated
  1    internal error
  2    bad campaign file or option (nothing run)
  3    campaign complete, a requirement not demonstrated (see report.md)
  4    the outputs could not be written
  5    the cluster failed (scheduler unreachable, runs lost after retries)
  130  interrupted (SIGINT; 143: SIGTERM): finished runs kept, state.json "interrupted"
"""
import argparse
import hashlib
import json
import math
import os
import shutil
import signal
import sys
import time
from pathlib import Path
from adcs_harness.campaign import mc_campaign  # noqa: E402
from adcs_harness.campaign import mc_worker  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]
EXIT_REQ, EXIT_IO, EXIT_CLUSTER = 3, 4, 5


class McError(Exception):
    def __init__(self, msg, status):
        super().__init__(msg)
        self.status = status


class Interrupted(BaseException):
    """Raised by the signal handler wherever the main thread is: a BaseException, like
    KeyboardInterrupt, so that no `except Exception` (ours around a batch's result, or
    one inside distributed) takes it for a failure."""


def log(msg):
    print(f"[mc] {msg}", file=sys.stderr, flush=True)


def _on_signal(sig, frame):
    _on_signal.sig = sig
    # once: what follows (closing the cluster, writing the table) is short and must finish
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise Interrupted()


_on_signal.sig = None


def fingerprint(c):
    """What makes two invocations the same campaign: the file without its run count (--runs
    extends a campaign) and the base scenario."""
    lines = [ln for ln in c.path.read_text().splitlines()
             if not ln.split("#", 1)[0].strip().startswith("campaign.runs")]
    h = hashlib.sha256("\n".join(lines).encode())
    h.update(c.scenario.read_bytes())
    return h.hexdigest()


class _Call:
    """A call that runs when unpickled: the task is cloudpickle.loads(bytes), which every
    Dask node can import, so neither the scheduler (which unpickles task graphs) nor a
    worker needs tools/ on its path; the code travels by value in the bytes."""

    def __init__(self, f, *args):
        self.f, self.args = f, args

    def __reduce__(self):
        return self.f, self.args


def write_atomic(path, data):
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
    try:
        tmp.write_bytes(data)
        os.replace(tmp, path)
    except OSError as e:
        tmp.unlink(missing_ok=True)
        raise McError(f"cannot write {path}: {e.strerror}", EXIT_IO)


def load_done(out):
    """Rows of the finished runs: runs.parquet plus unmerged batch parts -> {index: row}."""
    rows = {}
    rp = out / "runs.parquet"
    if rp.exists():
        import pandas as pd
        df = pd.read_parquet(rp)
        tp = out / "timing.parquet"
        if tp.exists():
            df = df.merge(pd.read_parquet(tp), on="index", how="left")
        for r in df.to_dict("records"):
            rows[int(r["index"])] = {k: _py(v) for k, v in r.items()}
    for p in sorted((out / "parts").glob("*.json")):
        try:
            for r in json.loads(p.read_text()):
                rows[int(r["index"])] = r
        except (ValueError, KeyError):
            log(f"ignoring unreadable part {p.name}")  # renamed in whole: not ours
    return rows


def _py(v):
    """A pandas cell -> plain Python (NaN of a missing figure -> None)."""
    if hasattr(v, "item"):
        v = v.item()
    if isinstance(v, float) and math.isnan(v):
        return None
    return v


def merge(out, c, rows):
    """All finished rows -> runs.parquet and timing.parquet (each renamed into place), then
    the merged parts are removed."""
    import pandas as pd
    import pyarrow as pa
    import pyarrow.parquet as pq
    inputs = c.columns()
    reqs = [f"req.{r.name}" for r in c.requirements]
    first = ["index", "seed"] + inputs + reqs
    last = ["status", "error", "sil_status", "exit_code"]
    keys = sorted({k for r in rows.values() for k in r} - set(first) - set(last)
                  - set(mc_worker.TIMING_KEYS))
    order = sorted(rows)
    df = pd.DataFrame([{k: rows[i].get(k) for k in first + keys + last} for i in order],
                      columns=first + keys + last)
    # Every figure and input is float64 whatever the runs so far hold (null = missing), so
    # that the table's types never depend on which runs are in it.
    numeric = (mc_campaign.summary_figures() | set(inputs) | {"exit_code"}) - {"seed"}

    def kind(col):  # the table's schema: by column name, never by the values so far
        if col in ("index", "seed"):
            return pa.int64()
        if col.endswith(".active") or col in reqs:
            return pa.bool_()
        return pa.float64() if col in numeric else pa.string()
    schema = pa.schema([(col, kind(col)) for col in df.columns])
    for col in df.columns:
        if schema.field(col).type == pa.float64():
            df[col] = pd.to_numeric(df[col], errors="coerce").astype("float64")
    timing = pd.DataFrame([{k: rows[i].get(k) for k in ("index",) + mc_worker.TIMING_KEYS}
                           for i in order], columns=("index",) + mc_worker.TIMING_KEYS)
    tschema = pa.schema([("index", pa.int64())] +
                        [(k, pa.float64()) for k in mc_worker.TIMING_KEYS])
    for name, frame, sch in (("runs.parquet", df, schema), ("timing.parquet", timing, tschema)):
        sink = pa.BufferOutputStream()
        pq.write_table(pa.Table.from_pandas(frame, schema=sch, preserve_index=False), sink)
        write_atomic(out / name, sink.getvalue().to_pybytes())
    for p in (out / "parts").glob("*.json"):
        p.unlink()
    return df, timing


def sil_command(py, build, scn, seed, out, campaign_run=True):
    cmd = [py, str(ROOT / "tools" / "adcs_harness" / "run" / "sil_run.py"), str(scn), "--single-process",
           "--build", str(build), "--seed", str(seed), "--out", str(out)]
    if campaign_run:  # the same figures; no helpers (many runs share the cores), no log,
        # no message bus (--direct: the same bytes as the memq run the repro command makes)
        cmd += ["--direct", "--no-helpers", "--no-plots", "--no-sim-log", "--quiet"]
    return cmd


def repro_command(c, out, build, index, seed):
    """The one command that re-runs run index alone, bit for bit, with all its outputs."""
    scn = out / "scenarios" / f"run_{index:06d}.scn"
    def rel(p):  # short when inside the repository (the command runs from its root)
        p = Path(p)
        return str(p.relative_to(ROOT)) if p.is_relative_to(ROOT) else str(p)
    return (f"{rel(ROOT / '.venv' / 'bin' / 'python')} tools/adcs_harness/run/sil_run.py {rel(scn)} "
            f"--single-process --build {rel(build)} --seed {seed} "
            f"--out {rel(out / 'repro' / f'run_{index:06d}')}")


def worst_runs(c, df, k):
    """The indices of the k runs of smallest margin of the first requirement
    (Expr.margin: a missing figure is the worst; a compound first requirement ranks by
    passed-or-not alone), ties by index."""
    if k <= 0 or not c.requirements or not len(df):
        return []
    r = c.requirements[0]
    col = f"req.{r.name}"
    ranked = []
    for row in df.to_dict("records"):
        s = {key: _py(v) for key, v in row.items()}
        m = r.expr.margin(s) if s.get("status") not in ("failed", "timeout") else -math.inf
        if m is None:
            m = 0.0 if s.get(col) else -math.inf
        ranked.append((m, int(row["index"]), int(row["seed"])))
    ranked.sort()
    return ranked[:k]


def rerun_worst(c, out, build, py, df, k):
    """Re-run the k worst runs with every output (sil.csv, the sim log, plots: the report's
    reproduce command) into out/worst/run_NNNNNN/; a run already there (summary.json) is
    kept.  -> [(index, margin, directory, ok)]."""
    import subprocess
    done = []
    worst = worst_runs(c, df, k)
    if worst:
        log(f"re-running the {len(worst)} worst runs (by {c.requirements[0].name}'s margin) "
            f"with full outputs into {out / 'worst'}")
    for m, i, seed in worst:
        d = out / "worst" / f"run_{i:06d}"
        ok = (d / "summary.json").exists()
        if not ok:
            shutil.rmtree(d, ignore_errors=True)
            d.parent.mkdir(parents=True, exist_ok=True)
            cmd = sil_command(py, build, out / "scenarios" / f"run_{i:06d}.scn", seed, d,
                              campaign_run=False)
            try:
                r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                   text=True, timeout=c.timeout_s)
                ok = r.returncode == 0 or (d / "summary.json").exists()
            except subprocess.TimeoutExpired:
                ok = False
        done.append((i, m, d, ok))
    return done


def start_client(args):
    import logging
    from distributed import Client, LocalCluster
    if args.scheduler:
        try:
            return Client(args.scheduler, timeout=args.connect_timeout_s), None
        except (OSError, TimeoutError) as e:
            raise McError(f"cannot reach the scheduler {args.scheduler}: {e}", EXIT_CLUSTER)
    # The worker processes ignore SIGINT (inherited): Ctrl-C reaches the whole process
    # group, and this process, not each worker (with a traceback), ends the campaign.
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               host="127.0.0.1", dashboard_address=None,
                               silence_logs=logging.ERROR)
    finally:
        signal.signal(signal.SIGINT, old)
    return Client(cluster), cluster


def progress(done, total, failed, t0, n0, final=False):
    el = time.monotonic() - t0
    ran = done - n0
    rate = ran / el * 60 if el > 0 and ran else 0.0
    eta = (total - done) / (rate / 60) if rate else float("nan")
    eta_s = "--" if math.isnan(eta) else (f"{eta / 60:.1f} min" if eta >= 60 else f"{eta:.0f} s")
    line = (f"[mc] {done}/{total} runs, {failed} not ok, {rate:.1f} runs/min, "
            f"ETA {eta_s}")
    # a bar redrawn in place on a terminal, one line per batch in a log
    sys.stderr.write(("\r" + line + ("\n" if final else "")) if sys.stderr.isatty()
                     else line + "\n")
    sys.stderr.flush()


def run_campaign(args):
    c = mc_campaign.parse(args.campaign, runs=args.runs, warn=lambda m: log(f"warning: {m}"))
    build = Path(args.build).resolve()
    sil1 = build / "host" / "sil" / "adcs_sil1"
    if not sil1.exists():
        raise McError(f"{sil1} is missing: build it first (make all)", 2)
    mc_campaign.validate_keys(c, sil1)
    if args.check:
        print(f"{c.path}: valid: {c.runs} runs, {len(c.columns())} dispersed inputs, "
              f"{len(c.requirements)} requirements")
        return 0
    out = Path(args.out or ROOT / "out" / "mc" / c.name).resolve()
    try:
        for d in ("parts", "scenarios", "runs"):
            (out / d).mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise McError(f"cannot create {out}: {e.strerror}", EXIT_IO)
    fp = fingerprint(c)
    sp = out / "state.json"
    if sp.exists():
        try:
            old = json.loads(sp.read_text()).get("fingerprint")
        except ValueError:
            old = None
        if old != fp:
            raise McError(f"{out} holds the results of another campaign (or of an edited "
                          f"{c.path.name}): use another --out or remove it", 2)
    state = {"campaign": str(c.path), "fingerprint": fp, "runs": c.runs, "status": "running"}
    write_atomic(sp, (json.dumps(state, indent=2) + "\n").encode())

    done = load_done(out)
    # runs beyond a smaller --runs stay in the table (a later, larger --runs uses them)
    beyond = {i: r for i, r in done.items() if i >= c.runs}
    rows = {i: r for i, r in done.items() if i < c.runs}
    todo = [i for i in range(c.runs) if i not in rows]
    if rows:
        log(f"resuming: {len(rows)} of {c.runs} runs already done, {len(todo)} to run")
    py = str(ROOT / ".venv" / "bin" / "python") if (ROOT / ".venv" / "bin" / "python").exists() \
        else sys.executable
    reqs = [(r.name, r.expr.text) for r in c.requirements]
    names = sorted(c.requirements[0].expr.names) if c.requirements else []
    specs = []
    for i in todo:
        seed, inputs, text = c.scenario_text(i)
        scn = out / "scenarios" / f"run_{i:06d}.scn"
        write_atomic(scn, text.encode())
        specs.append({"index": i, "seed": seed, "inputs": inputs, "scenario": str(scn),
                      "out": str(out / "runs" / f"run_{i:06d}"), "timeout_s": c.timeout_s,
                      "cmd": sil_command(py, build, scn, seed, out / "runs" / f"run_{i:06d}")})
    interrupted = False
    run_token = os.urandom(4).hex()  # task keys unique per invocation on a shared scheduler
    ran_now = 0
    t0 = t_end = time.monotonic()
    if specs:
        import cloudpickle
        # The workers need no PYTHONPATH: this code travels with the tasks (_Call).
        cloudpickle.register_pickle_by_value(mc_worker)
        cloudpickle.register_pickle_by_value(mc_campaign)
        client, cluster = start_client(args)
        try:
            nw = max(1, len(client.scheduler_info().get("workers", {})) or args.workers)
            batch = c.batch or max(1, min(20, math.ceil(len(specs) / (nw * 8))))
            log(f"{len(specs)} runs in batches of {batch} on {nw} workers "
                f"({args.scheduler or 'local cluster'}); outputs in {out}")
            from distributed import as_completed
            t0 = time.monotonic()  # runs/min from here: the cluster's start-up not counted
            failed = sum(1 for r in rows.values() if r.get("status") != "ok")
            n0 = len(rows)
            lost, futs = [], []
            try:
                for k in range(0, len(specs), batch):
                    futs.append(client.submit(
                        cloudpickle.loads, cloudpickle.dumps(
                            _Call(mc_worker.run_batch, specs[k:k + batch], reqs, names)),
                        pure=False, retries=args.retries,
                        key=f"mc-{c.name}-{run_token}-{specs[k]['index']}"))
                for f in as_completed(futs):
                    try:
                        res = f.result()
                    except Exception as e:  # the batch's runs failed on every worker tried
                        lost.append(f"{type(e).__name__}: {e}")
                        continue
                    done = [r for r in res if r["status"] != "interrupted"]
                    if done:
                        part = out / "parts" / f"part_{done[0]['index']:06d}_{os.getpid()}.json"
                        write_atomic(part, json.dumps(done).encode())
                    for r in done:
                        rows[r["index"]] = r
                        failed += r["status"] != "ok"
                    ran_now += len(done)
                    progress(len(rows), c.runs, failed, t0, n0)
            except Interrupted:
                interrupted = True
                sys.stderr.write("\n")
                log("interrupted: keeping the finished runs")
            finally:
                t_end = time.monotonic()
                for f in futs:
                    f.cancel()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        if lost and not interrupted:
            merge(out, c, {**rows, **beyond})
            state["status"] = "incomplete"
            write_atomic(sp, (json.dumps(state, indent=2) + "\n").encode())
            raise McError(f"{len(lost)} batch(es) lost on the cluster "
                          f"({lost[0]}); finished runs kept in {out}, run again to resume",
                          EXIT_CLUSTER)
    df, timing = merge(out, c, {**rows, **beyond})
    df, timing = df[df["index"] < c.runs], timing[timing["index"] < c.runs]
    complete = len(rows) == c.runs
    if complete:  # the directories of attempts that died with their worker
        import shutil
        for d in (out / "runs").glob(".run_*"):
            shutil.rmtree(d, ignore_errors=True)
    state.update(status="complete" if complete else "interrupted", runs_done=len(rows),
                 ran_now=ran_now)
    write_atomic(sp, (json.dumps(state, indent=2) + "\n").encode())
    worst = rerun_worst(c, out, build, py, df, args.worst) if complete else []
    from adcs_harness.campaign import mc_report
    verdicts = mc_report.write(c, df, timing, out, build, complete,
                               lambda i, s: repro_command(c, out, build, i, s), worst)
    log(f"{len(rows)}/{c.runs} runs ({ran_now} now"
        f"{f', {ran_now / max(t_end - t0, 1e-9) * 60:.1f} runs/min' if ran_now else ''}); "
        f"results {out / 'runs.parquet'}, report {out / 'report.md'}")
    for v in verdicts:
        log(v)
    if interrupted or not complete:
        sig = _on_signal.sig or signal.SIGINT
        raise McError(f"interrupted by {signal.Signals(sig).name}: {len(rows)} of {c.runs} "
                      f"runs kept in {out}; the same command resumes", 128 + sig)
    return EXIT_REQ if any("NOT DEMONSTRATED" in v for v in verdicts) else 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("campaign", help="campaign name in sim/campaigns or a .mc path")
    ap.add_argument("--runs", type=int, help="number of runs (overrides campaign.runs)")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                    help="local cluster: worker processes (default: one per core)")
    ap.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                    help="use this running Dask scheduler instead of a local cluster")
    ap.add_argument("--out", help="output directory (default: out/mc/<campaign>)")
    ap.add_argument("--build", default=str(ROOT / "build"), help="build directory")
    ap.add_argument("--check", action="store_true",
                    help="validate the campaign (and every key through adcs_sil1 --check), "
                         "run nothing; exit 0 = valid")
    ap.add_argument("--retries", type=int, default=3,
                    help="times a batch is retried on another worker when its worker dies "
                         "(default 3)")
    ap.add_argument("--worst", type=int, default=3, metavar="K",
                    help="after a complete campaign, re-run the K runs of smallest margin of "
                         "the first requirement with all outputs into <out>/worst/ "
                         "(default 3; 0: none)")
    ap.add_argument("--connect-timeout-s", type=float, default=10.0,
                    help="--scheduler: give up connecting after S s (default 10)")
    args = ap.parse_args(argv)
    if args.workers < 1:
        ap.error("--workers must be >= 1")
    p = Path(args.campaign)
    if not p.suffix and not p.exists():
        p = ROOT / "sim" / "campaigns" / f"{args.campaign}.mc"
    args.campaign = p
    signal.signal(signal.SIGINT, _on_signal)
    signal.signal(signal.SIGTERM, _on_signal)
    try:
        return run_campaign(args)
    except mc_campaign.CampaignError as e:
        print(f"mc: {e}", file=sys.stderr)
        return 2
    except McError as e:
        print(f"mc: {e}", file=sys.stderr)
        return e.status
    except Interrupted:
        print("mc: interrupted; finished runs are kept in their batch files, the same "
              "command resumes", file=sys.stderr)
        return 128 + (_on_signal.sig or signal.SIGINT)


if __name__ == "__main__":
    sys.exit(main())
